// Consistent correspondence (eq. 2-3): re-posed, symmetric and partial copies with exact ground
// truth, planted wrong candidates, threads.

#include <set>

#include "figure.hpp"
#include "partial.hpp"
#include "helpers.hpp"

namespace {

using Matches = bm::Matches<double, std::uint32_t>;

struct Shape {
  MeshD mesh;
  bm::GeodesicFields<double, std::uint32_t> fields;
  bm::MapSet<double, std::uint32_t> maps;
};

Shape shape_of(const mesh_io::MeshData& data, std::size_t features = 40) {
  Shape s{build_ok(data), {}, {}};
  auto fields = bm::farthest_point_fields(s.mesh, features);
  REQUIRE(fields.ok());
  auto maps = bm::bilateral_maps(s.mesh, *fields, bm::MapOptions::oriented());
  REQUIRE(maps.ok());
  s.fields = std::move(*fields);
  s.maps = std::move(*maps);
  return s;
}

Matches consistent(const Shape& a, const Shape& b, const bm::ConsistentOptions& options = {},
                   const bm::Execution& execution = {}) {
  auto matches =
      bm::consistent_correspondence(a.maps, a.fields, b.maps, b.fields, options, execution);
  REQUIRE_MESSAGE(matches.ok(), matches.status().message());
  return std::move(*matches);
}

// The geodesic distance on `mesh` between two of its vertices, / sqrt(area).
double error_on(const MeshD& mesh, std::uint32_t from, std::uint32_t to) {
  bm::GeodesicSolver<double, std::uint32_t> solver(mesh);
  REQUIRE(solver.run(from).ok());
  return solver.distance_id(to) / std::sqrt(mesh.total_area());
}

// The vertex of `mesh` nearest to v's position with its coordinates multiplied by `signs`.
std::uint32_t reflected(const MeshD& mesh, std::uint32_t v, std::array<double, 3> signs) {
  const auto p = mesh.position(v);
  std::uint32_t best = v;
  double nearest = 1e300;
  for (std::uint32_t u = 0; u < mesh.vertex_count(); ++u) {
    const auto q = mesh.position(u);
    double d = 0;
    for (std::size_t k = 0; k < 3; ++k) d += (q[k] - signs[k] * p[k]) * (q[k] - signs[k] * p[k]);
    if (d < nearest) nearest = d, best = u;
  }
  return best;
}

// The figure posed, rotated and scaled: vertex v is the same point of the body as v of rest.
mesh_io::MeshData posed(const mesh_io::MeshData& rest, double scale) {
  mesh_io::MeshData m = figure::pose(rest, {-0.9, 0.6, 0.45, -0.35});
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const double x = m.positions[3 * v], y = m.positions[3 * v + 1];
    m.positions[3 * v] = scale * (std::cos(0.6) * x - std::sin(0.6) * y);
    m.positions[3 * v + 1] = scale * (std::sin(0.6) * x + std::cos(0.6) * y) + 5;
    m.positions[3 * v + 2] *= scale;
  }
  return m;
}

// Every match is right: within 0.15 of its true image (40 features lie about 0.16 apart, so a
// wrong feature is farther) and 9 in 10 within the evaluation's 0.10 (what is left is the
// features' sampling, which location reduces but cannot remove on a coarse mesh).
template <class Truth>
void check_right(const Matches& matches, const MeshD& b, Truth truth) {
  std::size_t within = 0;
  for (const auto& m : matches) {
    const double error = error_on(b, m.b, truth(m.a));
    CHECK(error < 0.15);
    within += error < 0.1;
  }
  CHECK(static_cast<double>(within) >= 0.9 * static_cast<double>(matches.size()));
}

// Checks the list's form: matches one-to-one in features, scores in [0, 1], best first.
void check_form(const Matches& matches) {
  std::set<std::size_t> a, b;
  for (std::size_t k = 0; k < matches.size(); ++k) {
    CHECK(a.insert(matches[k].feature_a).second);
    CHECK(b.insert(matches[k].feature_b).second);
    CHECK((matches[k].score >= 0 && matches[k].score <= 1));
    if (k > 0) CHECK(matches[k - 1].score >= matches[k].score);
  }
}

}  // namespace

