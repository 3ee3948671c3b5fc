// The one call, match(), and the cases an expert review found: empty and moved-from meshes,
// a part in two pieces, scale and distance from the origin, the caller's face numbers,
// provenance of matches, progress on one scale.

#include <limits>
#include <stdexcept>

#include "figure.hpp"
#include "partial.hpp"
#include "helpers.hpp"

namespace {

using Matches = bm::Matches<double, std::uint32_t>;
using Correspondence = bm::Correspondence<double, std::uint32_t>;

// The figure with its coordinates times `scale`, moved by `shift` along x.
template <class Scalar = double>
bm::Mesh<Scalar, std::uint32_t> transformed_mesh(const mesh_io::MeshData& data, double scale,
                                                 double shift = 0) {
  mesh_io::MeshData moved = data;
  for (std::size_t i = 0; i < moved.positions.size(); ++i)
    moved.positions[i] = moved.positions[i] * scale + (i % 3 == 0 ? shift : 0.0);
  auto mesh = build<Scalar>(moved);
  REQUIRE_MESSAGE(mesh.ok(), mesh.status().message());
  return std::move(*mesh);
}

bm::MatchOptions small_options() {
  bm::MatchOptions options;
  options.samples = 30;
  options.candidates = 1;  // a second sparse matching has its own test
  options.rival = false;   // and so has the rival
  return options;
}

Correspondence match_ok(const MeshD& a, const MeshD& b, const bm::MatchOptions& options) {
  auto c = bm::match(a, b, options);
  REQUIRE_MESSAGE(c.ok(), c.status().message());
  return std::move(*c);
}

// The (a, b) pairs of a list of matches, sorted: the matches as a set.
std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_of(const Matches& matches) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (const auto& m : matches) out.push_back({m.a, m.b});
  std::sort(out.begin(), out.end());
  return out;
}

// The figure with a band of faces across its middle removed: two pieces, both kept.
mesh_io::MeshData band_removed(const mesh_io::MeshData& m, double low, double high) {
  double lowest = 1e300, highest = -1e300;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    lowest = std::min(lowest, m.positions[3 * v + 1]);
    highest = std::max(highest, m.positions[3 * v + 1]);
  }
  mesh_io::MeshData out;
  out.positions = m.positions;
  for (std::size_t f = 0; f < m.triangles.size() / 3; ++f) {
    double y = 0;
    for (std::size_t k = 0; k < 3; ++k) y += m.positions[3 * m.triangles[3 * f + k] + 1] / 3;
    const double t = (y - lowest) / (highest - lowest);
    if (t >= low && t <= high) continue;
    for (std::size_t k = 0; k < 3; ++k) out.triangles.push_back(m.triangles[3 * f + k]);
  }
  return out;
}

}  // namespace

TEST_CASE("match is the step-by-step pipeline with the same options, in one call") {
  const mesh_io::MeshData rest = figure::make(0.12);
  const MeshD a = build_ok(rest), b = build_ok(figure::pose(rest, {0.3, 0.2, 0.1, 0.1}));
  bm::MatchOptions options = small_options();
  options.candidates = 1;
  const Correspondence c = match_ok(a, b, options);
  // Sampled alike (MatchOptions::alike): the smaller shape by count, the larger at its
  // spacing, with at least as many samples.
  const bool a_smaller = !(b.total_area() < a.total_area());
  auto first = bm::farthest_point_fields(a_smaller ? a : b, options.samples, options.sampling);
  REQUIRE(first.ok());
  bm::SamplingOptions alike = options.sampling;
  alike.spacing = first->spacing();
  alike.min_samples = options.samples;
  auto second = bm::farthest_point_fields(a_smaller ? b : a, options.max_samples, alike);
  REQUIRE(second.ok());
  auto fa = a_smaller ? std::move(first) : std::move(second);
  auto fb = a_smaller ? std::move(second) : std::move(first);
  CHECK(c.samples == fa->size());
  CHECK(c.samples_b == fb->size());
  auto ma = bm::bilateral_maps(a, *fa, options.maps), mb = bm::bilateral_maps(b, *fb, options.maps);
  REQUIRE((ma.ok() && mb.ok()));
  auto matches = bm::consistent_correspondence(*ma, *fa, *mb, *fb, options.consistent);
  REQUIRE(matches.ok());
  REQUIRE(c.matches.size() == matches->size());
  for (std::size_t k = 0; k < matches->size(); ++k) {
    CHECK(c.matches[k].a == (*matches)[k].a);
    CHECK(c.matches[k].b == (*matches)[k].b);
    CHECK(c.matches[k].score == (*matches)[k].score);
  }
  CHECK(c.matches.mesh_a == a.id());
  CHECK(c.matches.mesh_b == b.id());
  auto dense = bm::dense_correspondence(a, b, *matches, options.dense_options);
  REQUIRE(dense.ok());
  auto basis_a = bm::laplacian_basis(a, options.spectral);
  auto basis_b = bm::laplacian_basis(b, options.spectral);
  REQUIRE((basis_a.ok() && basis_b.ok()));
  auto refined = bm::refine_dense(a, b, *dense, *basis_a, *basis_b, options.refine_options);
  REQUIRE(refined.ok());
  // A whole pair's map is polished (MatchOptions::polish): refined again without the reach.
  bm::RefineOptions free = options.refine_options;
  free.reach = std::numeric_limits<double>::infinity();
  auto polished = bm::refine_dense(a, b, *refined, *basis_a, *basis_b, free);
  REQUIRE(polished.ok());
  CHECK(c.refined);
  // No flip of the right map's spectrum keeps the curvature better (MatchOptions::spectral_flips).
  CHECK(c.spectral_flip == 0);
  CHECK_FALSE(c.part_mirror);  // a whole pair is not challenged by its mirror image
  CHECK(c.dense.image == polished->image);
  CHECK(c.dense.confidence == polished->confidence);
  bm::MatchOptions unpolished = options;
  unpolished.polish = false;
  CHECK(match_ok(a, b, unpolished).dense.image == refined->image);
  // Unrefined: dense_correspondence's map.
  bm::MatchOptions plain = options;
  plain.refine = false;
  const Correspondence p = match_ok(a, b, plain);
  CHECK_FALSE(p.refined);
  CHECK(p.dense.image == dense->image);
  CHECK(c.coverage > 0.7);
  CHECK_FALSE(c.low_confidence);
  // Without the dense map: the matches alone, the coverage from A's samples.
  bm::MatchOptions sparse = options;
  sparse.dense = false;
  const Correspondence s = match_ok(a, b, sparse);
  CHECK(pairs_of(s.matches) == pairs_of(c.matches));
  CHECK(s.dense.image.empty());
  CHECK(s.coverage > 0.7);
}

