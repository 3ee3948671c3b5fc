// The bilateral map: analytic region areas, the reference implementation, invariances,
// undefined cases, properties, threads, and the geodesic-map baseline.

#include "helpers.hpp"
#include "reference.hpp"

TEST_CASE("path region on a flat grid: area and bins against closed-form distances") {
  // Columns 0..L, rows 0..2R; p = (0, R), q = (L, R): the shortest path is row R, every
  // vertex is |j - R| from it, and d_p, d_q have closed forms (grid_distance).
  const int L = 12, R = 6;
  const MeshD mesh = build_ok(shapes::grid(L, 2 * R));
  const std::uint32_t p = shapes::grid_vertex(L, 0, R), q = shapes::grid_vertex(L, L, R);
  bm::MapOptions options;
  options.theta = 0.25;  // width 3 rows
  options.bins = 4;
  // Expected: faces of the strip |j - R| < 3 whose corner means pass the filter.
  std::vector<double> expected(options.bins, 0.0);
  double tube_area = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    double dp = 0, dq = 0, to_path = 0;
    for (std::uint32_t v : mesh.face_vertices(f)) {
      const int i = static_cast<int>(v) % (L + 1), j = static_cast<int>(v) / (L + 1);
      dp += grid_distance(i, j - R) / 3;
      dq += grid_distance(i - L, j - R) / 3;
      to_path += std::abs(j - R) / 3.0;
    }
    if (to_path > 3) continue;
    tube_area += mesh.face_area(f);
    if (dp <= L && dq <= L)
      expected[std::min<std::size_t>(static_cast<std::size_t>(dp / L * 4), 3)] += mesh.face_area(f);
  }
  CHECK(tube_area == doctest::Approx(2 * 3 * L));  // 6 rows of L unit squares
  auto roi = bm::pair_region(mesh, p, q, options);
  REQUIRE(roi.ok());
  CHECK(roi->state == bm::MapState::defined);
  CHECK(roi->delta == doctest::Approx(L));
  CHECK(roi->path.size() == static_cast<std::size_t>(L + 1));
  std::vector<double> area(options.bins, 0.0);
  for (std::size_t k = 0; k < roi->faces.size(); ++k)
    area[roi->face_bins[k]] += mesh.face_area(roi->faces[k]);
  for (std::size_t b = 0; b < options.bins; ++b)
    CHECK(area[b] == doctest::Approx(expected[b]).epsilon(1e-12));
  const double total = expected[0] + expected[1] + expected[2] + expected[3];
  CHECK(total > 0.8 * tube_area);  // the filter trims only the ends
  auto map = bm::pair_map(mesh, p, q, options);
  REQUIRE(map.ok());
  for (std::size_t b = 0; b < options.bins; ++b)
    CHECK(map->values[b] == doctest::Approx(expected[b] / total).epsilon(1e-12));
}

TEST_CASE("all-pairs maps equal the plain reference implementation") {
  const mesh_io::MeshData data = test_blob();
  const MeshD mesh = build_ok(data);
  const reference::Graph graph = reference::make_graph(data.positions, data.triangles);
  auto fields = bm::farthest_point_fields(mesh, 10);
  REQUIRE(fields.ok());
  std::vector<reference::Field> ref_fields;
  for (std::uint32_t s : fields->sources) ref_fields.push_back(reference::dijkstra(graph, {s}));
  for (bm::Region region : {bm::Region::path, bm::Region::fuzzy}) {
    bm::MapOptions options;
    options.region = region;
    auto maps = bm::bilateral_maps(mesh, *fields, options);
    REQUIRE(maps.ok());
    std::size_t compared = 0;
    double worst = 0;
    for (std::size_t k = 0; k < maps->map_count(); ++k) {
      const auto [i, j] = maps->pair_of(k);
      reference::Layout layout;
      layout.fuzzy = region == bm::Region::fuzzy;
      const auto expected = reference::pair_map(graph, ref_fields[i], ref_fields[j],
                                                fields->sources[i], fields->sources[j], layout);
      REQUIRE(expected.size() == options.bins);
      REQUIRE(maps->states[k] == bm::MapState::defined);
      worst = std::max(worst, l1(maps->map(k), expected.data(), options.bins));
      ++compared;
    }
    CHECK(compared == 90);
    CHECK(worst < 1e-9);
  }
}