TEST_CASE("consistent correspondence matches a re-posed copy fully right") {
  const mesh_io::MeshData rest = figure::make(0.09);
  const Shape a = shape_of(rest), b = shape_of(posed(rest, 2.0));
  const Matches matches = consistent(a, b);
  check_form(matches);
  CHECK(matches.size() >= 28);  // of 40 features: a correspondence, not a few sure matches
  check_right(matches, b.mesh, [](std::uint32_t v) { return v; });
  // Each match lies near the feature of B it was found through (within their spacing).
  for (const auto& m : matches) CHECK(error_on(b.mesh, m.b, b.fields.sources[m.feature_b]) < 0.2);
}

TEST_CASE("a left-right symmetric shape and its re-posed copy: no match is flipped") {
  // The figure is symmetric about x = 0: its mirror vertex is the one nearest to (-x, y, z).
  const mesh_io::MeshData rest = figure::make(0.09);
  const MeshD rest_mesh = build_ok(rest);
  auto mirror = [&](std::uint32_t v) { return reflected(rest_mesh, v, {-1, 1, 1}); };
  const Shape a = shape_of(rest), b = shape_of(posed(rest, 1.0));
  const Matches matches = consistent(a, b);
  REQUIRE(matches.size() >= 28);
  std::size_t sided = 0;
  for (const auto& m : matches) {
    const std::uint32_t twin = mirror(m.a);
    if (error_on(b.mesh, twin, m.a) < 0.15) continue;  // near the plane of symmetry
    ++sided;
    CHECK(error_on(b.mesh, m.b, m.a) < error_on(b.mesh, m.b, twin));
  }
  CHECK(sided >= 10);
}

TEST_CASE("kept away from the right map, a figure and its re-posed copy match by its half turn") {
  // The figure lies in z = 0, so turning it half around the y axis, (x, y, z) -> (-x, y, -z),
  // keeps it, and its orientation: the turn is no mirror. match()'s rival matching keeps each
  // feature of A beyond 1.5 spacings of where a map takes it; away from the right map (vertex
  // v of the posed copy is v of the rest) that leaves the half turn, whose images lie across
  // the body, and the maps' sides rule out the mirror.
  const mesh_io::MeshData rest = figure::make(0.09);
  const Shape a = shape_of(rest), b = shape_of(posed(rest, 1.0));
  auto turned = [&](std::uint32_t v) { return reflected(a.mesh, v, {-1, 1, -1}); };
  const std::size_t na = a.fields.size(), nb = b.fields.size();
  const double radius = 1.5 * bm::detail::feature_spacing(b.fields);
  bm::detail::Allowed away{std::vector<char>(na * nb), nb};
  for (std::size_t p = 0; p < na; ++p)
    for (std::size_t r = 0; r < nb; ++r)
      away.mask[p * nb + r] = !(b.fields.distances(r)[a.fields.sources[p]] < radius);
  const bm::ConsistentOptions options;
  auto votes = bm::detail::consistent_votes(a.maps, b.maps, options, bm::Execution{});
  REQUIRE(votes.ok());
  auto found = bm::detail::consistent_matching(a.maps, a.fields, b.maps, b.fields, options, away,
                                               *votes, bm::Execution{});
  REQUIRE_MESSAGE(found.ok(), found.status().message());
  // Every feature far from its own half turn finds it; none takes a feature it may not.
  std::size_t apart = 0, right = 0;
  for (const auto& m : *found) {
    CHECK(away(m.feature_a, m.feature_b));
    if (error_on(b.mesh, m.a, turned(m.a)) < 0.25) continue;  // near the turn's axis
    ++apart;
    right += error_on(b.mesh, m.b, turned(m.a)) < 0.12;
  }
  CHECK(apart >= 15);
  CHECK(right >= apart * 9 / 10);
  // With no mask, the same as consistent_correspondence.
  auto plain = bm::detail::consistent_matching(a.maps, a.fields, b.maps, b.fields, options,
                                               bm::detail::Allowed{}, *votes, bm::Execution{});
  REQUIRE(plain.ok());
  // Votes of other features are refused, by name.
  auto other =
      bm::detail::consistent_matching(a.maps, a.fields, b.maps, b.fields, options,
                                      bm::detail::Allowed{}, bm::detail::Votes{}, bm::Execution{});
  REQUIRE_FALSE(other.ok());
  CHECK(other.status().message().find("votes") != std::string::npos);
  const Matches direct = consistent(a, b);
  REQUIRE(plain->size() == direct.size());
  for (std::size_t k = 0; k < direct.size(); ++k) CHECK((*plain)[k].b == direct[k].b);
}

