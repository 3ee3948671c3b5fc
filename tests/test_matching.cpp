// Matching and retrieval: the pruned nearest-map search equals brute force; voting recovers
// known correspondences; the set distance of eq. (5) behaves as a distance.

#include <random>

#include "helpers.hpp"

namespace {

template <class Scalar>
bm::MapSet<Scalar, std::uint32_t> random_set(std::size_t points, std::size_t bins, unsigned seed,
                                             bool with_duplicates) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  bm::MapSet<Scalar, std::uint32_t> set;
  for (std::size_t i = 0; i < points; ++i) set.points.push_back(static_cast<std::uint32_t>(i));
  set.recipe.layout.bins = bins;
  const std::size_t count = points * (points - 1);
  set.states.assign(count, bm::MapState::defined);
  set.values.resize(count * bins);
  for (std::size_t k = 0; k < count; ++k) {
    Scalar* h = set.values.data() + k * bins;
    if (with_duplicates && k % 7 == 3) {
      std::copy(h - 3 * bins, h - 2 * bins, h);  // an exact copy of an earlier map: a tie
      continue;
    }
    Scalar sum = 0;
    for (std::size_t b = 0; b < bins; ++b) sum += h[b] = static_cast<Scalar>(u(rng) * u(rng));
    for (std::size_t b = 0; b < bins; ++b) h[b] /= sum;
    if (k % 11 == 5) set.states[k] = bm::MapState::empty_region;
  }
  return set;
}

template <class Scalar>
std::pair<std::size_t, Scalar> brute_force(const bm::MapSet<Scalar, std::uint32_t>& set,
                                           const Scalar* q) {
  std::size_t best_id = bm::npos;
  Scalar best = std::numeric_limits<Scalar>::infinity();
  for (std::size_t k = 0; k < set.map_count(); ++k) {
    if (set.states[k] != bm::MapState::defined) continue;
    Scalar d = 0;
    for (std::size_t b = 0; b < set.values_per_map(); ++b) d += std::abs(q[b] - set.map(k)[b]);
    if (d < best) {
      best = d;
      best_id = k;
    }
  }
  return {best_id, best};
}

}  // namespace

TEST_CASE_TEMPLATE("the pruned nearest-map search returns exactly the brute-force answer", Scalar,
                   float, double) {
  for (std::size_t bins : {1u, 7u, 20u, 30u}) {
    const auto a = random_set<Scalar>(12, bins, 1, false);
    const auto b = random_set<Scalar>(15, bins, 2, true);
    const bm::NearestMap<Scalar> index(b);
    for (std::size_t k = 0; k < a.map_count(); ++k) {
      const auto expected = brute_force(b, a.map(k));
      const auto got = index.nearest(a.map(k));
      CHECK(got.first == expected.first);
      CHECK(got.second == expected.second);
    }
    // Queries equal to members (distance 0, with ties among duplicates).
    for (std::size_t k = 0; k < b.map_count(); k += 5) {
      CHECK(index.nearest(b.map(k)).first == brute_force(b, b.map(k)).first);
    }
    // A hint, good, bad, a tie's other member or out of range, changes nothing.
    for (std::size_t k = 0; k < a.map_count(); k += 3) {
      const auto expected = brute_force(b, a.map(k));
      for (std::size_t hint :
           {expected.first, std::size_t{0}, b.map_count() - 1, b.map_count(), std::size_t(-1)}) {
        const auto got = index.nearest(a.map(k), hint);
        CHECK(got.first == expected.first);
        CHECK(got.second == expected.second);
      }
    }
    for (std::size_t k = 3; k < b.map_count(); k += 7) {  // duplicates: hint the later copy
      CHECK(index.nearest(b.map(k), k).first == brute_force(b, b.map(k)).first);
    }
  }
  // Descriptors far from unit mass (the dense step's distance vectors): still exact.
  auto large = random_set<Scalar>(10, 20, 3, true);
  for (Scalar& x : large.values) x *= Scalar(5000);
  const bm::NearestMap<Scalar> large_index(large);
  const auto queries = random_set<Scalar>(6, 20, 4, false);
  for (std::size_t k = 0; k < queries.map_count(); ++k) {
    std::vector<Scalar> q(queries.map(k), queries.map(k) + 20);
    for (Scalar& x : q) x *= Scalar(5000);
    const auto got = large_index.nearest(q.data());
    const auto expected = brute_force(large, q.data());
    CHECK(got.first == expected.first);
    CHECK(got.second == expected.second);
  }
  const bm::NearestMap<Scalar> empty{bm::MapSet<Scalar, std::uint32_t>{}};
  Scalar q[1] = {1};
  CHECK(std::isinf(empty.nearest(q).second));
}

TEST_CASE("voting matches a shape to itself and to a renumbered, moved copy") {
  const mesh_io::MeshData data = test_blob();
  const MeshD mesh = build_ok(data);
  auto fields = bm::farthest_point_fields(mesh, 12);
  auto maps = bm::bilateral_maps(mesh, *fields);
  auto self = bm::vote_correspondence(*maps, *maps);
  REQUIRE(self.ok());
  REQUIRE(self->size() == 12);
  for (const auto& m : *self) {
    CHECK(m.a == m.b);
    CHECK(m.votes == 2 * 11);
  }
  // Renumber the vertices (reverse order) and move the copy rigidly.
  mesh_io::MeshData copy = data;
  const std::size_t n = data.vertex_count();
  for (std::size_t v = 0; v < n; ++v) {
    const double* p = &data.positions[3 * v];
    double* q = &copy.positions[3 * (n - 1 - v)];
    q[0] = -p[1] + 4;
    q[1] = p[0];
    q[2] = p[2] - 1;
  }
  for (auto& v : copy.triangles) v = static_cast<std::uint32_t>(n - 1 - v);
  const MeshD other = build_ok(copy);
  std::vector<std::uint32_t> mapped;
  for (auto s : fields->sources) mapped.push_back(static_cast<std::uint32_t>(n - 1 - s));
  std::reverse(mapped.begin(), mapped.end());  // and list the features in another order
  auto other_maps = bm::bilateral_maps(other, *bm::geodesic_fields(other, mapped));
  auto matches = bm::vote_correspondence(*maps, *other_maps);
  REQUIRE(matches->size() == 12);
  for (const auto& m : *matches) CHECK(m.b == n - 1 - m.a);
  // Ranked by votes.
  for (std::size_t k = 1; k < matches->size(); ++k)
    CHECK((*matches)[k - 1].votes >= (*matches)[k].votes);
}

