// Partial shapes for the evaluation: the area removed, the largest piece, the map back, and
// re-tessellated parts (remesh.hpp, where meshoptimizer is installed).

#include "partial.hpp"
#include "remesh.hpp"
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

TEST_CASE("a geodesic ball keeps the asked share around its centre") {
  const mesh_io::MeshData blob = shapes::blob(3);
  for (double fraction : {0.15, 0.3}) {
    const partial::Partial p = partial::keep_ball(blob, fraction);
    CHECK(1 - p.removed_area_fraction == doctest::Approx(fraction).epsilon(0.1));
    CHECK(build_ok(p.mesh).component_count() == 1);
  }
}

TEST_CASE("a remeshed part lies on the original, at about its density, each vertex known") {
  if (!remesh::available()) {
    MESSAGE("meshoptimizer not found: no remeshed parts");
    return;
  }
  const mesh_io::MeshData blob = shapes::blob(3);
  const partial::Partial p = partial::cut_by_plane(blob, 0.6);
  remesh::Part part;
  REQUIRE(remesh::retessellate(p, part));
  REQUIRE(part.original.size() == part.mesh.vertex_count());
  // Each vertex is where its record says: on an edge of the original mesh, or at a vertex.
  std::size_t on_edges = 0;
  for (std::size_t v = 0; v < part.mesh.vertex_count(); ++v) {
    const remesh::Point& at = part.original[v];
    on_edges += at.from != at.to;
    CHECK(at.t >= 0);
    CHECK(at.t <= 0.75);
    for (std::size_t k = 0; k < 3; ++k) {
      const double expected = (1 - at.t) * blob.positions[3 * std::size_t{at.from} + k] +
                              at.t * blob.positions[3 * std::size_t{at.to} + k];
      CHECK(part.mesh.positions[3 * v + k] == doctest::Approx(expected).epsilon(1e-12));
    }
  }
  // Not the original triangles: most vertices are new points on the original's edges.
  CHECK(static_cast<double>(on_edges) > 0.5 * static_cast<double>(part.original.size()));
  const double faces = static_cast<double>(part.mesh.triangles.size()),
               before = static_cast<double>(p.mesh.triangles.size());
  CHECK(faces > 0.8 * before);
  CHECK(faces < 1.2 * before);
  const MeshD original = build_ok(p.mesh), remeshed = build_ok(part.mesh, remesh::build_options());
  CHECK(remeshed.total_area() == doctest::Approx(original.total_area()).epsilon(0.05));
  CHECK(remeshed.report().boundary_edges > 0);
  // The same part every time.
  remesh::Part again;
  REQUIRE(remesh::retessellate(p, again));
  CHECK(again.mesh.triangles == part.mesh.triangles);
}
