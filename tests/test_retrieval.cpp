// Retrieval beyond eq. (5): hub-aware rankings, the Collection type, signature files.

#include <cstring>

#include "helpers.hpp"
#include "partial.hpp"

namespace {

using Maps = bm::MapSet<double, std::uint32_t>;
using Collection = bm::Collection<double, std::uint32_t>;

// Five small shapes of two kinds (blobs, spheres) and their 8-point signatures.
std::vector<Maps> signatures() {
  std::vector<Maps> out;
  const std::vector<mesh_io::MeshData> meshes = {
      shapes::jittered(shapes::blob(3), 0.004, 1), shapes::jittered(shapes::blob(3), 0.01, 2),
      shapes::jittered(shapes::icosphere(3), 0.004, 3),
      shapes::jittered(shapes::icosphere(3), 0.01, 4), shapes::jittered(shapes::blob(3), 0.02, 5)};
  for (const auto& m : meshes) {
    auto sig = bm::retrieval_signature(build_ok(m), 8);
    REQUIRE(sig.ok());
    out.push_back(std::move(*sig));
  }
  return out;
}

// A file of format version 3 as version 2 wrote it: 8 bytes fewer at `at` (the name's length
// of a signature, the query points of a collection), its header resealed.
std::vector<unsigned char> as_version_2(std::vector<unsigned char> file, std::size_t at) {
  file.erase(file.begin() + static_cast<std::ptrdiff_t>(at),
             file.begin() + static_cast<std::ptrdiff_t>(at + 8));
  file[8] = 2;
  const std::uint64_t length = file.size() - 40,
                      hash = bm::detail::fnv1a(file.data() + 40, file.size() - 40);
  for (unsigned i = 0; i < 8; ++i) {
    file[24 + i] = static_cast<unsigned char>(length >> (8 * i));
    file[32 + i] = static_cast<unsigned char>(hash >> (8 * i));
  }
  return file;
}

bm::SignatureRecipe recipe_of(std::size_t points) {
  bm::SignatureRecipe recipe;
  recipe.points = points;
  return recipe;
}

// The order of the shapes other than q under a ranking, from a distance matrix.
std::vector<std::size_t> order(const std::vector<std::vector<double>>& d, std::size_t q,
                               bm::Ranking ranking, std::size_t k) {
  auto others = [&](std::size_t x) {
    std::vector<double> row;
    for (std::size_t y = 0; y < d.size(); ++y)
      if (y != x) row.push_back(d[x][y]);
    return row;
  };
  const double rq = bm::neighbourhood_radius(others(q), k);
  std::vector<std::pair<double, std::size_t>> scored;
  for (std::size_t x = 0; x < d.size(); ++x) {
    if (x != q)
      scored.push_back(
          {bm::ranking_score(d[q][x], rq, bm::neighbourhood_radius(others(x), k), ranking), x});
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::size_t> out;
  for (const auto& s : scored) out.push_back(s.second);
  return out;
}

}  // namespace

TEST_CASE("local scaling and CSLS demote a hub that eq. (5) ranks first for every query") {
  // Shapes 0-2 are of class A, 3-5 of class B, 6 and 7 a pair of hubs: 3 from everything,
  // nearer than any shape's own class mates (4); A and B are 10 apart; the hubs 0.1 apart.
  const std::size_t n = 8;
  std::vector<std::vector<double>> d(n, std::vector<double>(n, 0));
  for (std::size_t x = 0; x < n; ++x) {
    for (std::size_t y = 0; y < n; ++y) {
      if (x == y) continue;
      const bool hub_x = x >= 6, hub_y = y >= 6;
      d[x][y] = hub_x && hub_y ? 0.1 : hub_x || hub_y ? 3.0 : (x < 3) == (y < 3) ? 4.0 : 10.0;
    }
  }
  for (std::size_t q = 0; q < 6; ++q) {
    CHECK(order(d, q, bm::Ranking::set_distance, 1).front() == 6);  // the hub, for every query
    for (bm::Ranking ranking : {bm::Ranking::local_scaling, bm::Ranking::csls}) {
      const std::size_t first = order(d, q, ranking, 1).front();
      CHECK((first < 3) == (q < 3));  // a class mate
      CHECK(first < 6);
    }
  }
  // The radii: the mean of the k smallest finite distances.
  CHECK(bm::neighbourhood_radius(std::vector<double>{4, 3, 10, 3}, 2) == 3);
  CHECK(bm::neighbourhood_radius(std::vector<double>{4, std::numeric_limits<double>::infinity()},
                                 5) == 4);
  CHECK(std::isinf(bm::neighbourhood_radius(std::vector<double>{}, 3)));
  CHECK(bm::ranking_score(4.0, 2.0, 8.0, bm::Ranking::local_scaling) == 1.0);
  CHECK(bm::ranking_score(4.0, 2.0, 8.0, bm::Ranking::csls) == -1.0);
  CHECK(bm::ranking_score(4.0, 0.0, 8.0, bm::Ranking::local_scaling) ==
        4.0);  // no usable radius: d
}

TEST_CASE("a Collection ranks as rank_collection does, keeps exact radii and grows") {
  const std::vector<Maps> sigs = signatures();
  bm::RankingOptions two = bm::RankingOptions::hub_aware();
  two.neighbours = 2;
  Collection growing(recipe_of(8), two);
  std::vector<double> previous;
  for (std::size_t i = 0; i < sigs.size(); ++i) {
    REQUIRE(growing.add(sigs[i], "shape" + std::to_string(i)).ok());
    // Once a shape has k others, adding a shape can only lower its radius.
    for (std::size_t x = 0; x < previous.size() && previous.size() > 2; ++x)
      CHECK(growing.radius(x) <= previous[x]);
    previous.clear();
    for (std::size_t x = 0; x < growing.size(); ++x) previous.push_back(growing.radius(x));
  }
  Collection held(recipe_of(8), bm::RankingOptions::hub_aware());
  for (std::size_t i = 0; i < sigs.size(); ++i)
    REQUIRE(held.add(sigs[i], "shape" + std::to_string(i)).ok());
  REQUIRE(held.size() == 5);
  CHECK(held.name(3) == "shape3");
  // Each radius is the mean of the member's k smallest exact distances (k = 10 > 4 others).
  for (std::size_t x = 0; x < sigs.size(); ++x) {
    double sum = 0;
    for (std::size_t y = 0; y < sigs.size(); ++y)
      if (y != x) sum += *bm::set_distance(sigs[x], sigs[y]);
    CHECK(held.radius(x) == doctest::Approx(sum / 4).epsilon(1e-12));
  }
  for (const bm::RankingOptions& options :
       {bm::RankingOptions::paper(), bm::RankingOptions::hub_aware()}) {
    Collection same(recipe_of(8), options);
    for (std::size_t i = 0; i < sigs.size(); ++i)
      REQUIRE(same.add(sigs[i], std::to_string(i)).ok());
    auto a = same.rank(sigs[1]);
    auto b = bm::rank_collection(sigs[1], sigs, options);
    REQUIRE(a->size() == 5);
    REQUIRE(b->size() == 5);
    for (std::size_t k = 0; k < 5; ++k) {
      CHECK((*a)[k].shape == (*b)[k].shape);
      CHECK((*a)[k].score == (*b)[k].score);
      CHECK((*a)[k].distance == *bm::set_distance(sigs[1], sigs[(*a)[k].shape]));
    }
    CHECK((*a)[0].shape == 1);  // the query itself, at distance 0
  }
  // A member ranked against the others: itself left out, a shape of its kind first.
  auto member = held.rank(sigs[0], 0);
  REQUIRE(member->size() == 4);
  for (const auto& r : *member) CHECK(r.shape != 0);
  CHECK(((*member)[0].shape == 1 || (*member)[0].shape == 4));
  // A shortlist as large as the collection changes nothing; a smaller one ranks only its shapes.
  bm::RankingOptions listed = bm::RankingOptions::hub_aware();
  listed.shortlist = 5;
  Collection wide(recipe_of(8), listed);
  listed.shortlist = 2;
  Collection narrow(recipe_of(8), listed);
  for (std::size_t i = 0; i < sigs.size(); ++i) {
    REQUIRE(wide.add(sigs[i], std::to_string(i)).ok());
    REQUIRE(narrow.add(sigs[i], std::to_string(i)).ok());
  }
  auto all = held.rank(sigs[2]), w = wide.rank(sigs[2]), few = narrow.rank(sigs[2]);
  REQUIRE(w->size() == 5);
  for (std::size_t k = 0; k < 5; ++k) CHECK((*w)[k].shape == (*all)[k].shape);
  REQUIRE(few->size() == 2);
  CHECK((*few)[0].shape == 2);  // the query itself has the nearest summary
}

TEST_CASE("among more than 8 x shortlist members, summary vectors narrow the shortlist first") {
  const std::vector<Maps> sigs = signatures();
  // Each vector is, per quantile, a histogram over the maps: 5 histograms summing to 1.
  std::vector<double> vector;
  bm::detail::append_summary_vector(sigs[0], vector);
  REQUIRE(vector.size() == bm::detail::vector_length);
  double sum = 0;
  for (double v : vector) {
    CHECK(v >= 0);
    sum += v;
  }
  CHECK(sum == doctest::Approx(5.0));
  // 25 members: each signature and 4 copies with every value scaled by 1 +- 2% (then
  // renormalised); a shortlist of 2 makes the vector stage keep 16 of the 24 others.
  bm::RankingOptions listed = bm::RankingOptions::hub_aware();
  listed.shortlist = 2;
  Collection held(recipe_of(8), listed);
  for (std::size_t copy = 0; copy < 5; ++copy) {
    for (std::size_t i = 0; i < sigs.size(); ++i) {
      Maps m = sigs[i];
      for (std::size_t k = 0; k < m.map_count() && copy > 0; ++k) {
        double* x = m.values.data() + k * m.values_per_map();
        double total = 0;
        for (std::size_t b = 0; b < m.values_per_map(); ++b)
          total += (x[b] *= 1 + 0.02 * std::sin(double(7 * copy + 3 * b + k)));
        for (std::size_t b = 0; total > 0 && b < m.values_per_map(); ++b) x[b] /= total;
      }
      REQUIRE(held.add(m, std::to_string(i) + "/" + std::to_string(copy)).ok());
    }
  }
  for (std::size_t i = 0; i < sigs.size(); ++i) {
    auto ranked = held.rank(sigs[i]);
    REQUIRE(ranked->size() == 2);
    CHECK((*ranked)[0].shape == i);  // the query itself, at distance 0, survives both stages
    CHECK((*ranked)[0].distance == 0.0);
    // A member left out of its own ranking: one of its copies comes first.
    auto member = held.rank(sigs[i], i);
    REQUIRE(member->size() == 2);
    CHECK((*member)[0].shape % sigs.size() == i);
  }
  // The vectors are made again on loading: a loaded collection ranks alike.
  const std::vector<unsigned char> file = *bm::save_collection(held);
  auto loaded = bm::load_collection<double, std::uint32_t>(file.data(), file.size());
  REQUIRE(loaded.ok());
  for (std::size_t i = 0; i < sigs.size(); ++i) {
    auto a = held.rank(sigs[i], i), b = loaded->rank(sigs[i], i);
    REQUIRE(a->size() == b->size());
    for (std::size_t k = 0; k < a->size(); ++k) CHECK((*a)[k].shape == (*b)[k].shape);
  }
}

TEST_CASE("a collection built in blocks is the collection add() builds, to the bit") {
  const std::vector<Maps> sigs = signatures();
  for (const std::size_t shortlist : {0u, 2u}) {
    bm::RankingOptions ranking = bm::RankingOptions::hub_aware();
    ranking.neighbours = 2;
    ranking.shortlist = shortlist;
    Collection added(recipe_of(8), ranking), blocked(recipe_of(8), ranking);
    for (std::size_t i = 0; i < sigs.size(); ++i) {
      REQUIRE(added.add(sigs[i], std::to_string(i)).ok());
      REQUIRE(blocked.insert(sigs[i], std::to_string(i)).ok());
    }
    // Blocks [0, 2), [2, 5), offered last block first.
    auto early = blocked.distances(0, 2), late = blocked.distances(2, 5);
    REQUIRE(early.ok());
    REQUIRE(late.ok());
    CHECK(early->size() == 1);  // member 1 against member 0
    for (const auto& d : *late) {
      CHECK(d.member < d.added);
      CHECK(d.distance == *bm::set_distance(sigs[d.added], sigs[d.member]));
    }
    REQUIRE(blocked.offer(*late).ok());
    REQUIRE(blocked.offer(*early).ok());
    CHECK(*bm::save_collection(blocked) == *bm::save_collection(added));
  }
  Collection held(recipe_of(8), bm::RankingOptions::hub_aware());
  for (const Maps& m : sigs) REQUIRE(held.insert(m, "m").ok());
  CHECK(!held.distances(3, 6).ok());  // messages: the contract catalogue (test_bad_inputs)
  const std::vector<unsigned char> before = *bm::save_collection(held);
  CHECK(!held.offer({{1, 0, 0.5}, {2, 2, 0.1}}).ok());
  CHECK(*bm::save_collection(held) == before);  // the valid first distance was not offered
  // Eq. (5) needs no radii: no distances to compute.
  Collection plain(recipe_of(8), bm::RankingOptions::paper());
  for (const Maps& m : sigs) REQUIRE(plain.insert(m, "m").ok());
  CHECK(plain.distances(0, 5)->empty());
}

TEST_CASE("the partial distance finds a part's maps in the whole, and ranks by them") {
  // The first 6 farthest-point samples of a mesh are its 6-point sampling, so the 6-point
  // signature's maps are among the 10-point one's: a part of it.
  const MeshD blob = build_ok(shapes::jittered(shapes::blob(3), 0.004, 1));
  auto part = bm::retrieval_signature(blob, 6), whole = bm::retrieval_signature(blob, 10);
  REQUIRE(part.ok());
  REQUIRE(whole.ok());
  CHECK(*bm::partial_distance(*part, *whole) == 0.0);
  CHECK(*bm::partial_distance(*whole, *part) > 0.0);  // directed: the whole's extra maps
  CHECK(*bm::set_distance(*part, *whole) > 0.0);      // eq. (5) counts them too
  // Ranked by the partial distance, the part finds its whole first, at distance 0; the score is
  // the distance plus a quarter of the mean over the better half of the shape's maps of their
  // distance to the nearest of the query's (no radii).
  auto score_of = [](const Maps& query, const Maps& shape) {
    std::vector<double> reverse;
    for (std::size_t c = 0; c < shape.map_count(); ++c) {
      if (shape.states[c] != bm::MapState::defined) continue;
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < query.map_count(); ++k) {
        if (query.states[k] != bm::MapState::defined) continue;
        double d = 0;
        for (std::size_t b = 0; b < shape.values_per_map(); ++b)
          d += std::abs(shape.map(c)[b] - query.map(k)[b]);
        nearest = std::min(nearest, d);
      }
      reverse.push_back(nearest);
    }
    std::sort(reverse.begin(), reverse.end());
    const std::size_t half = std::max<std::size_t>(1, reverse.size() / 2);
    double sum = 0;
    for (std::size_t i = 0; i < half; ++i) sum += reverse[i];
    return *bm::partial_distance(query, shape) + 0.25 * sum / double(half);
  };
  std::vector<Maps> members;
  for (const auto& m :
       {shapes::jittered(shapes::icosphere(3), 0.004, 3),
        shapes::jittered(shapes::blob(3), 0.004, 1), shapes::jittered(shapes::blob(3), 0.02, 5)}) {
    members.push_back(*bm::retrieval_signature(build_ok(m), 10));
  }
  bm::RankingOptions by_part;
  by_part.ranking = bm::Ranking::partial;
  Collection held(recipe_of(10), by_part);
  for (std::size_t i = 0; i < members.size(); ++i)
    REQUIRE(held.add(members[i], std::to_string(i)).ok());
  auto ranked = held.rank(*part);
  REQUIRE(ranked.ok());
  REQUIRE(ranked->size() == 3);
  CHECK((*ranked)[0].shape == 1);
  CHECK((*ranked)[0].distance == 0.0);
  for (const auto& r : *ranked) {
    CHECK(r.score == doctest::Approx(score_of(*part, members[r.shape])).epsilon(1e-12));
    CHECK(r.score > r.distance);
    CHECK(r.distance == *bm::partial_distance(*part, members[r.shape]));
  }
  auto same = bm::rank_collection(*part, members, by_part);
  REQUIRE(same.ok());
  for (std::size_t k = 0; k < 3; ++k) CHECK((*same)[k].shape == (*ranked)[k].shape);
  // A collection of the partial ranking survives its file.
  auto bytes = bm::save_collection(held);
  REQUIRE(bytes.ok());
  auto loaded = bm::load_collection<double, std::uint32_t>(bytes->data(), bytes->size());
  REQUIRE(loaded.ok());
  CHECK(loaded->ranking().ranking == bm::Ranking::partial);
  // Signatures of two layouts do not compare.
  auto oriented = bm::retrieval_signature(blob, 6, bm::MapOptions::oriented());
  REQUIRE(oriented.ok());
  auto mixed = bm::partial_distance(*oriented, *whole);
  REQUIRE_FALSE(mixed.ok());
  CHECK(mixed.status().message().find("the query and the shape") != std::string::npos);
}