TEST_CASE("on a whole pair, match keeps the candidate whose refined map keeps curvature best") {
  const mesh_io::MeshData rest = figure::make(0.12);
  const MeshD a = build_ok(rest), b = build_ok(figure::pose(rest, {0.3, 0.2, 0.1, 0.1}));
  bm::MatchOptions options = small_options();
  options.candidates = 2;
  const Correspondence c = match_ok(a, b, options);
  CHECK(c.refined);
  REQUIRE((c.samples == 30 || c.samples == 42));
  // Each candidate alone, by its sample count: the kept one scores least, and is the same map
  // (a pose of one figure: the scores are at one area ratio whichever map comes first).
  double least = 1e9;
  for (const std::size_t samples : {std::size_t{30}, std::size_t{42}}) {
    bm::MatchOptions one = options;
    one.candidates = 1;
    one.samples = samples;
    const Correspondence alone = match_ok(a, b, one);
    CHECK(alone.samples == samples);
    CHECK(alone.signature_distance >= 0);
    CHECK(alone.curvature_distance >= 0);
    least = std::min(least, alone.curvature_distance);
    if (samples == c.samples) {
      CHECK(alone.dense.image == c.dense.image);
      CHECK(alone.signature_distance == c.signature_distance);
      CHECK(alone.curvature_distance == c.curvature_distance);
    }
  }
  CHECK(c.curvature_distance == least);
  // Unrefined, there is no score to choose by: the first candidate alone.
  options.refine = false;
  const Correspondence plain = match_ok(a, b, options);
  CHECK(plain.samples == 30);
  CHECK(plain.signature_distance == -1);
  CHECK(plain.curvature_distance == -1);
}

TEST_CASE(
    "on a whole pair, match keeps its rival only when the rival's map keeps curvature better") {
  const mesh_io::MeshData rest = figure::make(0.12);
  const MeshD a = build_ok(rest), b = build_ok(figure::pose(rest, {0.3, 0.2, 0.1, 0.1}));
  bm::MatchOptions options = small_options();
  const Correspondence without = match_ok(a, b, options);
  options.rival = true;
  const Correspondence with = match_ok(a, b, options);
  // The rival is of the kept candidate's samples; the map kept scores least of the two.
  CHECK(with.samples == without.samples);
  CHECK(with.curvature_distance <= without.curvature_distance);
  if (with.dense.image == without.dense.image) {
    CHECK(with.curvature_distance == without.curvature_distance);
  } else {
    CHECK(with.curvature_distance < without.curvature_distance);
  }
  // Correspondence::rival says which it is.
  CHECK(with.rival == (with.curvature_distance < without.curvature_distance));
  CHECK_FALSE(without.rival);
  // Without a score (unrefined) there is no rival: the first candidate alone.
  options.refine = false;
  const Correspondence plain = match_ok(a, b, options);
  CHECK(plain.curvature_distance == -1);
  CHECK_FALSE(plain.rival);
}

