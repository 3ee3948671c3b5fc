// Oriented, two-dimensional maps (MapOptions::sides, ::across): the layout on a flat
// grid against closed-form areas, mirror images, the paper's layout as the marginal, the
// shared search of (p, q) and (q, p), and the outward orientation. (Rigid-motion and scale
// invariance: test_descriptor.cpp; every type: test_types.cpp.)

#include "helpers.hpp"
#include "reference.hpp"

namespace {

// A (columns x 2 half) grid mirror-symmetric about row `half`: squares above it split by
// their (+1, +1) diagonal, squares below by their (+1, -1) diagonal, all faces facing +z.
mesh_io::MeshData symmetric_grid(int columns, int half) {
  mesh_io::MeshData m;
  for (int j = 0; j <= 2 * half; ++j)
    for (int i = 0; i <= columns; ++i)
      m.positions.insert(m.positions.end(), {double(i), double(j), 0.0});
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (columns + 1) + i); };
  for (int j = 0; j < 2 * half; ++j)
    for (int i = 0; i < columns; ++i) {
      if (j >= half) {
        m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j),
                                               id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j), id(i, j + 1), id(i + 1, j),
                                               id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  return m;
}

// The mirror image: x negated and every face turned, so that it still faces outward.
mesh_io::MeshData mirrored(mesh_io::MeshData m) {
  for (std::size_t v = 0; v < m.vertex_count(); ++v) m.positions[3 * v] = -m.positions[3 * v];
  for (std::size_t f = 0; f < m.triangles.size(); f += 3)
    std::swap(m.triangles[f + 1], m.triangles[f + 2]);
  return m;
}

// A map with its sides swapped (layout ((along * 2) + side) * across + across_bin).
std::vector<double> swap_sides(const double* map, std::size_t along, std::size_t across) {
  std::vector<double> out(along * 2 * across);
  for (std::size_t a = 0; a < along; ++a)
    for (std::size_t s = 0; s < 2; ++s)
      for (std::size_t c = 0; c < across; ++c)
        out[(a * 2 + (1 - s)) * across + c] = map[(a * 2 + s) * across + c];
  return out;
}

const std::vector<std::uint32_t> blob_points = {0, 17, 250, 333, 600};

}  // namespace

TEST_CASE(
    "presets: the paper's layout is the default, the oriented one 20 x 2 x 2 with theta 0.5") {
  const bm::MapOptions paper = bm::MapOptions::paper(), oriented = bm::MapOptions::oriented();
  CHECK(paper.size() == 20);
  CHECK(paper.sides == 1);
  CHECK(paper.across == 1);
  CHECK(oriented.size() == 80);
  CHECK(oriented.bins == 20);
  CHECK(oriented.sides == 2);
  CHECK(oriented.across == 2);
  CHECK(paper.theta == 0.3);
  CHECK(oriented.theta == 0.5);
  CHECK(oriented.region == bm::Region::path);
}