// A set of two points (two maps) of `bins` paper-layout bins, with the values given.
Maps two_maps(std::size_t bins, const std::vector<double>& values) {
  Maps set;
  set.recipe.layout.bins = bins;
  set.points = {0, 1};
  set.values = values;
  set.states.assign(2, bm::MapState::defined);
  return set;
}

TEST_CASE("the partial ranking compares a query's maps on the bins away from its boundary") {
  // The query's first map lost the surface of its last two bins: the rest, renormalised, is
  // its counterpart's (distance 0 where all bins give 1). Its second map keeps 0.1 of its
  // surface on closed bins, under least_closed_share, and takes no part.
  Maps query = two_maps(4, {0.5, 0.5, 0, 0, 0.1, 0, 0.45, 0.45});
  query.open_bins = {0, 0, 1, 1, 0, 0, 1, 1};
  const Maps whole = two_maps(4, {0.25, 0.25, 0.25, 0.25, 1, 0, 0, 0});
  Maps plain = query;
  plain.open_bins.clear();  // not known: every bin compared
  CHECK(*bm::partial_distance(plain, whole) == doctest::Approx((1.0 + 0.8) / 2));
  CHECK(*bm::partial_distance(query, whole) == doctest::Approx(0.0));
  // A shape with nothing on the closed bins is as far as maps can be (2).
  const Maps far = two_maps(4, {0, 0, 0.5, 0.5, 0, 0, 0.5, 0.5});
  CHECK(*bm::partial_distance(query, far) == doctest::Approx(2.0));
  // Where no map is left, the query is compared as it is, not refused.
  Maps rim = query;
  rim.open_bins.assign(8, 1);
  CHECK(*bm::partial_distance(rim, whole) == *bm::partial_distance(plain, whole));
  // A list of the wrong length is refused by name.
  Maps short_list = query;
  short_list.open_bins.resize(3);
  auto refused = bm::partial_distance(short_list, whole);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.status().message() ==
        "the query have 3 entries of open_bins for 2 maps of 4 bins; none or one per bin");
}