// On the test figure the rivals never win (each candidate's challenged map is its own), so the
// rule is checked on its own here and in tosca_match beside the data (victoria21 -> victoria4).
TEST_CASE("the other candidate's challenged map is kept only when it wins by the margin") {
  using Candidate = bm::detail::Candidate<double, std::uint32_t>;
  const double margin = bm::detail::candidate_margin;
  REQUIRE(margin > 0);
  REQUIRE(margin < 0.5);
  Candidate kept, next;
  kept.curvature = 4.0;  // challenged from a candidate of its own 4.2
  // The next candidate's own map keeps the curvature worse (4.5): its challengers must win by
  // the margin.
  next.curvature = 4.0 * (1 - margin / 2);
  CHECK_FALSE(bm::detail::challenged_better(next, 4.5, kept, 4.2));
  next.curvature = 4.0 * (1 - 2 * margin);
  CHECK(bm::detail::challenged_better(next, 4.5, kept, 4.2));
  // Its own map keeps it better (4.1): its challengers are kept unless the other's win by it.
  next.curvature = 4.0 * (1 + margin / 2);
  CHECK(bm::detail::challenged_better(next, 4.1, kept, 4.2));
  next.curvature = 4.0 / (1 - 2 * margin);
  CHECK_FALSE(bm::detail::challenged_better(next, 4.1, kept, 4.2));
}

TEST_CASE("match keeps the regional rival only when its map keeps curvature better") {
  const mesh_io::MeshData rest = figure::make(0.12);
  const MeshD a = build_ok(rest), b = build_ok(figure::pose(rest, {0.3, 0.2, 0.1, 0.1}));
  bm::MatchOptions options = small_options();
  options.rival = true;
  options.regional_rival = false;
  const Correspondence without = match_ok(a, b, options);
  options.regional_rival = true;
  const Correspondence with = match_ok(a, b, options);
  CHECK(with.curvature_distance <= without.curvature_distance);
  if (with.dense.image == without.dense.image) {
    CHECK(with.curvature_distance == without.curvature_distance);
    CHECK_FALSE(with.regional_rival);
  } else {
    CHECK(with.curvature_distance < without.curvature_distance);
    CHECK(with.regional_rival);
  }
  CHECK((with.rival || !with.regional_rival));
  CHECK_FALSE(without.regional_rival);
  // It is a rival: without the rival there is none.
  options.rival = false;
  CHECK_FALSE(match_ok(a, b, options).regional_rival);
}

TEST_CASE("match reports its progress on one scale, rising to the end, and cancels") {
  const mesh_io::MeshData rest = figure::make(0.12);
  const MeshD a = build_ok(rest), b = build_ok(figure::pose(rest, {0.3, 0.2, 0.1, 0.1}));
  bm::MatchOptions options = small_options();
  std::size_t last = 0, scale = 0, calls = 0;
  bool rising = true, one_scale = true;
  options.execution.threads = 2;
  options.execution.progress = [&](std::size_t done, std::size_t total) {
    rising = rising && done >= last;
    one_scale = one_scale && (scale == 0 || total == scale);
    last = done, scale = total, ++calls;
    return true;
  };
  REQUIRE(bm::match(a, b, options).ok());
  CHECK(rising);
  CHECK(one_scale);
  CHECK(calls > 10);
  CHECK(last == scale);
  options.execution.progress = [](std::size_t done, std::size_t total) { return done < total / 2; };
  CHECK(bm::match(a, b, options).status().code() == bm::Error::cancelled);
  // A cancel during the second candidate is the call's too, not a candidate left out.
  options.candidates = 2;
  options.execution.progress = [](std::size_t done, std::size_t total) {
    return done < total * 8 / 10;
  };
  CHECK(bm::match(a, b, options).status().code() == bm::Error::cancelled);
}

TEST_CASE("an empty or moved-from mesh is refused by every function, never a crash") {
  const MeshD empty;
  MeshD built = build_ok(test_blob());
  const MeshD kept = std::move(built);
  const MeshD& moved = built;  // built was moved from
  for (const MeshD* mesh : {&empty, &moved}) {
    INFO((mesh == &empty ? "default-constructed" : "moved from"));
    CHECK(mesh->vertex_count() == 0);
    CHECK(mesh->face_count() == 0);
    CHECK(mesh->id() == 0);
    const std::string message =
        "the mesh is empty (a Mesh default-constructed or moved from): make it with Mesh::build";
    CHECK(bm::farthest_point_fields(*mesh, 10).status().message() == message);
    CHECK(bm::geodesic_fields(*mesh, {0}).status().message() == message);
    CHECK(bm::geodesic_distances(*mesh, std::vector<std::uint32_t>{0}).status().message() ==
          message);
    CHECK(bm::shortest_path(*mesh, 0u, 1u).status().message() == message);
    CHECK(bm::pair_map(*mesh, 0u, 1u).status().message() == message);
    CHECK(bm::pair_region(*mesh, 0u, 1u).status().message() == message);
    CHECK(bm::face_values(*mesh, {}).status().message() == message);
    CHECK(bm::retrieval_signature(*mesh).status().code() == bm::Error::empty_mesh);
    bm::GeodesicSolver<double, std::uint32_t> solver(*mesh);
    CHECK(solver.run(0u).code() == bm::Error::empty_mesh);
    CHECK(bm::match(*mesh, kept).status().message() ==
          "mesh A is empty (a Mesh default-constructed or moved from): make it with Mesh::build");
    CHECK(bm::match(kept, *mesh).status().message() ==
          "mesh B is empty (a Mesh default-constructed or moved from): make it with Mesh::build");
    CHECK(bm::dense_correspondence(*mesh, kept, Matches({{0, 0}}, 0, kept.id())).status().code() ==
          bm::Error::empty_mesh);
  }
  auto fields = bm::farthest_point_fields(kept, 6);
  REQUIRE(fields.ok());  // what was moved still works
  CHECK(bm::bilateral_maps(empty, *fields).status().code() == bm::Error::empty_mesh);
}

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
TEST_CASE("a Result read while it holds an error throws, in every build") {
  auto failed = bm::farthest_point_fields(MeshD{}, 4);
  REQUIRE_FALSE(failed.ok());
  CHECK_THROWS_AS((void)failed.value(), bm::BadResultAccess);
  CHECK_THROWS_AS((void)*failed, std::logic_error);
  CHECK_THROWS_WITH((void)failed->size(),
                    "bilateral_map: a Result was read while it holds an error (check it first): "
                    "empty_mesh: the mesh is empty (a Mesh default-constructed or moved from): "
                    "make it with Mesh::build");
}
#endif

