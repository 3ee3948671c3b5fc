// Geodesics: Dijkstra against closed-form grid distances, multi-source, bounds, paths.

#include "helpers.hpp"

TEST_CASE("single-source Dijkstra matches the closed form on a grid") {
  const int n = 12;
  const double h = 0.5;
  const MeshD mesh = build_ok(shapes::grid(n, n, h));
  for (auto [si, sj] : {std::pair<int, int>{0, 0}, {5, 7}, {12, 3}}) {
    auto d =
        bm::geodesic_distances(mesh, std::vector<std::uint32_t>{shapes::grid_vertex(n, si, sj)});
    REQUIRE(d.ok());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        CHECK((*d)[shapes::grid_vertex(n, i, j)] ==
              doctest::Approx(grid_distance(i - si, j - sj, h)).epsilon(1e-12));
      }
  }
}

TEST_CASE("multi-source distances are the minimum over sources") {
  const int n = 10;
  const MeshD mesh = build_ok(shapes::grid(n, n));
  const std::vector<std::uint32_t> sources = {shapes::grid_vertex(n, 1, 1),
                                              shapes::grid_vertex(n, 8, 6)};
  auto both = bm::geodesic_distances(mesh, sources);
  auto a = bm::geodesic_distances(mesh, std::vector<std::uint32_t>{sources[0]});
  auto b = bm::geodesic_distances(mesh, std::vector<std::uint32_t>{sources[1]});
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    CHECK((*both)[v] == std::min((*a)[v], (*b)[v]));
}

TEST_CASE("a distance bound stops early without changing what it keeps") {
  const MeshD mesh = build_ok(shapes::jittered(shapes::icosphere(3), 0.01));
  auto full = bm::geodesic_distances(mesh, std::vector<std::uint32_t>{0});
  auto near = bm::geodesic_distances(mesh, std::vector<std::uint32_t>{0}, 1.0);
  std::size_t kept = 0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    if ((*full)[v] <= 1.0) {
      CHECK((*near)[v] == (*full)[v]);
      ++kept;
    } else {
      CHECK(std::isinf((*near)[v]));
    }
  }
  CHECK(kept > 10);
  CHECK(kept < mesh.vertex_count());
  CHECK(bm::geodesic_distances(mesh, std::vector<std::uint32_t>{0}, -1.0).status().code() ==
        bm::Error::invalid_argument);
}

TEST_CASE("shortest paths are connected, end at the right vertices and have the right length") {
  const MeshD mesh = build_ok(shapes::jittered(shapes::icosphere(3), 0.01));
  const std::uint32_t s = 3, t = 500;
  auto path = bm::shortest_path(mesh, s, t);
  REQUIRE(path.ok());
  REQUIRE(path->size() >= 2);
  CHECK(path->front() == s);
  CHECK(path->back() == t);
  double length = 0;
  for (std::size_t k = 1; k < path->size(); ++k) {
    const auto a = mesh.position((*path)[k - 1]), b = mesh.position((*path)[k]);
    length += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                        (a[2] - b[2]) * (a[2] - b[2]));
  }
  auto d = bm::geodesic_distances(mesh, std::vector<std::uint32_t>{s});
  CHECK(length == doctest::Approx((*d)[t]).epsilon(1e-12));
  // Great-circle distance on the unit sphere bounds the graph distance from below.
  const auto a = mesh.position(s), b = mesh.position(t);
  CHECK((*d)[t] >=
        std::acos(std::clamp(a[0] * b[0] + a[1] * b[1] + a[2] * b[2], -1.0, 1.0)) * 0.98);
  CHECK(
      bm::shortest_path(mesh, s, static_cast<std::uint32_t>(mesh.vertex_count())).status().code() ==
      bm::Error::index_out_of_range);
}

TEST_CASE("unreachable vertices are at infinity and have no path") {
  mesh_io::MeshData two = shapes::grid(2, 2);
  for (double c : shapes::grid(2, 2).positions) two.positions.push_back(c + 5);
  for (std::uint32_t v : shapes::grid(2, 2).triangles) two.triangles.push_back(v + 9);
  const MeshD mesh = build_ok(two);
  auto path = bm::shortest_path(mesh, 0u, 12u);
  REQUIRE(path.ok());
  CHECK(path->empty());
  auto d = bm::geodesic_distances(mesh, std::vector<std::uint32_t>{0});
  CHECK(std::isinf((*d)[12]));
  CHECK(!std::isnan((*d)[12]));
}

TEST_CASE("face distances are corner means") {
  const MeshD mesh = build_ok(shapes::grid(4, 4));
  auto d = bm::geodesic_distances(mesh, std::vector<std::uint32_t>{0});
  const auto faces = *bm::face_values(mesh, *d);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const auto c = mesh.face_vertices(f);
    CHECK(faces[f] == doctest::Approx(((*d)[c[0]] + (*d)[c[1]] + (*d)[c[2]]) / 3));
  }
}