TEST_CASE("oriented layout on a flat grid: sides of equal area, across bins in closed form") {
  // p = (0, R), q = (L, R): the path is row R, u_i = (i, R), every vertex is |j - R| from it
  // and labelled with its column; left of the path (+x, faces up +z) is +y.
  const int L = 12, R = 6;
  const MeshD mesh = build_ok(symmetric_grid(L, R));
  CHECK(mesh.report().components_turned_outward == 0);  // flat: stays as given
  const std::uint32_t p = static_cast<std::uint32_t>(R * (L + 1)),
                      q = p + static_cast<std::uint32_t>(L);
  bm::MapOptions options;
  options.theta = 0.4;  // width 4.8 rows
  options.bins = 4;
  options.sides = 2;
  options.across = 3;
  const double width = options.theta * L;
  std::vector<double> expected(options.size(), 0.0);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    double dp = 0, dq = 0, to_path = 0, y = 0;
    for (std::uint32_t v : mesh.face_vertices(f)) {
      const int i = static_cast<int>(v) % (L + 1), j = static_cast<int>(v) / (L + 1);
      dp += grid_distance(i, std::abs(j - R)) / 3;
      dq += grid_distance(i - L, std::abs(j - R)) / 3;
      to_path += std::abs(j - R) / 3.0;
      y += j / 3.0;
    }
    if (to_path > width || dp > L || dq > L) continue;
    const std::size_t along = std::min<std::size_t>(static_cast<std::size_t>(dp / L * 4), 3);
    const std::size_t side = y > R ? 0 : 1;
    const std::size_t across =
        std::min<std::size_t>(static_cast<std::size_t>(3 * to_path / width), 2);
    expected[(along * 2 + side) * 3 + across] += mesh.face_area(f);
  }
  double total = 0;
  for (double x : expected) total += x;
  REQUIRE(total > 0);
  for (std::size_t a = 0; a < 4; ++a) {
    for (std::size_t c = 0; c < 3; ++c) {
      // The grid is mirror-symmetric about the path, so the two sides have equal areas.
      CHECK(expected[(a * 2) * 3 + c] == doctest::Approx(expected[(a * 2 + 1) * 3 + c]));
    }
  }
  CHECK(expected[(1 * 2) * 3 + 2] > 0);  // the outer across bin is populated
  auto map = bm::pair_map(mesh, p, q, options);
  REQUIRE(map.ok());
  REQUIRE(map->state == bm::MapState::defined);
  REQUIRE(map->values.size() == 24);
  for (std::size_t b = 0; b < expected.size(); ++b)
    CHECK(map->values[b] == doctest::Approx(expected[b] / total).epsilon(1e-12));
  // The region reports the same bins per face.
  auto roi = bm::pair_region(mesh, p, q, options);
  REQUIRE(roi.ok());
  std::vector<double> area(options.size(), 0.0);
  for (std::size_t k = 0; k < roi->faces.size(); ++k)
    area[roi->face_bins[k]] += mesh.face_area(roi->faces[k]);
  for (std::size_t b = 0; b < expected.size(); ++b)
    CHECK(area[b] == doctest::Approx(expected[b]).epsilon(1e-12));
  // Walking the path the other way swaps the sides.
  auto back = bm::pair_map(mesh, q, p, options);
  REQUIRE(back.ok());
  double left = 0, right = 0;
  for (std::size_t a = 0; a < 4; ++a)
    for (std::size_t c = 0; c < 3; ++c) {
      left += back->values[(a * 2) * 3 + c];
      right += back->values[(a * 2 + 1) * 3 + c];
    }
  CHECK(left == doctest::Approx(0.5));
  CHECK(right == doctest::Approx(0.5));
}

TEST_CASE("a mirror image swaps the sides of every oriented map") {
  const mesh_io::MeshData data = test_blob();
  const MeshD mesh = build_ok(data), mirror = build_ok(mirrored(data));
  const auto options = bm::MapOptions::oriented();
  auto maps = bm::bilateral_maps(mesh, *bm::geodesic_fields(mesh, blob_points), options);
  auto mirror_maps = bm::bilateral_maps(mirror, *bm::geodesic_fields(mirror, blob_points), options);
  REQUIRE(maps.ok());
  REQUIRE(mirror_maps.ok());
  std::size_t telling = 0;
  for (std::size_t k = 0; k < maps->map_count(); ++k) {
    REQUIRE(maps->states[k] == bm::MapState::defined);
    const auto swapped = swap_sides(mirror_maps->map(k), options.bins, options.across);
    CHECK(l1(maps->map(k), swapped.data(), maps->values_per_map()) < 1e-12);
    // The maps do tell left from right: swapping the sides changes them.
    const auto own_swapped = swap_sides(maps->map(k), options.bins, options.across);
    if (l1(maps->map(k), own_swapped.data(), maps->values_per_map()) > 0.05) ++telling;
  }
  CHECK(telling == maps->map_count());
}