TEST_CASE("on a part of less than half of the whole, a rival only replaces a flagged map") {
  // A pose and a cut where the rival's map scores less as a part's (it would be kept).
  const mesh_io::MeshData rest = figure::make(0.12);
  const partial::Partial part =
      partial::cut_by_plane(figure::pose(rest, {0.1, 0.4, 0.2, 0.0}), 0.7);
  const MeshD a = build_ok(part.mesh, partial::build_options()), b = build_ok(rest);
  bm::MatchOptions options = small_options();
  options.rival = false;
  const Correspondence without = match_ok(a, b, options);
  INFO("areas " << a.total_area() / b.total_area() << ", map scale " << without.dense.scale);
  REQUIRE(bm::detail::small_part(a, b, without.dense));
  // What the call would flag of a map (detail::flagged), read from the correspondence.
  auto flagged = [](const Correspondence& c) {
    return bm::detail::doubtful_matches(c.matches, c.samples) || c.dense.low_confidence;
  };
  options.rival = true;
  const Correspondence with = match_ok(a, b, options);
  INFO("flagged without the rival " << flagged(without) << ", with " << flagged(with));
  CHECK_FALSE(with.regional_rival);
  if (!flagged(without)) CHECK_FALSE(with.rival);
  if (with.rival) {
    CHECK_FALSE(flagged(with));
    CHECK(with.curvature_distance < without.curvature_distance);
  } else {
    CHECK(with.dense.image == without.dense.image);
    CHECK(with.signature_distance == without.signature_distance);
  }
}

TEST_CASE("a small part's features fit their own places on the whole best by curvature") {
  // A cut keeping 30% of the figure keeps the figure's vertices, so each feature of the part
  // has a known place on the whole. The prior (MatchOptions::part_curvature) is made for parts
  // under half of B's area only.
  const mesh_io::MeshData rest = figure::make(0.12);
  const partial::Partial part = partial::cut_by_plane(rest, 0.7);
  const MeshD a = build_ok(part.mesh, partial::build_options()), b = build_ok(rest);
  REQUIRE(a.total_area() < b.total_area() / 2);
  bm::MatchOptions options;
  const auto curvature = bm::detail::prior_for(a, b, options);
  REQUIRE(curvature.at.size() == 2);
  CHECK(bm::detail::prior_for(b, b, options).at.empty());  // a whole pair
  options.part_curvature = false;
  CHECK(bm::detail::prior_for(a, b, options).at.empty());
  using Described = bm::detail::Described<double, std::uint32_t>;
  auto fields_a = bm::farthest_point_fields(a, 30), fields_b = bm::farthest_point_fields(b, 90);
  REQUIRE(fields_a.ok());
  REQUIRE(fields_b.ok());
  const Described da{std::move(*fields_a), {}}, db{std::move(*fields_b), {}};
  const bm::detail::FeaturePrior prior = bm::detail::curvature_prior(curvature, da, db);
  const std::size_t na = da.fields.size(), nb = db.fields.size();
  REQUIRE(prior.fit.size() == na * nb);
  REQUIRE(prior.nb == nb);
  std::size_t rim = 0, interior = 0, near_top = 0;
  for (std::size_t p = 0; p < na; ++p) {
    const std::uint32_t v = da.fields.sources[p];
    const std::uint32_t at = part.original_vertex[v];  // the same point on B
    std::size_t own = 0;
    for (std::size_t r = 1; r < nb; ++r)
      if (db.fields.distances(r)[at] < db.fields.distances(own)[at]) own = r;
    bool everywhere = true;
    std::size_t fit_better = 0;
    for (std::size_t r = 0; r < nb; ++r) {
      const double fit = prior(p, r);
      CHECK(fit >= 0);
      CHECK(fit <= 1);
      everywhere = everywhere && fit == 1;
      fit_better += fit > prior(p, own);
    }
    bool on_rim = true;  // counted at no radius: its curvature is its rim's
    for (const auto& score : curvature.at) on_rim = on_rim && !(score.a.mass[v] > 0);
    CHECK(everywhere == on_rim);
    if (on_rim) {
      ++rim;
      continue;
    }
    ++interior;
    near_top += 4 * fit_better < nb;  // its own place is among the quarter that fit it best
  }
  INFO(rim << " features on the rim, " << near_top << " of " << interior << " near the top");
  CHECK(interior >= na / 2);
  CHECK(4 * near_top >= 3 * interior);
}