TEST_CASE("planted wrong candidates are rejected") {
  // Eight candidates per feature: most are wrong, and they are all offered to the spectral
  // step; what comes out is still right.
  const mesh_io::MeshData rest = figure::make(0.09);
  const Shape a = shape_of(rest), b = shape_of(posed(rest, 1.0));
  bm::ConsistentOptions options;
  options.candidates = 8;
  const Matches matches = consistent(a, b, options);
  REQUIRE(matches.size() >= 28);
  check_right(matches, b.mesh, [](std::uint32_t v) { return v; });
}

TEST_CASE("a partial copy keeps only the features that exist on both") {
  // B lacks the left arm (x > 0.35): A's features there have no counterpart and are left out.
  const mesh_io::MeshData rest = figure::make(0.09);
  std::vector<char> keep(rest.triangles.size() / 3, 1);
  for (std::size_t f = 0; f < keep.size(); ++f) {
    for (std::size_t k = 0; k < 3; ++k)
      if (rest.positions[3 * rest.triangles[3 * f + k]] > 0.35) keep[f] = 0;
  }
  const partial::Partial cut = partial::keep_faces(rest, keep);
  std::vector<std::uint32_t> in_cut(rest.vertex_count(), 0xffffffffu);
  for (std::size_t v = 0; v < cut.original_vertex.size(); ++v)
    in_cut[cut.original_vertex[v]] = static_cast<std::uint32_t>(v);
  const Shape a = shape_of(rest), b = shape_of(cut.mesh);
  const Matches matches = consistent(a, b);
  check_form(matches);
  REQUIRE(matches.size() >= 20);
  for (const auto& m : matches) {
    INFO("feature of A at x = " << a.mesh.position(m.a)[0]);
    CHECK(a.mesh.position(m.a)[0] < 0.45);  // nothing from the missing arm (with a margin)
    CHECK(in_cut[m.a] != 0xffffffffu);
  }
  check_right(matches, b.mesh, [&](std::uint32_t v) { return in_cut[v]; });
}