TEST_CASE("a cut query is nearer its whole on its closed bins, and still ranks it first") {
  // The blob cut by 40%: its maps that meet the cut have open bins, the others none, and a
  // map is bordered exactly when a bin of it is open.
  const mesh_io::MeshData blob = shapes::jittered(shapes::blob(3), 0.004, 1);
  const partial::Partial cut = partial::cut_by_plane(blob, 0.4);
  auto query = bm::retrieval_signature(build_ok(cut.mesh, partial::build_options()), 10);
  REQUIRE(query.ok());
  const std::size_t bins = query->recipe.layout.bins;
  REQUIRE(query->open_bins.size() == query->map_count() * bins);
  std::size_t open_maps = 0;
  for (std::size_t k = 0; k < query->map_count(); ++k) {
    const auto row = query->open_bins.begin() + static_cast<std::ptrdiff_t>(k * bins);
    const bool open = std::find(row, row + static_cast<std::ptrdiff_t>(bins), 1) !=
                      row + static_cast<std::ptrdiff_t>(bins);
    CHECK(open == (query->bordered[k] == 1));
    open_maps += open;
  }
  CHECK(open_maps > 0);
  CHECK(open_maps < query->map_count());
  std::vector<Maps> members;
  for (const auto& m : {shapes::jittered(shapes::icosphere(3), 0.004, 3), blob})
    members.push_back(*bm::retrieval_signature(build_ok(m), 15));
  Maps plain = *query;
  plain.open_bins.clear();
  const double masked = *bm::partial_distance(*query, members[1]);
  const double as_is = *bm::partial_distance(plain, members[1]);
  INFO("to its whole: " << masked << " on closed bins, " << as_is << " on all");
  CHECK(masked < as_is);
  bm::RankingOptions by_part;
  by_part.ranking = bm::Ranking::partial;
  auto ranked = bm::rank_collection(*query, members, by_part);
  REQUIRE(ranked.ok());
  CHECK((*ranked)[0].shape == 1);
}