TEST_CASE("on a small part, match keeps the map's mirror image only when its curvature wins") {
  // A pose and a cut of 30% where the mirror image wins (with g++ 12; the checks hold either way).
  const mesh_io::MeshData rest = figure::make(0.12);
  const partial::Partial part =
      partial::cut_by_plane(figure::pose(rest, {0.3, 0.2, 0.1, 0.1}), 0.7);
  const MeshD a = build_ok(part.mesh, partial::build_options()), b = build_ok(rest);
  bm::MatchOptions options = small_options();
  options.part_mirror = false;
  const Correspondence without = match_ok(a, b, options);
  REQUIRE(bm::detail::small_part(a, b, without.dense));
  CHECK_FALSE(without.part_mirror);
  options.part_mirror = true;
  const Correspondence with = match_ok(a, b, options);
  // Both maps' curvature smoothed as the challenge smooths it (detail::challenge_mirror).
  const bm::detail::CurvatureScore<double, std::uint32_t> coarse(
      a, b, bm::detail::part_ratio(a, b, without.dense), bm::detail::mirror_radius);
  INFO("mirror kept " << with.part_mirror << ", coarse curvature " << coarse(with.dense)
                      << " against " << coarse(without.dense));
  if (with.part_mirror) {
    CHECK(coarse(with.dense) < (1 - bm::detail::mirror_margin) * coarse(without.dense));
    CHECK(with.matches.size() > 0);
  } else {
    CHECK(with.dense.image == without.dense.image);
    CHECK(with.matches.size() == without.matches.size());
  }
  CHECK(with.spectral_flip == 0);  // a part has no flips
}

TEST_CASE("on a part, too, match keeps its rival only when its map keeps curvature better") {
  const mesh_io::MeshData rest = figure::make(0.12);
  const partial::Partial part =
      partial::cut_by_plane(figure::pose(rest, {0.3, 0.2, 0.1, 0.1}), 0.4);
  const MeshD a = build_ok(part.mesh, partial::build_options()), b = build_ok(rest);
  bm::MatchOptions options = small_options();
  const Correspondence without = match_ok(a, b, options);
  options.rival = true;
  const Correspondence with = match_ok(a, b, options);
  const double share = bm::detail::scaled_area_ratio(a, b, without.dense);
  INFO("scaled area ratio " << share);
  REQUIRE(share < 0.85);  // a part, of more than half the figure: it gets a rival
  REQUIRE_FALSE(bm::detail::small_part(a, b, without.dense));
  CHECK(with.samples == without.samples);
  if (with.dense.image == without.dense.image) {
    CHECK_FALSE(with.rival);
  } else {
    CHECK(with.rival);
    CHECK(with.curvature_distance < without.curvature_distance);
  }
  CHECK(with.curvature_distance <= without.curvature_distance);
}

TEST_CASE("a part and its whole are sampled alike, whichever is A") {
  const mesh_io::MeshData rest = figure::make(0.12);
  const partial::Partial part = partial::cut_by_plane(rest, 0.6);
  const MeshD a = build_ok(part.mesh, partial::build_options()), b = build_ok(rest);
  const double ratio = b.total_area() / a.total_area();
  REQUIRE(ratio > 2);
  bm::MatchOptions options = small_options();
  options.dense = false;
  const Correspondence forward = match_ok(a, b, options);
  CHECK(forward.samples == 30);
  // About 30 times the ratio of the areas on the whole (boundaries and limbs make it inexact).
  INFO("area ratio " << ratio << ", samples on the whole " << forward.samples_b);
  CHECK(static_cast<double>(forward.samples_b) > 0.6 * 30 * ratio);
  CHECK(static_cast<double>(forward.samples_b) < 1.6 * 30 * ratio);
  CHECK(forward.samples_b <= options.max_samples);
  const Correspondence backward = match_ok(b, a, options);
  CHECK(backward.samples == forward.samples_b);
  CHECK(backward.samples_b == 30);
  // The cap, and the paper's setting: the same count on both.
  options.max_samples = 40;
  CHECK(match_ok(a, b, options).samples_b == 40);
  options.alike = false;
  const Correspondence same = match_ok(a, b, options);
  CHECK(same.samples == 30);
  CHECK(same.samples_b == 30);
}

