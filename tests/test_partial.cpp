// Partial shapes for the evaluation: the area removed, the largest piece, the map back.

#include "partial.hpp"
#include "helpers.hpp"

TEST_CASE("a plane cut removes the asked share of area and maps vertices back") {
  const mesh_io::MeshData blob = shapes::blob(3);
  for (double fraction : {0.2, 0.4, 0.6}) {
    const partial::Partial p = partial::cut_by_plane(blob, fraction);
    CHECK(p.removed_area_fraction >= fraction - 0.01);
    CHECK(p.removed_area_fraction < fraction + 0.1);
    REQUIRE(p.original_vertex.size() == p.mesh.vertex_count());
    for (std::size_t v = 0; v < p.mesh.vertex_count(); ++v) {
      const std::uint32_t o = p.original_vertex[v];
      for (std::size_t k = 0; k < 3; ++k)
        CHECK(p.mesh.positions[3 * v + k] == blob.positions[3 * o + k]);
    }
    const MeshD mesh = build_ok(p.mesh);
    CHECK(mesh.component_count() == 1);
    CHECK(mesh.report().boundary_edges > 0);
  }
}

TEST_CASE("holes are geodesic balls; only the largest piece is kept") {
  const mesh_io::MeshData sphere = shapes::icosphere(3);
  const partial::Partial p = partial::punch_holes(sphere, 5, 0.2);
  CHECK(p.removed_area_fraction == doctest::Approx(0.2).epsilon(0.1));
  const MeshD mesh = build_ok(p.mesh);
  CHECK(mesh.component_count() == 1);
  // Two far-apart pieces: the smaller one goes.
  mesh_io::MeshData two = shapes::grid(4, 4);
  for (double c : shapes::grid(1, 1).positions) two.positions.push_back(c + 20);
  for (std::uint32_t v : shapes::grid(1, 1).triangles) two.triangles.push_back(v + 25);
  const partial::Partial kept =
      partial::keep_faces(two, std::vector<char>(two.triangles.size() / 3, 1));
  CHECK(kept.mesh.vertex_count() == 25);
  CHECK(kept.removed_area_fraction == doctest::Approx(1.0 / 17));
}