TEST_CASE("maps whose region may reach the boundary are marked, and can be left out") {
  // A 21 x 21 grid: the pair across the middle lies 5 units from the rim on either side, the
  // pair along the rim has it under its path.
  const MeshD grid = build_ok(shapes::grid(20, 20));
  const auto vertex = [](std::uint32_t x, std::uint32_t y) { return y * 21 + x; };
  auto fields = bm::geodesic_fields(
      grid, std::vector<std::uint32_t>{vertex(8, 10), vertex(12, 10), vertex(2, 0), vertex(18, 0)});
  REQUIRE(fields.ok());
  auto maps = bm::bilateral_maps(grid, *fields, bm::MapOptions::oriented());
  REQUIRE(maps.ok());
  REQUIRE(maps->bordered.size() == maps->map_count());
  CHECK_FALSE(maps->bordered[maps->pair_index(0, 1)]);  // 4 apart, 10 from the rim
  CHECK_FALSE(maps->bordered[maps->pair_index(1, 0)]);
  CHECK(maps->bordered[maps->pair_index(2, 3)]);  // along the rim
  CHECK(maps->bordered[maps->pair_index(3, 2)]);
  // Its bins: none open across the middle, all along the rim (MapSet::open_bins).
  const std::size_t bins = maps->recipe.layout.bins;
  REQUIRE(maps->open_bins.size() == maps->map_count() * bins);
  const auto open = [&](std::size_t i, std::size_t j, std::size_t bin) {
    return maps->open_bins[maps->pair_index(i, j) * bins + bin] == 1;
  };
  for (std::size_t bin = 0; bin < bins; ++bin) {
    CHECK_FALSE(open(0, 1, bin));
    CHECK(open(2, 3, bin));
    CHECK(open(3, 2, bin));
  }
  // From the rim inwards, the bin at p is open and the one at q is not, and the other way
  // round for the pair reversed.
  auto inward =
      bm::geodesic_fields(grid, std::vector<std::uint32_t>{vertex(10, 0), vertex(10, 12)});
  REQUIRE(inward.ok());
  auto from_rim = bm::bilateral_maps(grid, *inward, bm::MapOptions::oriented());
  REQUIRE(from_rim.ok());
  CHECK(from_rim->open_bins[from_rim->pair_index(0, 1) * bins] == 1);
  CHECK(from_rim->open_bins[from_rim->pair_index(0, 1) * bins + bins - 1] == 0);
  CHECK(from_rim->open_bins[from_rim->pair_index(1, 0) * bins] == 0);
  CHECK(from_rim->open_bins[from_rim->pair_index(1, 0) * bins + bins - 1] == 1);
  // A closed surface has none; matching it with skip_bordered is matching it without.
  const mesh_io::MeshData rest = figure::make(0.12);
  const Shape a = shape_of(rest), b = shape_of(posed(rest, 1.0));
  CHECK(std::count(a.maps.bordered.begin(), a.maps.bordered.end(), 1) == 0);
  bm::ConsistentOptions skip;
  skip.skip_bordered = true;
  const Matches with = consistent(a, b, skip), without = consistent(a, b);
  REQUIRE(with.size() == without.size());
  for (std::size_t k = 0; k < with.size(); ++k) CHECK(with[k].b == without[k].b);
  // A part (a third of the figure's area): some maps bordered, some whole; its matches have
  // the usual form and are right.
  const partial::Partial part = partial::cut_by_plane(rest, 0.6);
  const Shape p = shape_of(part.mesh, 30);
  const auto marked = std::count(p.maps.bordered.begin(), p.maps.bordered.end(), 1);
  INFO(marked << " of " << p.maps.map_count() << " maps of the part bordered");
  CHECK(marked > 0);
  CHECK(static_cast<std::size_t>(marked) < p.maps.map_count());
  const Matches on_part = consistent(p, a, skip);
  check_form(on_part);
  CHECK(on_part.size() >= 10);
  // A set with a bordered list of the wrong length is refused by name.
  auto broken = a.maps;
  broken.bordered.resize(3);
  const bm::Status status =
      bm::consistent_correspondence(broken, a.fields, b.maps, b.fields).status();
  CHECK(status.code() == bm::Error::invalid_argument);
  CHECK(status.message().find("entries of bordered") != std::string::npos);
}

TEST_CASE("consistent correspondence is bit-identical for every thread count, and cancels") {
  const mesh_io::MeshData rest = figure::make(0.12);
  const Shape a = shape_of(rest, 20), b = shape_of(posed(rest, 1.0), 20);
  const Matches one = consistent(a, b);
  for (unsigned threads : {2u, 4u}) {
    bm::Execution execution;
    execution.threads = threads;
    const Matches other = consistent(a, b, {}, execution);
    REQUIRE(other.size() == one.size());
    for (std::size_t k = 0; k < one.size(); ++k) {
      CHECK(other[k].a == one[k].a);
      CHECK(other[k].b == one[k].b);
      CHECK(other[k].score == one[k].score);
    }
  }
  bm::Execution stop;
  std::size_t last = 0, scale = 0;
  stop.progress = [&](std::size_t done, std::size_t total) {
    CHECK(done >= last);  // the phases report one rising count, on one scale
    CHECK(done <= total);
    CHECK((scale == 0 || total == scale));
    last = done, scale = total;
    return done < total / 2;
  };
  CHECK(
      bm::consistent_correspondence(a.maps, a.fields, b.maps, b.fields, {}, stop).status().code() ==
      bm::Error::cancelled);
  // Without location, every match stays on a feature of B.
  bm::ConsistentOptions on_features;
  on_features.neighbours = 0;
  for (const auto& m : consistent(a, b, on_features)) CHECK(m.b == b.fields.sources[m.feature_b]);
}

// Bad options and mismatched arguments: the consistent catalogue in test_bad_inputs.cpp.