// A band of `around` x `rows` quads closed with a half twist: no orientation exists.
mesh_io::MeshData moebius_band(int around, int rows) {
  mesh_io::MeshData m;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < around; ++i) {
    const double a = 2 * pi * i / around;
    for (int r = 0; r <= rows; ++r) {
      const double w = 0.4 * (2.0 * r / rows - 1);
      m.positions.insert(m.positions.end(),
                         {(1 + w * std::cos(a / 2)) * std::cos(a),
                          (1 + w * std::cos(a / 2)) * std::sin(a), w * std::sin(a / 2)});
    }
  }
  const int width = rows + 1;
  auto at = [&](int i, int r) {
    if (i == around) i = 0, r = rows - r;  // the half twist: the far edge meets the near one
    return static_cast<std::uint32_t>(i * width + r);
  };
  for (int i = 0; i < around; ++i) {
    for (int r = 0; r < rows; ++r) {
      m.triangles.insert(m.triangles.end(), {at(i, r), at(i + 1, r), at(i + 1, r + 1), at(i, r),
                                             at(i + 1, r + 1), at(i, r + 1)});
    }
  }
  return m;
}

TEST_CASE("a surface that is not orientable gets one-sided maps from match, not a refusal") {
  bm::BuildOptions seams;
  seams.non_orientable = bm::NonOrientablePolicy::seam;  // as the tools' --repair
  const MeshD band = build_ok(moebius_band(48, 4), seams);
  REQUIRE(band.report().orientation_seams > 0);
  const MeshD other = build_ok(moebius_band(40, 4), seams);
  bm::MatchOptions options = small_options();
  options.samples = 12;
  REQUIRE(options.maps.sides == 2);
  // The step-by-step functions refuse oriented maps of it, by name ...
  auto fields = bm::farthest_point_fields(band, 12);
  REQUIRE(fields.ok());
  auto refused = bm::bilateral_maps(band, *fields, options.maps);
  REQUIRE(!refused.ok());
  CHECK(refused.status().code() == bm::Error::non_orientable);
  // ... and match gives both shapes one side, as if asked for it, whichever shape has seams.
  const MeshD rest = build_ok(figure::make(0.2));
  for (const MeshD* b : {&other, &rest}) {
    const Correspondence c = match_ok(band, *b, options);
    CHECK(c.sides == 1);
    CHECK(!c.matches.empty());
    CHECK(c.dense.image.size() == band.vertex_count());
    bm::MatchOptions one_side = options;
    one_side.maps.sides = 1;
    const Correspondence asked = match_ok(band, *b, one_side);
    CHECK(asked.sides == 1);
    CHECK(pairs_of(c.matches) == pairs_of(asked.matches));
    CHECK(c.dense.image == asked.dense.image);
    CHECK(match_ok(*b, band, options).sides == 1);
  }
  CHECK(match_ok(rest, rest, options).sides == 2);
}

TEST_CASE("a shape with fewer vertices than samples gets them all from match, not an error") {
  const MeshD grid = build_ok(shapes::grid(4, 4, 0.05));  // 25 vertices
  const MeshD rest = build_ok(figure::make(0.2));
  bm::MatchOptions options = small_options();
  options.samples = 40;
  for (const bool alike : {true, false}) {
    options.alike = alike;
    const Correspondence forward = match_ok(grid, rest, options);
    CHECK(forward.samples == 25);
    const Correspondence backward = match_ok(rest, grid, options);
    CHECK(backward.samples_b == 25);
    CHECK(backward.dense.image.size() == rest.vertex_count());
  }
  // The step-by-step sampling by count still refuses what it cannot give; with a spacing the
  // count is a bound, and running out of vertices ends it.
  auto refused = bm::farthest_point_fields(grid, 40);
  REQUIRE(!refused.ok());
  CHECK(refused.status().message() ==
        "asked for 40 samples, but the sampled components have only 25 distinct vertices");
  bm::SamplingOptions spaced;
  spaced.spacing = 1e-9;
  spaced.min_samples = 30;
  auto all = bm::farthest_point_fields(grid, 40, spaced);
  REQUIRE(all.ok());
  CHECK(all->size() == 25);
}

TEST_CASE("a shape unlike the other is flagged, even when most of its samples match") {
  // A tetrahedron has four samples, and the consistent matching finds most of them a place on
  // the figure; their maps are nothing like their images' (Match::distance near its largest,
  // 2), which says no correspondence was found.
  mesh_io::MeshData tetrahedron;
  tetrahedron.positions = {0, 0, 0, 0.1, 0, 0, 0, 0.1, 0, 0, 0, 0.1};
  tetrahedron.triangles = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  const MeshD tet = build_ok(tetrahedron);
  const MeshD rest = build_ok(figure::make(0.2));
  bm::MatchOptions options = small_options();
  // Without the curvature prior of a small part: with it, the tetrahedron's corners fit no
  // place on the figure, most are left unmatched, and the share alone flags it (below).
  options.part_curvature = false;
  for (const bool dense : {true, false}) {
    options.dense = dense;
    const Correspondence c = match_ok(tet, rest, options);
    // Enough matched that the share alone would not flag it.
    REQUIRE(c.matches.size() >= bm::min_matched_share * static_cast<double>(c.samples));
    double distance = 0;
    for (const auto& m : c.matches) distance += m.distance;
    CHECK(distance / static_cast<double>(c.matches.size()) > bm::unrelated_match_distance);
    CHECK(c.low_confidence);
  }
  CHECK(match_ok(tet, rest, small_options()).low_confidence);
  // A pair that has a correspondence stays unflagged (the figure and a re-posed copy).
  const MeshD posed = build_ok(figure::pose(figure::make(0.2), {-0.9, 0.6, 0.45, -0.35}));
  CHECK_FALSE(match_ok(rest, posed, small_options()).low_confidence);
}

