// Built with -fno-exceptions -fno-rtti, as game codebases are: the whole pipeline runs and
// reports errors as values.
#ifndef DOCTEST_CONFIG_NO_EXCEPTIONS_BUT_WITH_ALL_ASSERTS
#define DOCTEST_CONFIG_NO_EXCEPTIONS_BUT_WITH_ALL_ASSERTS
#endif
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "helpers.hpp"

TEST_CASE("no-exception build: maps and errors") {
  const MeshD mesh = build_ok(shapes::blob(2));
  auto fields = bm::farthest_point_fields(mesh, 6);
  REQUIRE(fields.ok());
  bm::Execution batch;
  batch.threads = 2;
  auto maps = bm::bilateral_maps(mesh, *fields, {}, nullptr, batch);
  REQUIRE(maps.ok());
  CHECK(maps->map_count() == 30);
  mesh_io::MeshData bad = shapes::grid(2, 2);
  bad.triangles[4] = 99;
  CHECK(build(bad).status().code() == bm::Error::index_out_of_range);
}