TEST_CASE("maps sum to one, are directional and lie in [0, 1]") {
  const MeshD mesh = build_ok(test_blob());
  auto fields = bm::farthest_point_fields(mesh, 8);
  auto maps = bm::bilateral_maps(mesh, *fields);
  REQUIRE(maps.ok());
  std::size_t asymmetric = 0;
  for (std::size_t k = 0; k < maps->map_count(); ++k) {
    REQUIRE(maps->states[k] == bm::MapState::defined);
    double sum = 0;
    for (std::size_t b = 0; b < maps->values_per_map(); ++b) {
      const double x = maps->map(k)[b];
      CHECK(x >= 0);
      CHECK(x <= 1);
      sum += x;
    }
    CHECK(sum == doctest::Approx(1.0).epsilon(1e-12));
    const auto [i, j] = maps->pair_of(k);
    if (l1(maps->map(k), maps->map(maps->pair_index(j, i)), maps->values_per_map()) > 0.05)
      ++asymmetric;
  }
  CHECK(asymmetric > maps->map_count() / 2);  // (p, q) and (q, p) differ (Figure 5)
}

TEST_CASE(
    "invariant under rigid motion and uniform scaling, in the paper's layout and the oriented "
    "one") {
  const mesh_io::MeshData data = test_blob();
  const MeshD mesh = build_ok(data);
  const std::vector<std::uint32_t> points = {0, 17, 250, 333, 600};
  const double c = std::cos(0.7), s = std::sin(0.7);
  for (const auto& options : {bm::MapOptions::paper(), bm::MapOptions::oriented()}) {
    auto reference_maps = bm::bilateral_maps(mesh, *bm::geodesic_fields(mesh, points), options);
    REQUIRE(reference_maps.ok());
    for (double scale : {1.0, 1e-3, 250.0}) {
      mesh_io::MeshData moved = data;
      for (std::size_t v = 0; v < moved.vertex_count(); ++v) {
        double* p = &moved.positions[3 * v];
        const double x = p[0], y = p[1];
        p[0] = scale * (c * x - s * y) + 3.0;
        p[1] = scale * (s * x + c * y) - 7.0;
        p[2] = scale * p[2] + 1.5;
      }
      const MeshD other = build_ok(moved);
      auto maps = bm::bilateral_maps(other, *bm::geodesic_fields(other, points), options);
      REQUIRE(maps.ok());
      double worst = 0;
      for (std::size_t k = 0; k < maps->map_count(); ++k) {
        worst = std::max(worst, l1(maps->map(k), reference_maps->map(k), maps->values_per_map()));
      }
      CHECK_MESSAGE(worst < 1e-9, "scale " << scale << ", " << options.size() << " values");
    }
  }
}

TEST_CASE("undefined maps are reported, never NaN") {
  mesh_io::MeshData two = shapes::grid(4, 4);
  for (double x : shapes::grid(2, 2).positions) two.positions.push_back(x + 10);
  for (std::uint32_t v : shapes::grid(2, 2).triangles) two.triangles.push_back(v + 25);
  const MeshD mesh = build_ok(two);
  auto same = bm::pair_map(mesh, 3u, 3u);
  REQUIRE(same.ok());
  CHECK(same->state == bm::MapState::same_point);
  auto apart = bm::pair_map(mesh, 0u, 26u);
  CHECK(apart->state == bm::MapState::unreachable);
  bm::MapOptions thin;
  thin.theta = 1e-6;
  auto empty = bm::pair_map(mesh, 0u, 24u, thin);
  CHECK(empty->state == bm::MapState::empty_region);
  for (const auto* d : {&*same, &*apart, &*empty}) {
    for (double x : d->values) CHECK(x == 0);
  }
  // A pair of repeated feature points in a batch.
  auto fields = bm::geodesic_fields(mesh, std::vector<std::uint32_t>{0, 0, 24, 26});
  auto maps = bm::bilateral_maps(mesh, *fields);
  CHECK(maps->states[maps->pair_index(0, 1)] == bm::MapState::same_point);
  CHECK(maps->states[maps->pair_index(0, 2)] == bm::MapState::defined);
  CHECK(maps->states[maps->pair_index(2, 3)] == bm::MapState::unreachable);
  for (double x : maps->values) CHECK(!std::isnan(x));
}