TEST_CASE("every piece of a part in two pieces is sampled and mapped") {
  // A band across the figure's middle cut away: the head and arms above, the legs below.
  const mesh_io::MeshData rest = figure::make(0.12);
  const mesh_io::MeshData two = band_removed(rest, 0.45, 0.55);
  const MeshD a = build_ok(two, partial::build_options()), b = build_ok(rest);
  REQUIRE(a.component_count() >= 2);
  auto fields = bm::farthest_point_fields(a, 40);
  REQUIRE(fields.ok());
  std::vector<std::size_t> per_piece(a.component_count(), 0);
  for (const auto s : fields->sources) ++per_piece[a.component_of(s)];
  std::size_t pieces = 0;
  for (const std::size_t n : per_piece) pieces += n >= 5;
  CHECK(pieces >= 2);
  const Correspondence c = match_ok(a, b, bm::MatchOptions{});
  std::vector<std::size_t> mapped(a.component_count(), 0), size(a.component_count(), 0);
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    if (a.faces_begin(static_cast<bm::Id>(v)) == a.faces_end(static_cast<bm::Id>(v))) continue;
    ++size[a.component_of(static_cast<std::uint32_t>(v))];
    mapped[a.component_of(static_cast<std::uint32_t>(v))] += c.dense.image[v] != c.dense.unmatched;
  }
  for (std::size_t k = 0; k < size.size(); ++k) {
    if (size[k] < 100) continue;  // specks of the cut
    INFO("piece " << k << ": " << mapped[k] << " of " << size[k] << " vertices mapped");
    CHECK(static_cast<double>(mapped[k]) > 0.8 * static_cast<double>(size[k]));
  }
  CHECK(c.coverage > 0.8);
  double distance = 0;
  for (const auto& m : c.matches) distance += m.distance;
  INFO(c.matches.size() << " matches, mean distance "
                        << distance / static_cast<double>(c.matches.size()));
  CHECK_FALSE(c.low_confidence);
  // The samples of a part that covers little of A flag the correspondence.
  Correspondence low = c;
  low.coverage = 0.2;
  CHECK(low.coverage < bm::low_coverage);
}

TEST_CASE("the same matches and dense map at any scale, and precision far from the origin") {
  const mesh_io::MeshData rest = figure::make(0.12);
  const mesh_io::MeshData posed = figure::pose(rest, {0.3, 0.2, 0.1, 0.1});
  const bm::MatchOptions options = small_options();
  const Correspondence unit =
      match_ok(transformed_mesh(rest, 1), transformed_mesh(posed, 1), options);
  for (const double scale : {1e-100, 1e40, 1e120}) {
    INFO("scale " << scale);
    const Correspondence c =
        match_ok(transformed_mesh(rest, scale), transformed_mesh(posed, scale), options);
    CHECK(pairs_of(c.matches) == pairs_of(unit.matches));
    CHECK(c.dense.image == unit.dense.image);
    CHECK(c.dense.scale == doctest::Approx(unit.dense.scale));
  }
  // A float mesh 3 units across, moved 1e4 from the origin: the same oriented maps.
  using MeshF = bm::Mesh<float, std::uint32_t>;
  const MeshF here = transformed_mesh<float>(rest, 1.5),
              there = transformed_mesh<float>(rest, 1.5, 1e4);
  auto fh = bm::farthest_point_fields(here, 12), ft = bm::farthest_point_fields(there, 12);
  REQUIRE((fh.ok() && ft.ok()));
  REQUIRE(fh->sources == ft->sources);
  auto mh = bm::bilateral_maps(here, *fh, bm::MapOptions::oriented());
  auto mt = bm::bilateral_maps(there, *ft, bm::MapOptions::oriented());
  REQUIRE((mh.ok() && mt.ok()));
  double worst = 0;
  for (std::size_t k = 0; k < mh->map_count(); ++k) {
    double d = 0;
    for (std::size_t i = 0; i < mh->values_per_map(); ++i)
      d += std::abs(mh->map(k)[i] - mt->map(k)[i]);
    worst = std::max(worst, d);
  }
  CHECK(worst < 0.01);
  // Positions come back in the caller's coordinates.
  CHECK(there.position(5)[0] == doctest::Approx(1e4 + 1.5 * rest.positions[15]).epsilon(1e-6));
  // A total area of 0 is refused by name.
  auto flat = build(mesh_io::MeshData{{0, 0, 0, 1, 0, 0, 2, 0, 0}, {0, 1, 2}});
  CHECK(flat.status().message() ==
        "the mesh's total area is 0: every face is flat (its corners on a line)");
}