TEST_CASE("collections refuse what they cannot rank") {
  const std::vector<Maps> sigs = signatures();
  Collection held(recipe_of(8), bm::RankingOptions::hub_aware());
  Maps other = sigs[0];
  other.recipe.layout.bins = 10;
  other.values.resize(other.map_count() * 10);
  other.open_bins.resize(other.map_count() * 10);
  auto status = held.add(other, "odd");
  CHECK(status.code() == bm::Error::invalid_argument);
  CHECK(status.message() ==
        "signature 'odd' and the collection were made differently: layouts 10 x 1 x 1 and 20 x 1 "
        "x 1 (bins along x sides x across)");
  CHECK(held.size() == 0);  // nothing added
  REQUIRE(held.add(sigs[0], "a").ok());
  CHECK(held.rank(other).status().message() ==
        "the query and the collection's signatures were made differently: layouts 10 x 1 x 1 and "
        "20 x 1 x 1 (bins along x sides x across)");
  bm::RankingOptions bad = bm::RankingOptions::hub_aware();
  bad.neighbours = 0;
  CHECK(bm::rank_collection(sigs[0], sigs, bad).status().message() ==
        "neighbours must be between 1 and 1024, got 0");
  Collection empty(recipe_of(8), bm::RankingOptions::hub_aware());
  auto none = empty.rank(sigs[0]);
  REQUIRE(none.ok());
  CHECK(none->empty());
}

