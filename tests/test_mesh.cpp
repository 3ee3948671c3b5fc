// Mesh input: validation errors, repairs and the half-edge graph.

#include "helpers.hpp"

namespace {

mesh_io::MeshData triangles(std::vector<double> xyz, std::vector<std::uint32_t> tris) {
  mesh_io::MeshData m;
  m.positions = std::move(xyz);
  m.triangles = std::move(tris);
  return m;
}

// Two squares sharing only vertex 2 (a bow-tie) - valid input.
mesh_io::MeshData bow_tie() {
  return triangles({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 1, 0, 2, 2, 0, 1, 2, 0},
                   {0, 1, 2, 0, 2, 3, 2, 4, 5, 2, 5, 6});
}

// A strip of 8 quads closed with a half twist.
mesh_io::MeshData moebius(int n = 8) {
  mesh_io::MeshData m;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * pi * i / n;
    for (int s : {-1, 1}) {
      const double w = 0.3 * s;
      m.positions.insert(m.positions.end(),
                         {(1 + w * std::cos(a / 2)) * std::cos(a),
                          (1 + w * std::cos(a / 2)) * std::sin(a), w * std::sin(a / 2)});
    }
  }
  for (int i = 0; i < n; ++i) {
    const std::uint32_t a0 = static_cast<std::uint32_t>(2 * i), a1 = a0 + 1;
    std::uint32_t b0 = static_cast<std::uint32_t>(2 * ((i + 1) % n)), b1 = b0 + 1;
    if (i == n - 1) std::swap(b0, b1);  // the half twist
    m.triangles.insert(m.triangles.end(), {a0, b0, b1, a0, b1, a1});
  }
  return m;
}

}  // namespace

TEST_CASE("half-edge graph of a closed sphere") {
  const MeshD mesh = build_ok(shapes::icosphere(2));
  CHECK(mesh.face_count() == 320);
  CHECK(mesh.edge_count() == 480);
  CHECK(mesh.report().boundary_edges == 0);
  CHECK(mesh.component_count() == 1);
  for (bm::Id h = 0; h < mesh.half_edge_count(); ++h) {
    const bm::Id t = mesh.twin(h);
    REQUIRE(t != bm::no_id);
    CHECK(mesh.twin(t) == h);
    CHECK(mesh.origin(t) == mesh.origin(MeshD::next(h)));  // opposite directions
    CHECK(mesh.edge_of(t) == mesh.edge_of(h));
  }
  // Euler characteristic of a sphere.
  CHECK(static_cast<long>(mesh.vertex_count()) - static_cast<long>(mesh.edge_count()) +
            static_cast<long>(mesh.face_count()) ==
        2);
  double area = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) area += mesh.face_area(f);
  CHECK(mesh.total_area() == doctest::Approx(area));
  CHECK(area < 4 * 3.14159265358979);
  CHECK(area > 0.97 * 4 * 3.14159265358979);
}

TEST_CASE("validation errors name the offending element") {
  SUBCASE("index out of range") {
    auto m = build(triangles({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 3}));
    CHECK(m.status().code() == bm::Error::index_out_of_range);
    CHECK(m.status().message() ==
          "face 0 corner 2 refers to vertex 3, but the mesh has 3 vertices");
  }
  SUBCASE("negative index in a signed index type") {
    const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const std::int32_t idx[] = {0, 1, 2, 0, -1, 2};
    auto m = bm::Mesh<double, std::int32_t>::build_strided(xyz, 3, 24, idx, 6);
    CHECK(m.status().code() == bm::Error::index_out_of_range);
    CHECK(m.status().message().find("face 1 corner 1 refers to vertex -1") == 0);
  }
  SUBCASE("NaN coordinate") {
    auto m = build(triangles({0, 0, 0, 1, 0, std::nan(""), 0, 1, 0}, {0, 1, 2}));
    CHECK(m.status().code() == bm::Error::non_finite_coordinate);
    CHECK(m.status().message() == "vertex 1 has a NaN z coordinate");
  }
  SUBCASE("infinite coordinate") {
    auto m = build(triangles({0, 0, 0, 1, 0, 0, 0, HUGE_VAL, 0}, {0, 1, 2}));
    CHECK(m.status().code() == bm::Error::non_finite_coordinate);
    CHECK(m.status().message() == "vertex 2 has an infinite y coordinate");
  }
  SUBCASE("empty mesh") {
    CHECK(build(triangles({}, {})).status().code() == bm::Error::empty_mesh);
    CHECK(build(triangles({0, 0, 0}, {})).status().message() == "the mesh has no triangles");
  }
  SUBCASE("index count not a multiple of three") {
    auto m = build(triangles({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2, 0}));
    CHECK(m.status().code() == bm::Error::bad_index_count);
  }
  SUBCASE("only degenerate faces") {
    auto m = build(triangles({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 1, 2, 2, 2}));
    CHECK(m.status().code() == bm::Error::empty_mesh);
  }
  SUBCASE("more vertices than the index type can number") {
    mesh_io::MeshData big = shapes::grid(300, 300);  // 90601 vertices > 65535
    auto m = build<double, std::uint16_t>(big);
    CHECK(m.status().code() == bm::Error::too_large);
    CHECK(m.status().message().find("90601 vertices") != std::string::npos);
  }
  SUBCASE("stride smaller than a vertex") {
    const float xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const std::uint32_t idx[] = {0, 1, 2};
    CHECK(MeshD::build_strided(xyz, 3, 8, idx, 3).status().code() == bm::Error::invalid_argument);
  }
}