TEST_CASE("invalid options and vertices are errors") {
  const MeshD mesh = build_ok(shapes::grid(3, 3));
  bm::MapOptions options;
  options.bins = 0;
  CHECK(bm::pair_map(mesh, 0u, 5u, options).status().code() == bm::Error::invalid_argument);
  options = {};
  options.theta = -1;
  CHECK(bm::pair_map(mesh, 0u, 5u, options).status().message() ==
        "theta must be finite and > 0, got -1");
  options = {};
  options.tau = std::nan("");
  CHECK(bm::pair_map(mesh, 0u, 5u, options).status().code() == bm::Error::invalid_argument);
  auto out = bm::pair_map(mesh, 0u, 16u);
  CHECK(out.status().code() == bm::Error::index_out_of_range);
  CHECK(out.status().message() == "q vertex 16 is out of range: the mesh has 16 vertices");
  auto one = bm::geodesic_fields(mesh, std::vector<std::uint32_t>{2});
  CHECK(bm::bilateral_maps(mesh, *one).status().code() == bm::Error::invalid_argument);
}

TEST_CASE("a caller's property replaces face area") {
  const MeshD grid = build_ok(shapes::grid(10, 10));
  std::vector<double> ones(grid.report().input_faces, 1.0);
  auto per_face = bm::face_property_from_faces(grid, ones.data(), ones.size());
  REQUIRE(per_face.ok());
  // Equal areas: counting faces is summing areas.
  auto by_area = bm::pair_map(grid, 0u, 120u);
  auto by_count = bm::pair_map(grid, 0u, 120u, {}, &*per_face);
  CHECK(l1(by_area->values.data(), by_count->values.data(), 20) < 1e-12);
  // A property that is zero on the lower half moves all weight to the upper bins' faces.
  std::vector<double> height(grid.vertex_count());
  for (std::size_t v = 0; v < height.size(); ++v)
    height[v] = grid.position(static_cast<std::uint32_t>(v))[1] >= 5 ? 1.0 : 0.0;
  auto per_vertex = bm::face_property_from_vertices(grid, height.data(), height.size());
  REQUIRE(per_vertex.ok());
  auto weighted = bm::pair_map(grid, 0u, 120u, {}, &*per_vertex);
  CHECK(weighted->state == bm::MapState::defined);
  CHECK(weighted->values[0] == 0);
  ones.pop_back();
  CHECK(bm::face_property_from_faces(grid, ones.data(), ones.size()).status().code() ==
        bm::Error::invalid_argument);
  height[3] = std::nan("");
  CHECK(bm::face_property_from_vertices(grid, height.data(), height.size()).status().message() ==
        "the vertex property of vertex 3 is nan: a property is a weight, finite and >= 0");
}

TEST_CASE("batch results are bit-identical for every thread count") {
  const MeshD mesh = build_ok(test_blob());
  auto fields1 = bm::farthest_point_fields(mesh, 9);
  for (unsigned threads : {2u, 3u, 0u}) {
    bm::Execution batch;
    batch.threads = threads;
    auto fields = bm::geodesic_fields(mesh, fields1->sources, batch);
    CHECK(fields->vertex_distance == fields1->vertex_distance);
    CHECK(fields->predecessor == fields1->predecessor);
    CHECK(fields->face_distance == fields1->face_distance);
    for (bm::Region region : {bm::Region::path, bm::Region::fuzzy}) {
      bm::MapOptions options;
      options.region = region;
      auto a = bm::bilateral_maps(mesh, *fields1, options);
      auto b = bm::bilateral_maps(mesh, *fields, options, nullptr, batch);
      CHECK(a->values == b->values);
      CHECK(a->states == b->states);
    }
  }
}