TEST_CASE("voting is one-to-one and identical for every thread count") {
  const MeshD a = build_ok(test_blob());
  const MeshD b = build_ok(shapes::jittered(shapes::blob(3), 0.02, 3));
  auto ma = bm::bilateral_maps(a, *bm::farthest_point_fields(a, 15));
  auto mb = bm::bilateral_maps(b, *bm::farthest_point_fields(b, 15));
  auto one = bm::vote_correspondence(*ma, *mb);
  bm::Execution two;
  two.threads = 2;
  auto other = bm::vote_correspondence(*ma, *mb, two);
  REQUIRE(one->size() == other->size());
  std::vector<int> used_a(15, 0), used_b(15, 0);
  for (std::size_t k = 0; k < one->size(); ++k) {
    CHECK((*one)[k].a == (*other)[k].a);
    CHECK((*one)[k].b == (*other)[k].b);
    CHECK(++used_a[(*one)[k].feature_a] == 1);
    CHECK(++used_b[(*one)[k].feature_b] == 1);
  }
}

TEST_CASE("nearest matching of geodesic maps") {
  const MeshD mesh = build_ok(test_blob());
  auto fields = bm::farthest_point_fields(mesh, 10);
  auto maps = bm::geodesic_maps(mesh, *fields, bm::GeodesicMapOptions{0.6});
  auto matches = bm::nearest_correspondence(*maps, *maps);
  REQUIRE(matches->size() == 10);
  for (const auto& m : *matches) {
    CHECK(m.a == m.b);
    CHECK(m.distance == 0);
  }
  auto bilateral = bm::bilateral_maps(mesh, *fields);
  CHECK(bm::nearest_correspondence(*bilateral, *maps).status().code() ==
        bm::Error::invalid_argument);
  CHECK(bm::vote_correspondence(*maps, *maps).status().code() == bm::Error::invalid_argument);
}

TEST_CASE("set distance (eq. 5) and ranking") {
  const MeshD a = build_ok(test_blob());
  const MeshD b = build_ok(shapes::jittered(shapes::blob(3), 0.01, 4));
  const MeshD c = build_ok(shapes::jittered(shapes::icosphere(3), 0.004, 4));
  std::vector<bm::MapSet<double, std::uint32_t>> collection;
  for (const MeshD* m : {&a, &b, &c}) {
    auto sig = bm::retrieval_signature(*m, 8);
    REQUIRE(sig.ok());
    collection.push_back(std::move(*sig));
  }
  CHECK(*bm::set_distance(collection[0], collection[0]) == 0);
  const double ab = *bm::set_distance(collection[0], collection[1]);
  CHECK(ab == doctest::Approx(*bm::set_distance(collection[1], collection[0])));
  CHECK(ab > 0);
  // Brute force eq. (5).
  double expected = 0;
  for (int dir = 0; dir < 2; ++dir) {
    const auto& from = collection[dir == 0 ? 0 : 1];
    const auto& to = collection[dir == 0 ? 1 : 0];
    for (std::size_t k = 0; k < from.map_count(); ++k)
      expected += brute_force(to, from.map(k)).second;
  }
  CHECK(ab == doctest::Approx(expected).epsilon(1e-12));
  // Undefined maps take no part on either side; with none defined on a side, +infinity.
  auto holed_a = collection[0], holed_b = collection[1];
  for (std::size_t k = 0; k < holed_a.map_count(); k += 3)
    holed_a.states[k] = bm::MapState::empty_region;
  for (std::size_t k = 1; k < holed_b.map_count(); k += 4)
    holed_b.states[k] = bm::MapState::unreachable;
  double holed = 0;
  for (int dir = 0; dir < 2; ++dir) {
    const auto& from = dir == 0 ? holed_a : holed_b;
    const auto& to = dir == 0 ? holed_b : holed_a;
    for (std::size_t k = 0; k < from.map_count(); ++k) {
      if (from.states[k] == bm::MapState::defined) holed += brute_force(to, from.map(k)).second;
    }
  }
  CHECK(*bm::set_distance(holed_a, holed_b) == doctest::Approx(holed).epsilon(1e-12));
  CHECK(*bm::set_distance(holed_b, holed_a) == doctest::Approx(holed).epsilon(1e-12));
  for (auto& state : holed_b.states) state = bm::MapState::empty_region;
  CHECK(*bm::set_distance(holed_a, holed_b) == std::numeric_limits<double>::infinity());
  CHECK(*bm::set_distance(holed_b, holed_a) == std::numeric_limits<double>::infinity());
  auto ranked = bm::rank_collection(collection[0], collection);
  REQUIRE(ranked->size() == 3);
  CHECK((*ranked)[0].shape == 0);
  CHECK((*ranked)[1].shape == 1);  // the other blob is nearer than the sphere
  CHECK((*ranked)[1].score < (*ranked)[2].score);
  CHECK((*ranked)[1].distance == (*ranked)[1].score);  // eq. (5): the score is the distance
}