TEST_CASE("signatures and collections round-trip through their files bit for bit") {
  const std::vector<Maps> sigs = signatures();
  const std::vector<unsigned char> bytes = *bm::save_signature(sigs[0]);
  CHECK(std::memcmp(bytes.data(), "BMAPSIG\n", 8) == 0);
  auto back = bm::load_signature<double, std::uint32_t>(bytes.data(), bytes.size());
  REQUIRE(back.ok());
  CHECK(back->values == sigs[0].values);
  CHECK(back->states == sigs[0].states);
  CHECK(back->points == sigs[0].points);
  CHECK(back->recipe.layout.size() == sigs[0].recipe.layout.size());
  CHECK(back->mesh_id == sigs[0].mesh_id);
  CHECK(*bm::save_signature(*back) == bytes);
  // Another index type reads the same file.
  auto wide = bm::load_signature<double, std::uint64_t>(bytes.data(), bytes.size());
  REQUIRE(wide.ok());
  CHECK(wide->points.back() == sigs[0].points.back());
  // The shape's name travels with the signature (format version 3).
  CHECK(bytes[8] == 3);
  std::string name = "was here";
  REQUIRE(bm::load_signature<double, std::uint32_t>(bytes.data(), bytes.size(), &name).ok());
  CHECK(name.empty());
  const std::vector<unsigned char> named = *bm::save_signature(sigs[0], "meshes/cat0.off");
  REQUIRE(bm::load_signature<double, std::uint32_t>(named.data(), named.size(), &name).ok());
  CHECK(name == "meshes/cat0.off");
  CHECK(*bm::save_signature(sigs[0], name) == named);
  // A version 2 file (library 0.2: no name after the map set) is still read, with no name.
  const std::vector<unsigned char> old = as_version_2(bytes, bytes.size() - 8);
  name = "was here";
  auto older = bm::load_signature<double, std::uint32_t>(old.data(), old.size(), &name);
  REQUIRE(older.ok());
  CHECK(older->values == sigs[0].values);
  CHECK(name.empty());

  bm::SignatureRecipe denser = recipe_of(8);
  denser.query_points = 5;  // members denser than the queries
  Collection held(denser, bm::RankingOptions::hub_aware());
  for (std::size_t i = 0; i < sigs.size(); ++i)
    REQUIRE(held.add(sigs[i], "shape " + std::to_string(i)).ok());
  const std::vector<unsigned char> file = *bm::save_collection(held);
  auto loaded = bm::load_collection<double, std::uint32_t>(file.data(), file.size());
  REQUIRE(loaded.ok());
  CHECK(*bm::save_collection(*loaded) == file);
  REQUIRE(loaded->size() == held.size());
  CHECK(loaded->name(4) == "shape 4");
  CHECK(loaded->recipe().points == 8);
  CHECK(loaded->recipe().query_points == 5);
  // A version 2 file (library 0.2: no query points) is still read, queries of the members' points.
  const std::vector<unsigned char> old_file = as_version_2(file, 40 + 58);
  auto old_collection =
      bm::load_collection<double, std::uint32_t>(old_file.data(), old_file.size());
  REQUIRE(old_collection.ok());
  CHECK(old_collection->recipe().query_points == 0);
  CHECK(old_collection->size() == held.size());
  CHECK(old_collection->radius(2) == held.radius(2));
  CHECK(loaded->ranking().ranking == bm::Ranking::local_scaling);
  for (std::size_t x = 0; x < held.size(); ++x) CHECK(loaded->radius(x) == held.radius(x));
  auto a = held.rank(sigs[3]), b = loaded->rank(sigs[3]);
  REQUIRE(a->size() == b->size());
  for (std::size_t k = 0; k < a->size(); ++k) {
    CHECK((*a)[k].shape == (*b)[k].shape);
    CHECK((*a)[k].score == (*b)[k].score);
  }
  // A loaded collection grows like the original.
  REQUIRE(loaded->add(sigs[0], "again").ok());
  CHECK(loaded->radius(0) <= held.radius(0));
}