TEST_CASE("farthest-point sampling is deterministic and spreads out") {
  const MeshD mesh = build_ok(shapes::jittered(shapes::icosphere(3), 0.01));
  auto a = bm::farthest_point_fields(mesh, 12);
  auto b = bm::farthest_point_fields(mesh, 12);
  REQUIRE(a.ok());
  CHECK(a->sources == b->sources);
  CHECK(a->vertex_distance == b->vertex_distance);
  // Each sample is the farthest vertex from the earlier ones, the lowest of equals (a regular
  // grid ties often), whatever the thread count: the capped searches that choose the samples
  // find what full fields find.
  const MeshD grid = build_ok(shapes::grid(9, 7));
  for (const MeshD* m : {&mesh, &grid}) {
    for (unsigned threads : {1u, 2u}) {
      bm::Execution execution;
      execution.threads = threads;
      auto s = bm::farthest_point_fields(*m, 12, {}, execution);
      REQUIRE(s.ok());
      for (std::size_t i = 1; i < s->size(); ++i) {
        std::vector<double> nearest(m->vertex_count(), 1e300);
        for (std::size_t k = 0; k < i; ++k)
          for (std::size_t v = 0; v < m->vertex_count(); ++v)
            nearest[v] = std::min(nearest[v], s->distances(k)[v]);
        const double best = *std::max_element(nearest.begin(), nearest.end());
        CHECK(nearest[s->sources[i]] == best);
        CHECK(std::find(nearest.begin(), nearest.end(), best) - nearest.begin() ==
              static_cast<std::ptrdiff_t>(s->sources[i]));
      }
    }
  }
  // The fields equal independent single-source runs.
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto d = bm::geodesic_distances(mesh, std::vector<std::uint32_t>{a->sources[i]});
    CHECK(std::equal(d->begin(), d->end(), a->distances(i)));
  }
  CHECK(bm::farthest_point_fields(mesh, 0).status().code() == bm::Error::invalid_argument);
  CHECK(bm::farthest_point_fields(build_ok(shapes::grid(1, 1)), 5).status().code() ==
        bm::Error::invalid_argument);
}

TEST_CASE("farthest-point sampling by spacing stops where the samples cover the shape") {
  const MeshD mesh = build_ok(shapes::jittered(shapes::icosphere(3), 0.01));
  auto by_count = bm::farthest_point_fields(mesh, 40);
  REQUIRE(by_count.ok());
  // Each count's spacing is what the next sample would be from the earlier ones: it does not
  // grow as samples are added.
  const double spacing_12 = bm::farthest_point_fields(mesh, 12)->spacing();
  CHECK(by_count->spacing() <= spacing_12);
  CHECK(by_count->spacing() > 0);
  // Sampling at the spacing of 12 samples gives those 12 samples again (a prefix of the
  // count's order), however many more it may take.
  bm::SamplingOptions options;
  options.spacing = spacing_12;
  auto by_spacing = bm::farthest_point_fields(mesh, 40, options);
  REQUIRE(by_spacing.ok());
  CHECK(by_spacing->size() == 12);
  CHECK(std::equal(by_spacing->sources.begin(), by_spacing->sources.end(),
                   by_count->sources.begin()));
  CHECK(by_spacing->spacing() <= spacing_12);
  // The count is the most; min_samples the fewest.
  CHECK(bm::farthest_point_fields(mesh, 5, options)->size() == 5);
  options.spacing = 1e9;  // one sample would do
  CHECK(bm::farthest_point_fields(mesh, 40, options)->size() == 2);
  options.min_samples = 7;
  CHECK(bm::farthest_point_fields(mesh, 40, options)->size() == 7);
  // Twice the sphere's size at twice the spacing: the same samples (the caller's units).
  mesh_io::MeshData big = shapes::jittered(shapes::icosphere(3), 0.01);
  for (double& x : big.positions) x *= 2;
  options = {};
  options.spacing = 2 * spacing_12;
  CHECK(bm::farthest_point_fields(build_ok(big), 40, options)->sources == by_spacing->sources);
}

TEST_CASE("the solver reuses its buffers across runs") {
  const MeshD mesh = build_ok(shapes::grid(6, 6));
  bm::GeodesicSolver<double, std::uint32_t> solver(mesh);
  REQUIRE(solver.run(0u).ok());
  const double far = *solver.distance(48u);
  REQUIRE(solver.run(48u, 2.0).ok());
  CHECK(*solver.distance(48u) == 0);
  CHECK(std::isinf(*solver.distance(0u)));
  REQUIRE(solver.run(0u).ok());
  CHECK(*solver.distance(48u) == far);
  CHECK(solver.run(49u).code() == bm::Error::index_out_of_range);
}