TEST_CASE("the maps of a set's first points are copied from a set of those points") {
  // match()'s candidates: farthest-point samples of a larger count begin with those of a
  // smaller one, and the maps between them are the same.
  const MeshD mesh = build_ok(shapes::jittered(shapes::grid(14, 10, 0.1), 0.01, 5));
  auto fields = bm::farthest_point_fields(mesh, 11);
  auto first = bm::farthest_point_fields(mesh, 7);
  REQUIRE(fields);
  REQUIRE(first);
  REQUIRE(std::equal(first->sources.begin(), first->sources.end(), fields->sources.begin()));
  for (const bm::MapOptions& options : {bm::MapOptions::paper(), bm::MapOptions::oriented()}) {
    auto known = bm::bilateral_maps(mesh, *first, options);
    auto whole = bm::bilateral_maps(mesh, *fields, options);
    REQUIRE(known);
    REQUIRE(whole);
    CHECK(std::count(whole->bordered.begin(), whole->bordered.end(), 1) > 0);  // a boundary
    auto extended =
        bm::detail::bilateral_maps_extending(mesh, *fields, options, nullptr, {}, &*known);
    REQUIRE(extended);
    CHECK(extended->values == whole->values);
    CHECK(extended->states == whole->states);
    CHECK(extended->bordered == whole->bordered);
    CHECK(bm::detail::known_prefix(mesh, *fields, whole->recipe, &*known) == 7);
    // A set of other points, of another mesh or of another recipe is not a prefix: nothing
    // is copied.
    bm::MapOptions wider = options;
    wider.theta = options.theta + 0.1;
    auto other_recipe = bm::bilateral_maps(mesh, *first, wider);
    REQUIRE(other_recipe);
    CHECK(bm::detail::known_prefix(mesh, *fields, whole->recipe, &*other_recipe) == 0);
    auto other = bm::geodesic_fields(
        mesh, std::vector<std::uint32_t>{fields->sources[1], fields->sources[0]});
    REQUIRE(other);
    auto swapped = bm::bilateral_maps(mesh, *other, options);
    REQUIRE(swapped);
    CHECK(bm::detail::known_prefix(mesh, *fields, whole->recipe, &*swapped) == 0);
    const MeshD moved = build_ok(shapes::jittered(shapes::grid(14, 10, 0.1), 0.02, 5));
    CHECK(bm::detail::known_prefix(moved, *fields, whole->recipe, &*known) == 0);
    auto again =
        bm::detail::bilateral_maps_extending(mesh, *fields, options, nullptr, {}, &*swapped);
    REQUIRE(again);
    CHECK(again->values == whole->values);
  }
}

TEST_CASE("progress is reported and can cancel") {
  const MeshD mesh = build_ok(test_blob());
  auto fields = bm::farthest_point_fields(mesh, 6);
  bm::Execution batch;
  std::size_t calls = 0, last = 0;
  batch.progress = [&](std::size_t done, std::size_t total) {
    ++calls;
    last = done;
    CHECK(total == 15);  // unordered pairs of 6 points
    return true;
  };
  CHECK(bm::bilateral_maps(mesh, *fields, {}, nullptr, batch).ok());
  CHECK(calls > 0);
  CHECK(last == 15);
  batch.progress = [](std::size_t done, std::size_t) { return done < 2; };
  CHECK(bm::bilateral_maps(mesh, *fields, {}, nullptr, batch).status().code() ==
        bm::Error::cancelled);
}

TEST_CASE("geodesic maps: concentric bins out to a fraction of the largest distance") {
  const mesh_io::MeshData data = test_blob();
  const MeshD mesh = build_ok(data);
  auto fields = bm::farthest_point_fields(mesh, 5);
  const double largest = fields->largest_distance();
  CHECK(largest > 0);
  for (double scale : {0.2, 0.6, 1.0}) {
    auto maps = bm::geodesic_maps(mesh, *fields, bm::GeodesicMapOptions{scale, 20});
    REQUIRE(maps.ok());
    for (std::size_t i = 0; i < fields->size(); ++i) {
      // Plain sweep over all faces.
      std::vector<double> expected(20, 0.0);
      const double radius = scale * largest;
      for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const double d = fields->face_distances(i)[f];
        if (d <= radius)
          expected[std::min<std::size_t>(static_cast<std::size_t>(d / radius * 20), 19)] +=
              mesh.face_area(f);
      }
      double total = 0;
      for (double x : expected) total += x;
      for (double& x : expected) x /= total;
      CHECK(maps->states[i] == bm::MapState::defined);
      CHECK(l1(maps->map(i), expected.data(), 20) < 1e-12);
    }
  }
  CHECK(bm::geodesic_maps(mesh, *fields, bm::GeodesicMapOptions{0.0}).status().code() ==
        bm::Error::invalid_argument);
}

// The namespace and the functions share no name, so a using-directive leaves every call plain.
namespace using_directive {
using namespace bilateral_map;
TEST_CASE("the API reads plainly after a using-directive") {
  const MeshD mesh = build_ok(shapes::icosphere(2));
  auto one = pair_map(mesh, 0u, 7u);
  REQUIRE(one.ok());
  auto fields = geodesic_fields(mesh, std::vector<std::uint32_t>{0, 7});
  REQUIRE(fields.ok());
  auto all = bilateral_maps(mesh, *fields);
  REQUIRE(all.ok());
  CHECK(all->map_count() == 2);
  CHECK(l1(one->values.data(), all->map(all->pair_index(0, 1)), MapOptions{}.size()) == 0);
}
}  // namespace using_directive