TEST_CASE("summed over sides and across bins, an oriented map is the paper's map") {
  const MeshD mesh = build_ok(test_blob());
  auto fields = bm::farthest_point_fields(mesh, 8);
  REQUIRE(fields.ok());
  auto paper = bm::bilateral_maps(mesh, *fields);
  REQUIRE(paper.ok());
  for (const auto& layout : {std::pair<std::size_t, std::size_t>{2, 2}, {2, 3}, {1, 3}, {2, 1}}) {
    const std::size_t sides = layout.first,
                      across = layout.second;  // no structured bindings: doctest captures them
    bm::MapOptions options;
    options.sides = sides;
    options.across = across;
    auto maps = bm::bilateral_maps(mesh, *fields, options);
    REQUIRE(maps.ok());
    CHECK(maps->values_per_map() == 20 * sides * across);
    CHECK(maps->recipe.layout.sides == sides);
    CHECK(maps->recipe.layout.across == across);
    double worst = 0;
    for (std::size_t k = 0; k < maps->map_count(); ++k) {
      REQUIRE(maps->states[k] == paper->states[k]);
      std::vector<double> marginal(20, 0.0);
      for (std::size_t b = 0; b < maps->values_per_map(); ++b)
        marginal[b / (sides * across)] += maps->map(k)[b];
      worst = std::max(worst, l1(marginal.data(), paper->map(k), 20));
    }
    CHECK_MESSAGE(worst < 1e-12, sides << " x " << across);
  }
  // sides = across = 1 spelled out is the default, bit for bit.
  bm::MapOptions explicit_paper;
  explicit_paper.sides = 1;
  explicit_paper.across = 1;
  CHECK(bm::bilateral_maps(mesh, *fields, explicit_paper)->values == paper->values);
}

TEST_CASE("oriented maps equal the plain reference, (q, p) sharing (p, q)'s search") {
  const mesh_io::MeshData data = test_blob();
  const MeshD mesh = build_ok(data);
  std::vector<std::uint32_t> oriented_faces;
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (std::uint32_t v : mesh.face_vertices(f)) oriented_faces.push_back(v);
  const reference::Graph graph = reference::make_graph(data.positions, oriented_faces);
  auto fields = bm::farthest_point_fields(mesh, 8);
  REQUIRE(fields.ok());
  std::vector<reference::Field> ref;
  for (std::uint32_t s : fields->sources) ref.push_back(reference::dijkstra(graph, {s}));
  for (bm::Region region : {bm::Region::path, bm::Region::fuzzy}) {
    bm::MapOptions options;
    options.region = region;
    options.sides = region == bm::Region::path ? 2 : 1;
    options.across = 3;
    auto maps = bm::bilateral_maps(mesh, *fields, options);
    REQUIRE(maps.ok());
    reference::Layout layout;
    layout.fuzzy = region == bm::Region::fuzzy;
    layout.sides = options.sides;
    layout.across = options.across;
    double worst = 0;
    for (std::size_t i = 0; i < fields->size(); ++i)
      for (std::size_t j = i + 1; j < fields->size(); ++j) {
        const auto expected = reference::bilateral_pair(graph, ref[i], ref[j], fields->sources[i],
                                                        fields->sources[j], layout);
        REQUIRE(expected.first.size() == options.size());
        REQUIRE(expected.second.size() == options.size());
        worst = std::max(worst, l1(maps->map(maps->pair_index(i, j)), expected.first.data(),
                                   maps->values_per_map()));
        worst = std::max(worst, l1(maps->map(maps->pair_index(j, i)), expected.second.data(),
                                   maps->values_per_map()));
      }
    CHECK(worst < 1e-9);
  }
}