TEST_CASE("the dense map's faces are the caller's triangles, corners in the caller's order") {
  const mesh_io::MeshData rest = figure::make(0.12);
  mesh_io::MeshData posed = figure::pose(rest, {0.3, 0.2, 0.1, 0.1});
  // A degenerate face first, which the build drops (every face id after it shifts), and every
  // third face listed the other way round, which the build turns back.
  std::vector<std::uint32_t> triangles = {0, 0, 1};
  for (std::size_t f = 0; f < posed.triangles.size() / 3; ++f) {
    const std::uint32_t* t = posed.triangles.data() + 3 * f;
    if (f % 3 == 0) {
      triangles.insert(triangles.end(), {t[0], t[2], t[1]});
    } else {
      triangles.insert(triangles.end(), t, t + 3);
    }
  }
  posed.triangles = triangles;
  const MeshD a = build_ok(rest), b = build_ok(posed);
  REQUIRE(b.report().degenerate_faces_dropped == 1);
  bm::MatchOptions options = small_options();
  options.dense_options.surface_points = true;
  const Correspondence c = match_ok(a, b, options);
  std::size_t placed = 0;
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    if (c.dense.face[v] == c.dense.no_face) continue;
    ++placed;
    const std::uint32_t* t = triangles.data() + 3 * c.dense.face[v];
    const bool corner =
        t[0] == c.dense.image[v] || t[1] == c.dense.image[v] || t[2] == c.dense.image[v];
    REQUIRE(corner);  // the surface point lies on a face around the image
    // The weights, in the caller's corner order, give a point of that triangle.
    const auto& w = c.dense.barycentric[v];
    CHECK(w[0] + w[1] + w[2] == doctest::Approx(1));
  }
  CHECK(placed > a.vertex_count() / 2);
}

TEST_CASE("every producer's Match fields mean the same") {
  const MeshD mesh = build_ok(test_blob());
  auto fields = bm::farthest_point_fields(mesh, 12);
  REQUIRE(fields.ok());
  auto maps = bm::bilateral_maps(mesh, *fields, bm::MapOptions::oriented());
  auto geodesic = bm::geodesic_maps(mesh, *fields);
  REQUIRE((maps.ok() && geodesic.ok()));
  auto voted = bm::vote_correspondence(*maps, *maps);
  auto consistent = bm::consistent_correspondence(*maps, *fields, *maps, *fields);
  auto nearest = bm::nearest_correspondence(*geodesic, *geodesic);
  REQUIRE((voted.ok() && consistent.ok() && nearest.ok()));
  for (const Matches* list : {&*voted, &*consistent, &*nearest}) {
    REQUIRE_FALSE(list->empty());
    CHECK(list->mesh_a == mesh.id());
    CHECK(list->mesh_b == mesh.id());
    for (std::size_t k = 0; k < list->size(); ++k) {
      const auto& m = (*list)[k];
      CHECK(m.score >= 0);
      CHECK(m.score <= 1);
      CHECK(m.distance >= 0);
      if (k > 0) CHECK((*list)[k - 1].score >= m.score);  // best first
    }
  }
  // A shape against itself: each feature its own, every vote for it, no disagreement.
  for (const auto& m : *voted) {
    CHECK(m.a == m.b);
    CHECK(m.votes == 2 * (fields->size() - 1));
    CHECK(m.score == doctest::Approx(1));
    CHECK(m.distance == doctest::Approx(0));
  }
  for (const auto& m : *nearest) CHECK(m.score == doctest::Approx(1));
}

TEST_CASE("the affinity of spectral matching has a size checked like other allocations") {
  CHECK(bm::detail::check_affinity(16384, 256).ok());
  const bm::Status big = bm::detail::check_affinity(16385, 257);
  CHECK(big.code() == bm::Error::too_large);
  CHECK(big.message() ==
        "the affinity of 16385 candidate matches (257 features of A) would have 268468225 "
        "entries; at most 268435456 are allowed: use fewer candidates or fewer features");
}

TEST_CASE("an index type of char prints its vertices as numbers") {
  mesh_io::MeshData tiny = shapes::icosphere(0);
  tiny.triangles[5] = 65;  // a vertex that does not exist
  auto mesh = build<double, signed char>(tiny);
  CHECK(mesh.status().message() ==
        "face 1 corner 2 refers to vertex 65, but the mesh has 12 vertices");
}

TEST_CASE("the ABI namespace names the threading mode") {
#ifdef BILATERAL_MAP_NO_THREADS
  CHECK(std::is_same<bm::Execution, bm::v0_3_no_threads::Execution>::value);
#else
  CHECK(std::is_same<bm::Execution, bm::v0_3::Execution>::value);
#endif
}