TEST_CASE("non-manifold edges: rejected by default, dropped on request") {
  // Three triangles on edge (0, 1).
  const auto fin =
      triangles({0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1}, {0, 1, 2, 1, 0, 3, 0, 1, 4});
  auto rejected = build(fin);
  CHECK(rejected.status().code() == bm::Error::non_manifold_edge);
  CHECK(rejected.status().message() ==
        "edge (0, 1) is shared by 3 faces (0, 1, 2); at most two are allowed");
  bm::BuildOptions drop;
  drop.non_manifold = bm::NonManifoldPolicy::drop_faces;
  const MeshD repaired = build_ok(fin, drop);
  CHECK(repaired.report().non_manifold_faces_dropped == 1);
  CHECK(repaired.face_count() == 2);
  CHECK(repaired.input_face(0) == 0);
  CHECK(repaired.input_face(1) == 1);
}

TEST_CASE("degenerate and duplicate faces are dropped and counted") {
  const auto data =
      triangles({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, {0, 1, 2, 0, 0, 1, 1, 3, 2, 2, 1, 0});
  const MeshD mesh = build_ok(data);
  CHECK(mesh.report().degenerate_faces_dropped == 1);
  CHECK(mesh.report().duplicate_faces_dropped == 1);
  CHECK(mesh.face_count() == 2);
  CHECK(mesh.input_face(1) == 2);  // faces keep the caller's numbering through input_face()
}

TEST_CASE("orientation: disagreeing faces are flipped, non-orientable input is refused") {
  mesh_io::MeshData sphere = shapes::icosphere(1);
  for (std::size_t f = 0; f < sphere.triangles.size() / 3; f += 3)
    std::swap(sphere.triangles[3 * f + 1], sphere.triangles[3 * f + 2]);
  const MeshD mesh = build_ok(sphere);
  CHECK(mesh.report().faces_reoriented > 0);
  CHECK(mesh.report().boundary_edges == 0);
  for (bm::Id h = 0; h < mesh.half_edge_count(); ++h)
    CHECK(mesh.origin(mesh.twin(h)) == mesh.origin(MeshD::next(h)));

  auto strip = build(moebius());
  CHECK(strip.status().code() == bm::Error::non_orientable);
  CHECK(strip.status().message().find("the surface is not orientable: faces") == 0);
}

TEST_CASE(
    "a non-orientable surface builds with seams, keeps its distances and refuses oriented maps") {
  bm::BuildOptions options;
  options.non_orientable = bm::NonOrientablePolicy::seam;
  const MeshD strip = build_ok(moebius(24), options);
  CHECK(strip.report().orientation_seams == 1);  // the tree of faces leaves one edge disagreeing
  CHECK(strip.report().boundary_edges == 48);    // a Moebius strip's one boundary loop
  for (bm::Id h = 0; h < strip.half_edge_count(); ++h) {
    if (strip.twin(h) != bm::no_id)
      CHECK(strip.origin(strip.twin(h)) == strip.origin(MeshD::next(h)));
  }
  // The seam is still crossed by distances: they equal those of the untwisted description
  // of the same vertices and edges (here: the same triangles with their orientation ignored).
  mesh_io::MeshData band = moebius(24);
  auto d = bm::geodesic_distances(strip, std::vector<std::uint32_t>{0});
  REQUIRE(d.ok());
  for (std::size_t v = 0; v < band.vertex_count(); ++v) CHECK(std::isfinite((*d)[v]));
  // Across the seam (vertices 46, 47 neighbour 0, 1 through the twist) the distance is one edge.
  double edge = 0;
  for (std::size_t k = 0; k < 3; ++k)
    edge += (band.positions[3 * 47 + k] - band.positions[k]) *
            (band.positions[3 * 47 + k] - band.positions[k]);
  CHECK((*d)[47] == doctest::Approx(std::sqrt(edge)));
  const std::vector<std::uint32_t> points = {0, 12, 25, 37};
  auto fields = bm::geodesic_fields(strip, points);
  REQUIRE(fields.ok());
  auto maps = bm::bilateral_maps(strip, *fields);
  REQUIRE(maps.ok());
  for (bm::MapState state : maps->states) CHECK(state == bm::MapState::defined);
  auto oriented = bm::bilateral_maps(strip, *fields, bm::MapOptions::oriented());
  CHECK(oriented.status().code() == bm::Error::non_orientable);
  CHECK(oriented.status().message().find("sides = 2 needs an orientable surface") == 0);
  auto one = bm::pair_map(strip, 0u, 25u, bm::MapOptions::oriented());
  CHECK(one.status().code() == bm::Error::non_orientable);
  options.graph = bm::Graph::strips;  // unfolding stops at the seam like at a boundary
  const MeshD unfolded = build_ok(moebius(24), options);
  auto e = bm::geodesic_distances(unfolded, std::vector<std::uint32_t>{0});
  REQUIRE(e.ok());
  for (std::size_t v = 0; v < band.vertex_count(); ++v) CHECK((*e)[v] <= (*d)[v] + 1e-12);
}

TEST_CASE("bow-ties, boundaries, holes and several components are valid") {
  const MeshD tie = build_ok(bow_tie());
  CHECK(tie.face_count() == 4);
  CHECK(tie.component_count() == 2);  // faces meet only at a vertex
  auto d = bm::geodesic_distances(tie, std::vector<std::uint32_t>{0});
  REQUIRE(d.ok());
  CHECK((*d)[5] == doctest::Approx(std::sqrt(2.0) + std::sqrt(2.0)));  // through the shared vertex

  mesh_io::MeshData two = shapes::grid(3, 3);
  mesh_io::MeshData other = shapes::grid(2, 2);
  const std::uint32_t offset = static_cast<std::uint32_t>(two.vertex_count());
  for (double c : other.positions) two.positions.push_back(c + 10);
  for (std::uint32_t v : other.triangles) two.triangles.push_back(v + offset);
  const MeshD mesh = build_ok(two);
  CHECK(mesh.component_count() == 2);
  CHECK(mesh.report().boundary_edges == 12 + 8);
  auto far = bm::geodesic_distances(mesh, std::vector<std::uint32_t>{0});
  CHECK(std::isinf((*far)[offset]));
}

TEST_CASE("welding joins a surface split along a seam") {
  // Two halves of a 4x2 grid with the middle column of vertices duplicated.
  mesh_io::MeshData left = shapes::grid(2, 2), right = shapes::grid(2, 2);
  mesh_io::MeshData m = left;
  const std::uint32_t offset = static_cast<std::uint32_t>(left.vertex_count());
  for (std::size_t v = 0; v < right.vertex_count(); ++v) {
    m.positions.insert(m.positions.end(),
                       {right.positions[3 * v] + 2, right.positions[3 * v + 1], 0});
  }
  for (std::uint32_t v : right.triangles) m.triangles.push_back(v + offset);
  const MeshD split = build_ok(m);
  CHECK(split.component_count() == 2);
  bm::BuildOptions weld;
  weld.weld = true;
  const MeshD joined = build_ok(m, weld);
  CHECK(joined.report().vertices_welded == 3);
  CHECK(joined.component_count() == 1);
  // Vertex (0, 0) of the right half is vertex (2, 0) of the left one.
  CHECK(joined.canonical_vertex(offset) == 2);
  auto d = bm::geodesic_distances(joined, std::vector<std::uint32_t>{0});
  CHECK((*d)[offset + 2] == doctest::Approx(4.0));  // the far corner of the right half
  CHECK((*d)[offset] == doctest::Approx(2.0));      // a welded vertex reads its canonical's value

  // Near-coincident vertices merge only within the given distance.
  for (std::size_t v = offset; v < m.vertex_count(); ++v) m.positions[3 * v] += 1e-7;
  CHECK(build_ok(m, weld).report().vertices_welded == 0);
  weld.weld_distance = 1e-6;
  CHECK(build_ok(m, weld).report().vertices_welded == 3);
}

TEST_CASE("the caller's buffers are not modified") {
  mesh_io::MeshData sphere = shapes::icosphere(1);
  for (std::size_t f = 0; f < sphere.triangles.size() / 3; f += 2)
    std::swap(sphere.triangles[3 * f + 1], sphere.triangles[3 * f + 2]);
  const mesh_io::MeshData copy = sphere;
  bm::BuildOptions options;
  options.weld = true;
  auto mesh = MeshD::build_strided(sphere.positions.data(), sphere.vertex_count(), 24,
                                   sphere.triangles.data(), sphere.triangles.size(), options);
  REQUIRE(mesh.ok());
  CHECK(mesh->report().faces_reoriented > 0);
  CHECK(sphere.positions == copy.positions);
  CHECK(sphere.triangles == copy.triangles);
}