TEST_CASE("outward orientation: inside-out components are turned over, and oriented maps follow") {
  const mesh_io::MeshData data = test_blob();
  const mesh_io::MeshData inside_out = [&] {
    mesh_io::MeshData m = data;
    for (std::size_t f = 0; f < m.triangles.size(); f += 3)
      std::swap(m.triangles[f + 1], m.triangles[f + 2]);
    return m;
  }();
  const MeshD outward = build_ok(data), turned = build_ok(inside_out);
  CHECK(outward.report().components_turned_outward == 0);
  CHECK(turned.report().components_turned_outward == 1);
  CHECK(turned.report().faces_reoriented == 0);
  for (std::size_t f = 0; f < outward.face_count(); ++f)
    REQUIRE(turned.face_vertices(f) == outward.face_vertices(f));
  bm::BuildOptions as_given;
  as_given.orientation = bm::Orientation::consistent;
  const MeshD kept = build_ok(inside_out, as_given);
  CHECK(kept.report().components_turned_outward == 0);
  CHECK(kept.face_vertices(0)[1] == outward.face_vertices(0)[2]);
  // Oriented maps of the turned mesh are those of the outward one; kept inside out, they
  // come out mirrored (sides swapped). The paper's maps never depend on it.
  const auto options = bm::MapOptions::oriented();
  auto a = bm::bilateral_maps(outward, *bm::geodesic_fields(outward, blob_points), options);
  auto b = bm::bilateral_maps(turned, *bm::geodesic_fields(turned, blob_points), options);
  auto k = bm::bilateral_maps(kept, *bm::geodesic_fields(kept, blob_points), options);
  REQUIRE((a.ok() && b.ok() && k.ok()));
  CHECK(a->values == b->values);
  for (std::size_t m = 0; m < a->map_count(); ++m) {
    const auto swapped = swap_sides(k->map(m), options.bins, options.across);
    CHECK(l1(a->map(m), swapped.data(), a->values_per_map()) < 1e-12);
  }
  CHECK(bm::bilateral_maps(kept, *bm::geodesic_fields(kept, blob_points))->values ==
        bm::bilateral_maps(outward, *bm::geodesic_fields(outward, blob_points))->values);
}

TEST_CASE("outward orientation turns each component on its own") {
  mesh_io::MeshData two = shapes::icosphere(2);
  const mesh_io::MeshData second = shapes::icosphere(2, 0.5);
  const std::uint32_t offset = static_cast<std::uint32_t>(two.vertex_count());
  for (std::size_t v = 0; v < second.vertex_count(); ++v) {
    two.positions.insert(
        two.positions.end(),
        {second.positions[3 * v] + 5, second.positions[3 * v + 1], second.positions[3 * v + 2]});
  }
  for (std::size_t f = 0; f < second.triangles.size(); f += 3) {  // the second sphere inside out
    two.triangles.insert(two.triangles.end(),
                         {second.triangles[f] + offset, second.triangles[f + 2] + offset,
                          second.triangles[f + 1] + offset});
  }
  const MeshD mesh = build_ok(two);
  CHECK(mesh.component_count() == 2);
  CHECK(mesh.report().components_turned_outward == 1);
  // Every face now faces away from its sphere's centre.
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const auto t = mesh.face_vertices(f);
    const auto a = mesh.position(t[0]), b = mesh.position(t[1]), c = mesh.position(t[2]);
    const double centre =
        mesh.face_component(f) == 0 ? 0.0 : 5.0;  // the first sphere is component 0
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                 w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                         u[0] * w[1] - u[1] * w[0]};
    const double r[3] = {a[0] - centre, a[1], a[2]};
    REQUIRE(n[0] * r[0] + n[1] * r[1] + n[2] * r[2] > 0);
  }
}

TEST_CASE("face centroids and vertex normals, as the sides read them") {
  const MeshD mesh = build_ok(shapes::icosphere(2));
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const auto t = mesh.face_vertices(f);
    const auto c = mesh.face_centroid(f);
    for (std::size_t k = 0; k < 3; ++k) {
      CHECK(c[k] ==
            doctest::Approx(
                (mesh.position(t[0])[k] + mesh.position(t[1])[k] + mesh.position(t[2])[k]) / 3));
    }
  }
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    const auto n = mesh.vertex_normal(v);
    const auto x = mesh.position(v);
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    // Outward and along the radius: the sphere's faces around a vertex are nearly symmetric.
    CHECK((n[0] * x[0] + n[1] * x[1] + n[2] * x[2]) / length > 0.99);
  }
}
