// --------------------------------------------------------------------------------------------
// 17. One call, definitions
// --------------------------------------------------------------------------------------------
// parts/17_match_impl.hpp; the declarations: parts/17_match.hpp

namespace detail {

// match()'s progress scale, 10,000 in all: the bases 1,000 when the map is refined, then an
// equal share for each candidate (of its share: each shape's samples and maps 2/10, the sparse
// matching 1/10, the dense map 3/10 and its refinement 2/10), and with proxies the full
// dense map the last 2,000.
inline constexpr std::size_t match_total = 10000;

// The error of one shape's stage, naming the shape.
inline Status about(const Status& status, const char* shape) {
  return Status(status.code(), std::string(shape) + ": " + status.message());
}

// One shape's samples and their maps, on [begin, begin + 2000) of a scale of 10,000.
template <class Scalar, class Index>
struct Described {
  GeodesicFields<Scalar, Index> fields;
  MapSet<Scalar, Index> maps;
};

// With `previous` (the shape described for a candidate of fewer samples: farthest-point
// samples, so the first of these), the maps among its samples are copied, not made again.
template <class Scalar, class Index>
Result<Described<Scalar, Index>> describe_shape(
    const Mesh<Scalar, Index>& mesh, std::size_t samples, const SamplingOptions& sampling,
    const MatchOptions& options, const Execution& execution, std::size_t begin, const char* shape,
    const Described<Scalar, Index>* previous) {
  auto fields = farthest_point_fields(mesh, samples, sampling,
                                      phase_of(execution, begin, begin + 500, match_total));
  if (!fields) return about(fields.status(), shape);
  auto maps = bilateral_maps_extending(mesh, *fields, options.maps,
                                       static_cast<const std::vector<Scalar>*>(nullptr),
                                       phase_of(execution, begin + 500, begin + 2000, match_total),
                                       previous ? &previous->maps : nullptr);
  if (!maps) return about(maps.status(), shape);
  return Described<Scalar, Index>{std::move(*fields), std::move(*maps)};
}

// The share of A's area on faces whose three corners the dense map maps.
template <class Scalar, class Index>
Scalar dense_coverage(const Mesh<Scalar, Index>& a, const DenseCorrespondence<Scalar, Index>& map) {
  double covered = 0, total = 0;
  for (std::size_t f = 0; f < a.face_count(); ++f) {
    const double area = static_cast<double>(a.face_area(f));
    total += area;
    bool mapped = true;
    for (int k = 0; k < 3; ++k) mapped = mapped && map.image[a.corner(f, k)] != map.unmatched;
    if (mapped) covered += area;
  }
  return static_cast<Scalar>(total > 0 ? covered / total : 0);
}

// The share of A's area on faces whose nearest sample (by the fields' face distances) was
// matched.
template <class Scalar, class Index>
Scalar sparse_coverage(const Mesh<Scalar, Index>& a, const GeodesicFields<Scalar, Index>& fields,
                       const Matches<Scalar, Index>& matches) {
  std::vector<char> matched(fields.size(), 0);
  for (const auto& m : matches) matched[m.feature_a] = 1;
  double covered = 0, total = 0;
  for (std::size_t f = 0; f < a.face_count(); ++f) {
    const double area = static_cast<double>(a.face_area(f));
    total += area;
    std::size_t nearest = npos;
    Scalar least = infinity<Scalar>();
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (fields.face_distances(i)[f] < least) least = fields.face_distances(i)[f], nearest = i;
    }
    if (nearest != npos && matched[nearest]) covered += area;
  }
  return static_cast<Scalar>(total > 0 ? covered / total : 0);
}

// The options the shapes can take: one-sided maps when oriented ones are asked for and either
// shape has orientation seams (check_orientable would refuse it; Correspondence::sides).
template <class Scalar, class Index>
MatchOptions layout_for(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                        MatchOptions options) {
  const bool seams = a.report().orientation_seams > 0 || b.report().orientation_seams > 0;
  if (options.maps.sides == 2 && seams) options.maps.sides = 1;
  return options;
}

inline Status check_match_options(const MatchOptions& options) {
  if (options.samples < 2) {
    return failure(Error::invalid_argument, "samples must be at least 2 (a bilateral map has two ",
                   "points), got ", options.samples);
  }
  if (Status status = check_sampling_options(options.sampling); !status) return status;
  if (options.candidates < 1 || options.candidates > 8) {
    return failure(Error::invalid_argument, "candidates must be between 1 and 8, got ",
                   options.candidates);
  }
  if (!options.refine) return {};
  if (Status status = check_spectral_options(options.spectral); !status) return status;
  return check_refine_options(options.refine_options);
}

// Both shapes' bases, one per thread; an empty list when either has none (its shifted
// Laplacian cannot be factorised), which leaves the maps unrefined.
template <class Scalar, class Index>
Result<std::vector<SpectralBasis<Scalar, Index>>> both_bases(const Mesh<Scalar, Index>& a,
                                                             const Mesh<Scalar, Index>& b,
                                                             const MatchOptions& options,
                                                             const Execution& execution) {
  const Mesh<Scalar, Index>* mesh[2] = {&a, &b};
  std::vector<Result<SpectralBasis<Scalar, Index>>> basis(
      2, Status(Error::invalid_argument, "not computed"));
  Status status = parallel_for(2, execution, [&](unsigned, std::size_t s) {
    basis[s] = laplacian_basis(*mesh[s], options.spectral, Execution{});
  });
  if (!status) return status;
  std::vector<SpectralBasis<Scalar, Index>> out;
  if (basis[0] && basis[1]) out = {std::move(*basis[0]), std::move(*basis[1])};
  return out;
}

// Both shapes' samples and maps: `samples` on each, or with MatchOptions::alike that many on
// the smaller (by area) and the larger at its spacing, with at least `samples` (a more compact
// shape could do with fewer) and at most max(samples, max_samples). A on [0, 2000) of the
// scale, B on [2000, 4000). `previous`: both shapes described for a candidate of fewer samples
// (describe_shape), or null.
template <class Scalar, class Index>
using DescribedPair = std::pair<Described<Scalar, Index>, Described<Scalar, Index>>;

template <class Scalar, class Index>
Result<DescribedPair<Scalar, Index>> describe_both(const Mesh<Scalar, Index>& a,
                                                   const Mesh<Scalar, Index>& b,
                                                   std::size_t samples, const MatchOptions& options,
                                                   const Execution& execution,
                                                   const DescribedPair<Scalar, Index>* previous) {
  const bool a_first = !options.alike || !(b.total_area() < a.total_area());
  const Mesh<Scalar, Index>& first = a_first ? a : b;
  const Mesh<Scalar, Index>& second = a_first ? b : a;
  const char* names[2] = {a_first ? "mesh A" : "mesh B", a_first ? "mesh B" : "mesh A"};
  const std::size_t begin[2] = {a_first ? 0u : 2000u, a_first ? 2000u : 0u};
  // A shape with fewer than `samples` distinct vertices gets them all (Correspondence::samples)
  // instead of an error.
  SamplingOptions at_most = options.sampling;
  if (!(at_most.spacing > 0)) at_most.spacing = every_vertex_spacing;
  const Described<Scalar, Index>* known[2] = {nullptr, nullptr};
  if (previous) {
    known[0] = a_first ? &previous->first : &previous->second;
    known[1] = a_first ? &previous->second : &previous->first;
  }
  auto one =
      describe_shape(first, samples, at_most, options, execution, begin[0], names[0], known[0]);
  if (!one) return one.status();
  SamplingOptions sampling = at_most;
  std::size_t most = samples;
  const double spacing = options.alike ? static_cast<double>(one->fields.spacing()) : 0;
  if (spacing > 0) {
    sampling.spacing = spacing;
    sampling.min_samples = samples;
    most = std::max(samples, options.max_samples);
  }
  auto two =
      describe_shape(second, most, sampling, options, execution, begin[1], names[1], known[1]);
  if (!two) return two.status();
  if (a_first) return std::pair{std::move(*one), std::move(*two)};
  return std::pair{std::move(*two), std::move(*one)};
}

// The radius curvature_distance smooths over in match(), as a share of sqrt(area(B)): about
// the error of a right refined map (median 0.028 on complete TOSCA pairs), so that what it
// compares is placed alike by a right map and not by a wrong one. A scratch study scored the
// two candidates and the rival of every 4th SCAPE pair (18, complete) and kept the least: the
// mean error was 0.053 / 0.027 / 0.052 at 0.02 / 0.04 / 0.08, against 0.103 by
// signature_distance; on TOSCA (71) 0.049 at all three, against 0.047 (docs/evaluation.md).
inline constexpr double curvature_radius = 0.04;

// A small part's features matched by their curvature too (MatchOptions::part_curvature): the
// bilateral maps sum areas, and a body's front and back, or two legs, have about the same; their
// mean curvature differs. Feature p of A fits r of B by exp(-c), c the mean over the radii of
// the squared difference of their smoothed curvatures (CurvatureScore's) over the spread of B's,
// at the vertex of B within half a feature spacing of r that fits best (two meshes' samples lie
// up to that far apart); a feature whose curvature is its rim's at every radius fits every one.
inline constexpr double prior_radii[2] = {curvature_radius, 2 * curvature_radius};

// The curvatures the prior compares, once per call: per radius, both, and B's spread.
template <class Scalar, class Index>
struct PriorCurvature {
  std::vector<CurvatureScore<Scalar, Index>> at;
  std::vector<double> spread;
};

template <class Scalar, class Index>
PriorCurvature<Scalar, Index> prior_curvature(const Mesh<Scalar, Index>& a,
                                              const Mesh<Scalar, Index>& b) {
  PriorCurvature<Scalar, Index> out;
  const double r = std::clamp(share_of_b(a, b, 1.0), 1e-6, 1e6);
  for (const double radius : prior_radii) {
    out.at.emplace_back(a, b, r, radius);
    std::vector<double> h = out.at.back().hb;
    const double middle = median_of(h, 0.0);
    for (double& x : h) x = std::abs(x - middle);
    out.spread.push_back(std::max(median_of(h, 0.0), 1e-9));
  }
  return out;
}

// The largest share of B's area (unscaled, as small_part) whose parts get the prior: at 40-50%
// of B it moved as many re-tessellated parts either way (8 better, 10 worse of 26; under 40%, 23
// and 10 of 77) and spoiled TOSCA's cut michael15 -> michael8 (0.050 -> 0.604; study 35).
inline constexpr double prior_share = 0.4;

// The curvatures of the prior for a part under prior_share of B's area with
// MatchOptions::part_curvature; else none (no radii).
template <class Scalar, class Index>
PriorCurvature<Scalar, Index> prior_for(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                                        const MatchOptions& options) {
  if (!options.part_curvature || !(a.total_area() < prior_share * b.total_area())) return {};
  return prior_curvature(a, b);
}

// The mean squared curvature difference, over the radii where A's feature vertex `v` is
// counted, of v and B's vertex w; -1 when v is counted at none.
template <class Scalar, class Index>
double curvature_misfit(const PriorCurvature<Scalar, Index>& curvature, Id v, Id w) {
  double sum = 0;
  std::size_t counted = 0;
  for (std::size_t k = 0; k < curvature.at.size(); ++k) {
    const CurvatureScore<Scalar, Index>& at = curvature.at[k];
    if (!(at.a.mass[v] > 0)) continue;
    const double x = (at.a.value[v] - at.hb[w]) / curvature.spread[k];
    sum += x * x;
    ++counted;
  }
  return counted ? sum / static_cast<double>(counted) : -1;
}

template <class Scalar, class Index>
FeaturePrior curvature_prior(const PriorCurvature<Scalar, Index>& curvature,
                             const Described<Scalar, Index>& a, const Described<Scalar, Index>& b) {
  const std::size_t na = a.fields.size(), nb = b.fields.size();
  FeaturePrior prior{std::vector<double>(na * nb, 1.0), nb};
  const Scalar reach = feature_spacing(b.fields) / 2;
  std::vector<Id> near;
  for (std::size_t r = 0; r < nb; ++r) {
    near.clear();
    const Scalar* from_r = b.fields.distances(r);
    for (std::size_t w = 0; w < b.fields.vertex_count; ++w)
      if (from_r[w] <= reach) near.push_back(static_cast<Id>(w));
    for (std::size_t p = 0; p < na; ++p) {
      const auto v = static_cast<Id>(a.fields.sources[p]);
      double best = infinity<double>();
      for (const Id w : near) {
        const double misfit = curvature_misfit(curvature, v, w);
        if (misfit < 0) break;  // v's curvature is its rim's: it fits every feature
        best = std::min(best, misfit);
      }
      if (std::isfinite(best)) prior.fit[p * nb + r] = std::exp(-best);
    }
  }
  return prior;
}

// One sparse matching of `samples` samples on the smaller of the meshes given (describe_both;
// the shapes or their proxies), and with `dense` its dense map, refined and scored in `bases`
// when there are any.
template <class Scalar, class Index>
struct Candidate {
  Matches<Scalar, Index> matches;
  DescribedPair<Scalar, Index> described;  // A's samples and maps, and B's
  std::size_t samples_b = 0;
  Votes votes;         // the consistent matching's (consistent_votes), for the rival's matchings
  FeaturePrior prior;  // how A's features fit B's by themselves (curvature_prior; empty: none)
  DenseCorrespondence<Scalar, Index> dense;
  bool refined = false;
  double score = -1;      // signature_distance of the refined map
  double curvature = -1;  // and its curvature_distance (best_candidate's, at one ratio)
  bool rival = false;     // made by rival()
  bool regional = false;  // by rival() with some features kept near (the regional rival)
  std::size_t flip = 0;   // B's eigenfunction whose sign challenge_flips turned (0: none)
  bool mirrored = false;  // made by challenge_mirror
  bool doubted = false;   // the sparse half of the call's flag (best_candidate)
};

// The candidate's dense map refined in `bases` under `refine` and scored (signature_distance).
template <class Scalar, class Index>
Status refine_candidate(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                        const std::vector<SpectralBasis<Scalar, Index>>& bases,
                        const RefineOptions& refine, const Execution& execution,
                        Candidate<Scalar, Index>& out) {
  auto refined = refine_dense(a, b, out.dense, bases[0], bases[1], refine, execution);
  if (!refined) return refined.status();
  auto score = signature_distance(a, b, *refined, bases[0], bases[1]);
  if (!score) return score.status();
  out.dense = std::move(*refined);
  out.refined = true;
  out.score = *score;
  return {};
}

// The candidate's dense map from its matches, on [5000, 10000) of its scale, and with `bases`
// refined and scored.
template <class Scalar, class Index>
Status map_candidate(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                     const MatchOptions& options,
                     const std::vector<SpectralBasis<Scalar, Index>>& bases,
                     const Execution& execution, Candidate<Scalar, Index>& out) {
  auto dense = dense_correspondence(a, b, out.matches, options.dense_options,
                                    phase_of(execution, 5000, 8000, match_total));
  if (!dense) return dense.status();
  out.dense = std::move(*dense);
  if (bases.empty()) return {};
  return refine_candidate(a, b, bases, options.refine_options,
                          phase_of(execution, 8000, match_total, match_total), out);
}

template <class Scalar, class Index>
Result<Candidate<Scalar, Index>> candidate(const Mesh<Scalar, Index>& a,
                                           const Mesh<Scalar, Index>& b, std::size_t samples,
                                           const MatchOptions& options,
                                           const std::vector<SpectralBasis<Scalar, Index>>& bases,
                                           const Execution& execution,
                                           const DescribedPair<Scalar, Index>* previous,
                                           const PriorCurvature<Scalar, Index>* curvature) {
  Candidate<Scalar, Index> out;
  auto both = describe_both(a, b, samples, options, execution, previous);
  if (!both) return both.status();
  out.described = std::move(*both);
  const Described<Scalar, Index>& described_a = out.described.first;
  const Described<Scalar, Index>& described_b = out.described.second;
  out.samples_b = described_b.fields.size();
  if (curvature) out.prior = curvature_prior(*curvature, described_a, described_b);
  const Execution voting = phase_of(execution, 4000, 5000, match_total);
  auto voted = voted_matching(described_a.maps, described_a.fields, described_b.maps,
                              described_b.fields, options.consistent, voting, out.prior);
  if (!voted) return voted.status();
  if (voted->matches.empty() && !out.prior.fit.empty()) {  // none fits: match without it
    out.prior = {};
    auto plain = consistent_matching(described_a.maps, described_a.fields, described_b.maps,
                                     described_b.fields, options.consistent, Allowed{},
                                     voted->votes, quiet(voting));  // its phase is reported
    if (!plain) return plain.status();
    voted->matches = std::move(*plain);
  }
  out.matches = std::move(voted->matches);
  out.votes = std::move(voted->votes);
  if (!options.dense) return out;
  if (Status status = map_candidate(a, b, options, bases, execution, out); !status) return status;
  return out;
}

// Which features of B each feature p of A may take, by where `map` takes p's point: with
// away[p], those beyond 1.5 `spacing` of its image; else those within `spacing` of it. A
// feature whose point the map leaves unmatched may take any.
template <class Scalar, class Index>
Allowed allowed_by_map(const Described<Scalar, Index>& a, const Described<Scalar, Index>& b,
                       const DenseCorrespondence<Scalar, Index>& map, Scalar spacing,
                       const std::vector<char>& away) {
  const std::size_t na = a.fields.size(), nb = b.fields.size();
  Allowed allowed{std::vector<char>(na * nb, 1), nb};
  for (std::size_t p = 0; p < na; ++p) {
    const Index image = map.image[a.fields.sources[p]];
    if (image == map.unmatched) continue;
    for (std::size_t r = 0; r < nb; ++r) {
      const Scalar d = b.fields.distances(r)[image];
      allowed.mask[p * nb + r] = away[p] ? !(d < Scalar(1.5) * spacing) : d < spacing;
    }
  }
  return allowed;
}

// The consistent matching of a candidate's features (its samples, maps and votes) with each
// feature of A kept by where `map` takes it (allowed_by_map: with away[p], beyond 1.5 spacings of
// its image; else within a spacing, or `spacings` of them).
template <class Scalar, class Index>
Result<Matches<Scalar, Index>> matching_by_map(const MatchOptions& options,
                                               const Candidate<Scalar, Index>& of,
                                               const DenseCorrespondence<Scalar, Index>& map,
                                               const std::vector<char>& away,
                                               const Execution& execution, double spacings = 1) {
  const Described<Scalar, Index>& da = of.described.first;
  const Described<Scalar, Index>& db = of.described.second;
  const auto spacing = static_cast<Scalar>(spacings) * feature_spacing(db.fields);
  return consistent_matching(da.maps, da.fields, db.maps, db.fields, options.consistent,
                             allowed_by_map(da, db, map, spacing, away), of.votes, execution,
                             of.prior);
}

// The kept candidate's rival (MatchOptions::rival), on its samples and maps: the consistent
// matching with every feature of A kept beyond 1.5 spacings of B's features from where the
// kept map takes it, which finds the matching a symmetry of the shapes makes (on a human
// body, the half turn); its dense map, unrefined; and the matching again, each feature now
// kept within a spacing of where that map takes it, which puts back the features the first
// matching had to leave out (those near the symmetry's axis, which it maps near themselves).
// Its dense map, refined and scored, is the rival. The first map is not refined: it only
// places a mask a spacing wide; refined, it cost 0.25 s of a 5.5 s call at 12,500 vertices,
// and every 4th TOSCA pair's cut mean was 0.084 against 0.077 unrefined (docs/evaluation.md).
// With `away` (one flag per feature of A; empty: every feature), only the features flagged
// are kept away and the others are kept within a spacing of where the kept map takes them:
// the regional rival (MatchOptions::regional_rival).
template <class Scalar, class Index>
Result<Candidate<Scalar, Index>> rival(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                                       const Candidate<Scalar, Index>& kept,
                                       const MatchOptions& options,
                                       const std::vector<SpectralBasis<Scalar, Index>>& bases,
                                       const Execution& execution,
                                       const std::vector<char>& away = {}) {
  Candidate<Scalar, Index> out;
  out.described = kept.described;
  out.samples_b = kept.samples_b;
  out.votes = kept.votes;
  out.prior = kept.prior;
  out.rival = true;
  out.regional = !away.empty();
  // One round, on [begin, begin + 5000) of the scale: the matching kept by `map`
  // (matching_by_map), its map, refined in `refined_in` (empty: not refined).
  auto one_round = [&](const DenseCorrespondence<Scalar, Index>& map,
                       const std::vector<char>& flags, std::size_t begin,
                       const std::vector<SpectralBasis<Scalar, Index>>& refined_in,
                       Candidate<Scalar, Index>& into) {
    const Execution phase = phase_of(execution, begin, begin + 5000, match_total);
    auto matches = matching_by_map(options, out, map, flags, phase_of(phase, 0, 5000, match_total));
    if (!matches) return matches.status();
    into.matches = std::move(*matches);
    return map_candidate(a, b, options, refined_in, phase, into);
  };
  const std::size_t features = out.described.first.fields.size();
  const std::vector<char> every(features, 1), none(features, 0);
  Candidate<Scalar, Index> first;  // the matching away from the kept map
  Status status = one_round(kept.dense, away.empty() ? every : away, 0, {}, first);
  if (status) status = one_round(first.dense, none, 5000, bases, out);
  if (!status) return status;
  return out;
}

// A function on A's vertices low-passed: its projection (by A's mass) on the first `k`
// eigenfunctions of the basis, read back on every vertex.
template <class Scalar, class Index>
std::vector<double> low_pass(const SpectralBasis<Scalar, Index>& basis,
                             const std::vector<double>& values, std::size_t k) {
  k = std::min(k, basis.count);
  std::vector<double> coefficient(k, 0), out(values.size(), 0);
  for (std::size_t v = 0; v < values.size(); ++v) {
    const double* phi = basis.row(v);
    for (std::size_t i = 0; i < k; ++i) coefficient[i] += basis.mass[v] * phi[i] * values[v];
  }
  for (std::size_t v = 0; v < values.size(); ++v) {
    const double* phi = basis.row(v);
    for (std::size_t i = 0; i < k; ++i) out[v] += coefficient[i] * phi[i];
  }
  return out;
}

// Face f of A's corners and, when the map matches all three, their images on B (canonical
// vertices): whether it does.
template <class Scalar, class Index>
bool mapped_face(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                 const DenseCorrespondence<Scalar, Index>& map, std::size_t f, Id (&corner)[3],
                 Id (&image)[3]) {
  for (int k = 0; k < 3; ++k) {
    corner[k] = a.corner(f, k);
    if (map.image[corner[k]] == map.unmatched) return false;
    image[k] = b.canonical_vertex(map.image[corner[k]]);
  }
  return true;
}

// Where a dense map turns over, vertex by vertex: the share of the area of a vertex's faces
// whose image on B (the triangle of its corners' images) faces against B's normals there,
// smoothed by keeping the first `smoothing` eigenfunctions of A's basis (a share of a face
// turned here and there is the noise of a right map: 0.11-0.26 on average over the right
// vertices of complete TOSCA humans; a region mapped the wrong way round mostly 0.4-0.7,
// docs/evaluation.md). An unmatched vertex counts as upright. A vertex whose mapped faces'
// images all degenerate (the map crushes it onto an edge or a point) has no orientation to
// read: it counts as half turned, neither evidence for nor against, so that a region the map
// crushes while turning it (victoria1 -> victoria7: 287 of 5000 vertices) is not read as
// upright.
template <class Scalar, class Index>
std::vector<double> turned_region(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                                  const DenseCorrespondence<Scalar, Index>& map,
                                  const SpectralBasis<Scalar, Index>& basis_a,
                                  std::size_t smoothing) {
  const std::size_t n = a.vertex_count();
  std::vector<double> turned(n, 0), area(n, 0);
  std::vector<char> crushed(n, 0);  // has a mapped face whose image degenerates
  for (std::size_t f = 0; f < a.face_count(); ++f) {
    Id corner[3], image[3];
    if (!mapped_face(a, b, map, f, corner, image)) continue;
    const Vec3 p[3] = {frame_point(b, image[0]), frame_point(b, image[1]),
                       frame_point(b, image[2])};
    const ImageFacing facing = image_facing(b, p, image);
    const Vec3& e = facing.normal;
    if (e[0] == 0 && e[1] == 0 && e[2] == 0) {
      for (const Id v : corner) crushed[v] = 1;
      continue;
    }
    const bool against = facing.det < 0;
    const double face_area = static_cast<double>(a.face_area(f));
    for (const Id v : corner) {
      area[v] += face_area;
      if (against) turned[v] += face_area;
    }
  }
  for (std::size_t v = 0; v < n; ++v)
    turned[v] = area[v] > 0 ? turned[v] / area[v] : crushed[v] ? 0.5 : 0;
  return low_pass(basis_a, turned, smoothing);
}

// The regional rival's features (MatchOptions::regional_rival): those of A whose point lies
// where the kept map turns over (turned_region above turned_share), when such points make up
// at least regional_share of A's mapped area by the basis's mass; else none (empty). A tenth:
// a right map's turned share is 0.1-0.25 here and there, so the regional rival is made on
// most whole pairs (255 of TOSCA's 284 complete ones, 46 of SCAPE's 71), and kept by
// regional_better where it mends; at a fifth it was made on 66 and 10, and the mean error of
// the complete pairs was 0.0012 higher on TOSCA and 0.0046 on SCAPE (study14,
// docs/evaluation.md).
inline constexpr std::size_t turned_smoothing = 20;
inline constexpr double turned_share = 0.35;
inline constexpr double regional_share = 0.1;

template <class Scalar, class Index>
std::vector<char> turned_features(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                                  const Candidate<Scalar, Index>& kept,
                                  const SpectralBasis<Scalar, Index>& basis_a) {
  const std::vector<double> turned = turned_region(a, b, kept.dense, basis_a, turned_smoothing);
  double inside = 0, mapped = 0;
  for (std::size_t v = 0; v < turned.size(); ++v) {
    if (kept.dense.image[v] == kept.dense.unmatched) continue;
    mapped += basis_a.mass[v];
    if (turned[v] > turned_share) inside += basis_a.mass[v];
  }
  if (mapped <= 0 || inside < regional_share * mapped) return {};
  const auto& sources = kept.described.first.fields.sources;
  std::vector<char> away(sources.size(), 0);
  for (std::size_t p = 0; p < sources.size(); ++p) away[p] = turned[sources[p]] > turned_share;
  return away;
}

// How much of A a dense map tears apart: a map right on one region of A and turned on another
// must tear along the seam between them, where neighbours on A land far apart on B. Each edge
// of a face of A whose corners are all matched is stretched by the map: the length of the
// segment between its ends' images in B's frame over its own length in A's. The tear share is
// the share of A's area (a third of each face's to each of its edges) at edges stretched more
// than tear_stretch times the median of the stretches that are not zero (an edge the map
// crushes onto a vertex has none; on a map from a denser A they may be most); 0 when no face is
// mapped or none moves. It is the regional rival's second test (regional_better): the median
// over TOSCA's refined maps within 0.06 of the truth is 0.002, over those above 0.15 0.012
// (study14 in docs/evaluation.md).
inline constexpr double tear_stretch = 6;

template <class Scalar, class Index>
double tear_share(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                  const DenseCorrespondence<Scalar, Index>& map) {
  auto gap = [](const Vec3& p, const Vec3& q) {
    return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                     (p[2] - q[2]) * (p[2] - q[2]));
  };
  std::vector<double> stretch, weight;  // per edge of a mapped face
  for (std::size_t f = 0; f < a.face_count(); ++f) {
    Id corner[3], image[3];
    if (!mapped_face(a, b, map, f, corner, image)) continue;
    for (int k = 0; k < 3; ++k) {
      const double own = gap(frame_point(a, corner[k]), frame_point(a, corner[(k + 1) % 3]));
      if (!(own > 0)) continue;
      stretch.push_back(gap(frame_point(b, image[k]), frame_point(b, image[(k + 1) % 3])) / own);
      weight.push_back(static_cast<double>(a.face_area(f)));
    }
  }
  std::vector<double> moved;
  for (const double s : stretch)
    if (s > 0) moved.push_back(s);
  if (moved.empty()) return 0;
  const double limit = tear_stretch * median_of(std::move(moved), 0.0);
  double torn = 0, total = 0;
  for (std::size_t e = 0; e < stretch.size(); ++e) {
    total += weight[e];
    if (stretch[e] > limit) torn += weight[e];
  }
  return total > 0 ? torn / total : 0;
}

// The candidates' sample counts: samples, then 1.4 times as many for each next one (the
// issue's study: of two counts, one gave a right map for every complete human pair).
inline std::size_t candidate_samples(std::size_t samples, std::size_t c) {
  return static_cast<std::size_t>(
      std::lround(static_cast<double>(samples) * std::pow(1.4, static_cast<double>(c))));
}

// The sparse half of Correspondence::low_confidence: fewer than min_matched_share of A's
// `samples` found a match and, at once, the matches' maps disagree with their images by more
// than max_match_distance on average; or they disagree by more than unrelated_match_distance.
template <class Scalar, class Index>
bool doubtful_matches(const Matches<Scalar, Index>& matches, std::size_t samples) {
  double distance = 0;
  for (const auto& m : matches) distance += static_cast<double>(m.distance);
  const double matched = static_cast<double>(matches.size());
  if (!(matched > 0)) return false;
  const double mean = distance / matched;
  const bool few = matched < min_matched_share * static_cast<double>(samples);
  return (few && mean > max_match_distance) || mean > unrelated_match_distance;
}

// A candidate the call would flag: its matches are doubtful, or its dense map is flagged.
template <class Scalar, class Index>
bool flagged(const Candidate<Scalar, Index>& c) {
  return doubtful_matches(c.matches, c.described.first.fields.size()) || c.dense.low_confidence;
}

// Whether A and its image cover about as much surface (scaled_area_ratio within
// [whole_share, 1 / whole_share]); a part that is not gets no rival if it is small
// (small_part).
template <class Scalar, class Index>
bool whole_pair(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                const DenseCorrespondence<Scalar, Index>& map) {
  const double r = scaled_area_ratio(a, b, map);
  return r >= whole_share && r <= 1 / whole_share;
}

// A's share of B's area for curvature_distance: share_of_b, unscaled where the shapes are at one
// scale. Scaled by a part's map, it would move the part's curvature and its smoothing by up to
// a tenth (and moved the wave kernel signatures' energies enough to keep wrong rivals when
// parts were scored by them; docs/evaluation.md).
template <class Scalar, class Index>
double part_ratio(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                  const DenseCorrespondence<Scalar, Index>& map) {
  return std::clamp(share_of_b(a, b, static_cast<double>(map.scale)), 1e-6, 1e6);
}

// Whether A, not a whole_pair, is less than half of B's area. Unscaled: the map's scale is
// least sure where this is asked, on a map that may be wrong (on the test figure's parts of
// 10-30% wrong maps stretch to 1.3-2.4, and the half-turned map of a TOSCA body cut by 40%
// shrinks below 0.8, where the scaled share is under 0.4); so a part in smaller units than its
// whole counts as small, one in larger units as large. There no score we have chooses the
// rival over a map the call trusts: on the re-tessellated parts of 17-50% of every 8th TOSCA
// pair, scored by wave kernel signatures for parts, it was kept on 44 of 108 pairs, the better
// map on 13 and the worse on 28 (docs/evaluation.md). A part that small keeps its candidate
// unless the call would flag that map (challenge_rivals).
template <class Scalar, class Index>
bool small_part(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                const DenseCorrespondence<Scalar, Index>& map) {
  return !whole_pair(a, b, map) && a.total_area() < b.total_area() / 2;
}

// Whether the regional rival's map is better than the map kept: the lower product of
// curvature_distance and tear_share, so that each map's ratio to the other's on the one
// counts as much as on the other (a regional rival mends a seam the curvature may not see:
// study13 in docs/evaluation.md); with equal products (neither map tears) or a score that is
// not finite, the lower curvature_distance.
template <class Scalar, class Index>
bool regional_better(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                     const Candidate<Scalar, Index>& other, const Candidate<Scalar, Index>& kept) {
  const double mine = other.curvature * tear_share(a, b, other.dense);
  const double theirs = kept.curvature * tear_share(a, b, kept.dense);
  if (std::isfinite(mine) && std::isfinite(theirs) && mine != theirs) return mine < theirs;
  return other.curvature < kept.curvature;
}

// The rival of a candidate, `best`, and with `regional` its regional rivals (best_candidate), the
// i-th made on the progress of slot(first + i); each that wins replaces `best`. A rival is kept
// when its refined map keeps the curvature better (the regional rival of the map kept so far: when
// regional_better) and the call would not flag it unless it flags the other too: where the
// score cannot tell (a shape with an exact symmetry), a matching made under constraints must not
// trade a confident map for one the call would flag. A small_part's candidate is challenged
// only when the call would flag it, by its rival alone, which is kept only when the call would
// not flag it (and it keeps the curvature better): TOSCA's michael15 -> michael8 and michael11
// -> michael15 cut by 40% (half and 0.43 of B's area) have both candidates flagged and turned
// half around (0.59, 0.40) and their rivals right and unflagged (0.05-0.08); a rival kept
// whenever it scored better was more often the worse map on small parts (small_part). With
// this rule 9 TOSCA parts got better by more than 0.02 and 4 worse (docs/evaluation.md, study 25).
// The regional rivals are of the map kept so far and of the candidate the rival beat, whose
// turned region may be the one to mend (SCAPE mesh014 -> mesh068: the 70-sample candidate,
// 0.233, lost to its rival, 0.302, whose regional rival stays at 0.304, while the candidate's
// own is right, 0.049, and keeps the curvature best of all; docs/evaluation.md). Each is made
// where its map turns over on a tenth of A (turned_features). The second is kept by the rival's
// rule, the curvature alone: regional_better weighs how much a regional rival mends its own
// map's seam, and the map kept is not its own (on mesh032 -> mesh046 the candidate's regional
// rival tears less than the right map kept, 0.031, and is as wrong as the candidate, 0.52).
template <class Scalar, class Index, class Slot>
Status challenge_rivals(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                        const MatchOptions& options,
                        const std::vector<SpectralBasis<Scalar, Index>>& bases,
                        const CurvatureScore<Scalar, Index>& curvature, bool regional, Slot&& slot,
                        std::size_t first, Candidate<Scalar, Index>& best) {
  const bool small = small_part(a, b, best.dense);
  if (small && !flagged(best)) return {};
  Result<Candidate<Scalar, Index>> beaten = Status(Error::invalid_argument, "not beaten");
  auto challenge = [&](Result<Candidate<Scalar, Index>> other, bool by_tear,
                       bool keep_loser) -> Status {
    if (!other) return only_cancel(other.status());
    other->curvature = curvature(other->dense);
    const bool better =
        by_tear ? regional_better(a, b, *other, best) : other->curvature < best.curvature;
    if (better && (!flagged(*other) || (flagged(best) && !small))) {
      if (keep_loser) beaten = std::move(best);
      best = std::move(*other);
    }
    return {};
  };
  if (Status status = challenge(rival(a, b, best, options, bases, slot(first)), false, true);
      !status)
    return status;
  if (!regional || small) return {};
  // The map kept so far first: its regional rival is made before any challenge moves `best`.
  const Candidate<Scalar, Index>* of[2] = {&best, beaten ? &*beaten : nullptr};
  for (std::size_t k = 0; k < 2 && of[k]; ++k) {
    const std::vector<char> away = turned_features(a, b, *of[k], bases[0]);
    if (away.empty()) continue;
    auto other = rival(a, b, *of[k], options, bases, slot(first + 1 + k), away);
    if (Status status = challenge(std::move(other), k == 0, false); !status) return status;
  }
  return {};
}

// Whether a candidate challenged by its rivals (challenge_rivals), now `next`, is kept over the
// one kept so far, `best`, when their own candidate maps kept the curvature `own` and
// `best_own`: the challengers of the candidate whose own map keeps the curvature best are kept,
// unless the other's keep it better by more than candidate_margin (a share of theirs). The
// curvature_distance of two right maps of one pair differs by about that much (the median
// spread among the right maps made for a pair: 0.068 on TOSCA, 0.040 on SCAPE), and a half-turned
// map made from a wrong candidate may come within it of a right one (SCAPE mesh021 -> mesh045:
// 3.408 against 3.438). Over the 355 complete TOSCA and SCAPE pairs every margin from 0.02 to
// 0.10 kept the same half-turned pairs (study 21, docs/evaluation.md).
inline constexpr double candidate_margin = 0.05;

template <class Scalar, class Index>
bool challenged_better(const Candidate<Scalar, Index>& next, double own,
                       const Candidate<Scalar, Index>& best, double best_own) {
  if (own < best_own) return !(best.curvature < (1 - candidate_margin) * next.curvature);
  return next.curvature < (1 - candidate_margin) * best.curvature;
}

// A refinement whose images may go anywhere on B (RefineOptions::reach = +inf).
inline RefineOptions unbounded(RefineOptions refine) {
  refine.reach = infinity<double>();
  return refine;
}

// The kept map of a whole pair refined once more without the reach bound (MatchOptions::polish),
// and its scores read again.
template <class Scalar, class Index>
Status polish(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
              const MatchOptions& options, const std::vector<SpectralBasis<Scalar, Index>>& bases,
              const CurvatureScore<Scalar, Index>& curvature, const Execution& execution,
              Candidate<Scalar, Index>& kept) {
  const RefineOptions free = unbounded(options.refine_options);
  if (Status status = refine_candidate(a, b, bases, free, execution, kept); !status) return status;
  kept.curvature = curvature(kept.dense);
  return {};
}

// The mean over A's mapped vertices, by the basis's mass, of where a map turns over
// (turned_region); 0 with none mapped.
template <class Scalar, class Index>
double turned_mean(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                   const DenseCorrespondence<Scalar, Index>& map,
                   const SpectralBasis<Scalar, Index>& basis_a) {
  const std::vector<double> turned = turned_region(a, b, map, basis_a, turned_smoothing);
  double sum = 0, mass = 0;
  for (std::size_t v = 0; v < turned.size(); ++v) {
    if (map.image[v] == map.unmatched) continue;
    sum += basis_a.mass[v] * turned[v];
    mass += basis_a.mass[v];
  }
  return mass > 0 ? sum / mass : 0;
}

// The mean of the matches' Match::distance (eq. 3's disagreement of their maps); +inf for none.
template <class Scalar, class Index>
double mean_distance(const Matches<Scalar, Index>& matches) {
  if (matches.empty()) return infinity<double>();
  double sum = 0;
  for (const auto& m : matches) sum += static_cast<double>(m.distance);
  return sum / static_cast<double>(matches.size());
}

// The flips (MatchOptions::spectral_flips) are read at flip_size eigenfunctions (the constant and
// the next five), screened by a refinement from there to flip_screen (or as many as the bases
// have) in steps of 2, and one may turn over at most flip_turned of A (turned_mean: 0.09-0.27
// for the maps match() kept on four SCAPE pairs, 0.06-0.10 for the right flips of two of them,
// 0.5-0.93 for flips that mirror; study 28 in docs/evaluation.md).
inline constexpr std::size_t flip_size = 6;
inline constexpr std::size_t flip_screen = 30;
inline constexpr double flip_turned = 0.3;

// How least_curvature_flip searches: each flip's map refined under `screen` (flip_screen_options)
// and, when `again`, then under `then`; a flip is kept when its curvature is below `below` and
// it turns over more than flip_turned of A if `turned` (a mirror), at most that if not.
struct FlipSearch {
  RefineOptions screen, then;
  bool again = false;
  double below = infinity<double>();
  bool turned = false;
};

// A flip's screen: from flip_size to flip_screen eigenfunctions in steps of 2, unbounded.
inline RefineOptions flip_screen_options(const RefineOptions& refine) {
  RefineOptions screen = unbounded(refine);
  screen.first = flip_size;
  screen.last = flip_screen;
  screen.step = 2;
  return screen;
}

// Of the flips of `map` (flipped_map: B's eigenfunction j, 1 to 5, sign-turned), refined as
// `search` says, the one that keeps the curvature best among those it keeps, and in `flip` its
// j; or an empty map (flip untouched). A flip whose map cannot be made is set aside
// (only_cancel), as a failed rival is.
template <class Scalar, class Index>
Result<DenseCorrespondence<Scalar, Index>> least_curvature_flip(
    const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
    const DenseCorrespondence<Scalar, Index>& map, const SpectralBasis<Scalar, Index>& basis_a,
    const SpectralBasis<Scalar, Index>& basis_b, const FlipSearch& search,
    const CurvatureScore<Scalar, Index>& curvature, const Execution& execution, std::size_t& flip) {
  DenseCorrespondence<Scalar, Index> best;
  double lowest = search.below;
  for (std::size_t j = 1; j < flip_size; ++j) {
    const Execution phase = phase_of(execution, j - 1, j, flip_size - 1);
    const Execution first = search.again ? phase_of(phase, 0, 1, 2) : phase;
    auto turned = flipped_map(a, b, map, basis_a, basis_b, flip_size, j, first);
    if (turned) turned = refine_dense(a, b, *turned, basis_a, basis_b, search.screen, first);
    if (turned && search.again)
      turned = refine_dense(a, b, *turned, basis_a, basis_b, search.then, phase_of(phase, 1, 2, 2));
    if (!turned) {
      if (Status status = only_cancel(turned.status()); !status) return status;
      continue;  // this flip set aside
    }
    const double score = curvature(*turned);
    if (score < lowest && (turned_mean(a, b, *turned, basis_a) > flip_turned) == search.turned) {
      lowest = score;
      best = std::move(*turned);
      flip = j;
    }
  }
  return best;
}

// The kept candidate replaced by a challenger: its refined, scored map `other` and the matching
// made near it, so that matches and map agree.
template <class Scalar, class Index>
void replace_kept(Matches<Scalar, Index>&& matches, Candidate<Scalar, Index>&& other,
                  Candidate<Scalar, Index>& kept) {
  kept.matches = std::move(matches);
  kept.dense = std::move(other.dense);
  kept.score = other.score;
  kept.curvature = other.curvature;
}

// The kept map of a whole pair against its flips (MatchOptions::spectral_flips): the best screened
// flip that turns over at most flip_turned of A and keeps the curvature better than the kept map
// (least_curvature_flip), refined as the polish refines, replaces the kept map when it keeps the
// curvature better by candidate_margin, still turns over less than flip_turned, and the bilateral
// maps agree with it better than with the kept map: the consistent matching made near it
// (matching_by_map) has a lower mean Match::distance (eq. 3) than the one made near the kept map.
// Its sparse matches are then that matching, so that matches and map agree. On SCAPE's two
// complete pairs that every candidate and rival turned half around (mesh033 -> mesh064, mesh042 ->
// mesh028: 0.242, 0.298) the fourth eigenfunction's flip is right (0.028, 0.025), keeps the
// curvature best and the maps agree with it better (0.380 against 0.381, 0.398 against 0.405);
// on four pairs whose flip kept the curvature better and was nearer their mirror (SCAPE mesh050
// -> mesh055, TOSCA cat0 -> cat9, cat1 -> cat6, cat5 -> cat9) the maps agree with it worse
// (0.353 against 0.319, 0.389 / 0.369, 0.466 / 0.449, 0.413 / 0.396; study 28).
template <class Scalar, class Index>
Status challenge_flips(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                       const MatchOptions& options,
                       const std::vector<SpectralBasis<Scalar, Index>>& bases,
                       const CurvatureScore<Scalar, Index>& curvature, const Execution& execution,
                       Candidate<Scalar, Index>& kept) {
  if (bases[0].count < flip_size || bases[1].count < flip_size) return {};  // nothing to flip
  FlipSearch search;
  search.screen = flip_screen_options(options.refine_options);
  search.below = kept.curvature;
  std::size_t flip = 0;
  auto turned = least_curvature_flip(a, b, kept.dense, bases[0], bases[1], search, curvature,
                                     phase_of(execution, 0, 6, 10), flip);
  if (!turned) return turned.status();  // a cancel (failed flips are set aside)
  if (flip == 0) return {};
  Candidate<Scalar, Index> other;
  other.dense = std::move(*turned);
  if (Status status = polish(a, b, options, bases, curvature, phase_of(execution, 6, 9, 10), other);
      !status)
    return only_cancel(status);
  if (!(other.curvature < (1 - candidate_margin) * kept.curvature) ||
      turned_mean(a, b, other.dense, bases[0]) > flip_turned)
    return {};
  // Each feature within a spacing of its image (the rival's second round), under either map.
  const std::vector<char> none(kept.described.first.fields.size(), 0);
  const Execution last = phase_of(execution, 9, 10, 10);
  auto matches = matching_by_map(options, kept, other.dense, none, phase_of(last, 0, 1, 2));
  if (!matches) return only_cancel(matches.status());
  auto own = matching_by_map(options, kept, kept.dense, none, phase_of(last, 1, 2, 2));
  if (!own) return only_cancel(own.status());
  if (!(mean_distance(*matches) < mean_distance(*own))) return {};
  replace_kept(std::move(*matches), std::move(other), kept);
  kept.flip = flip;
  return {};
}

// B's own mirror, for MatchOptions::part_mirror: the maps of B onto itself from the identity
// with the sign of one of its eigenfunctions 1 to 5 turned (flipped_map), each refined as a
// flip is screened and then as the polish refines; of those that turn B over on more than
// flip_turned of it (turned_mean: a mirror reverses orientation, a flip that goes back to the
// identity does not), the one that keeps B's mean curvature best (a symmetry keeps it; a flip
// that no symmetry makes folds B and does not). On TOSCA the mirrors read turned over on
// 0.47-0.90 of B and keep the curvature at 1.6-3.1; the flips that go back to the identity
// 0.04-0.10; the folds keep it at 8-9, and on the animals they move B farther than the mirror
// does (study 34, docs/evaluation.md). Empty when none turns B over or the basis has fewer than
// flip_size eigenfunctions; a flip whose map cannot be made is set aside (only_cancel).
template <class Scalar, class Index>
Result<DenseCorrespondence<Scalar, Index>> own_mirror(const Mesh<Scalar, Index>& b,
                                                      const SpectralBasis<Scalar, Index>& basis,
                                                      const MatchOptions& options,
                                                      const Execution& execution) {
  if (basis.count < flip_size) return DenseCorrespondence<Scalar, Index>{};  // nothing to flip
  DenseCorrespondence<Scalar, Index> identity;
  identity.image.resize(b.vertex_count());
  for (std::size_t v = 0; v < identity.image.size(); ++v) identity.image[v] = static_cast<Index>(v);
  identity.confidence.assign(identity.image.size(), Scalar(1));
  identity.scale = Scalar(1);
  FlipSearch search;
  search.screen = flip_screen_options(options.refine_options);
  search.then = unbounded(options.refine_options);
  search.screen.area_ratio = search.then.area_ratio = 1;
  search.again = true;
  search.turned = true;
  std::size_t flip = 0;
  return least_curvature_flip(b, b, identity, basis, basis, search,
                              CurvatureScore<Scalar, Index>(b, b, 1, curvature_radius), execution,
                              flip);
}

// The kept map of a small part against its mirror image (MatchOptions::part_mirror): the kept
// map followed by B's own mirror (own_mirror), the consistent matching with each feature of A
// kept within mirror_spacings of where that takes it (matching_by_map), and its dense map,
// refined; kept when it keeps B's mean curvature, smoothed over mirror_radius, better than the
// kept map by mirror_margin (a share of the kept map's). A third of a human body matched by its
// half turn (left to right and front to back, which keeps orientation) is, followed by the
// mirror, its front-to-back reflection: a body's thickness from the truth, too far for the one
// spacing of the rival's second round to come back, and within three (study 33,
// docs/evaluation.md). The curvature smoothed over 0.04 (curvature_radius) tells that map from
// the half turn on a part no better than chance; over 0.08 it keeps the right one more often
// than not: with a margin of a tenth, of the 103 small parts challenged, 19 maps came out
// better by more than 0.02 and 3 worse (study 34). Its sparse matches are then that matching.
inline constexpr double mirror_spacings = 3;
inline constexpr double mirror_radius = 0.08;
inline constexpr double mirror_margin = 0.1;

template <class Scalar, class Index>
Status challenge_mirror(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                        const MatchOptions& options,
                        const std::vector<SpectralBasis<Scalar, Index>>& bases,
                        const CurvatureScore<Scalar, Index>& curvature, const Execution& execution,
                        Candidate<Scalar, Index>& kept) {
  auto mirror = own_mirror(b, bases[1], options, phase_of(execution, 0, 6, 10));
  if (!mirror) return mirror.status();  // a cancel (own_mirror sets failed flips aside)
  if (mirror->image.empty()) return {};
  DenseCorrespondence<Scalar, Index> composed = kept.dense;
  composed.face.clear();
  composed.barycentric.clear();
  for (Index& image : composed.image)
    if (image != composed.unmatched) image = mirror->image[image];
  const std::vector<char> none(kept.described.first.fields.size(), 0);
  const Execution round = phase_of(execution, 6, 10, 10);
  auto matches = matching_by_map(options, kept, composed, none,
                                 phase_of(round, 0, 5000, match_total), mirror_spacings);
  if (!matches) return only_cancel(matches.status());
  Candidate<Scalar, Index> other;
  other.matches = std::move(*matches);
  if (Status status = map_candidate(a, b, options, bases, round, other); !status)
    return only_cancel(status);
  const CurvatureScore<Scalar, Index> coarse(a, b, part_ratio(a, b, kept.dense), mirror_radius);
  if (!(coarse(other.dense) < (1 - mirror_margin) * coarse(kept.dense))) return {};
  other.curvature = curvature(other.dense);
  replace_kept(std::move(other.matches), std::move(other), kept);
  kept.mirrored = true;
  return {};
}

// The kept map's last challenges: a whole pair's polish and flips (MatchOptions::polish,
// spectral_flips) on the progress of `polish_phase` and `last_phase`, or a small part's mirror
// image (MatchOptions::part_mirror) on that of `last_phase`.
struct LastChallenges {
  bool polish = false, flips = false, mirror = false;
};

template <class Scalar, class Index>
Status challenge_kept(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b,
                      const MatchOptions& options,
                      const std::vector<SpectralBasis<Scalar, Index>>& bases,
                      const CurvatureScore<Scalar, Index>& curvature, const LastChallenges& with,
                      const Execution& polish_phase, const Execution& last_phase,
                      Candidate<Scalar, Index>& kept) {
  if (whole_pair(a, b, kept.dense)) {
    Status status;
    if (with.polish) status = polish(a, b, options, bases, curvature, polish_phase, kept);
    if (status && with.flips)
      status = challenge_flips(a, b, options, bases, curvature, last_phase, kept);
    return status;
  }
  if (with.mirror && small_part(a, b, kept.dense))
    return challenge_mirror(a, b, options, bases, curvature, last_phase, kept);
  return {};
}

// The sparse stage and the dense map on the meshes given, on [0, end) of match()'s scale: the
// bases, then each candidate with its own challengers (challenge_rivals: its rival and, where the
// map kept so far turns over a tenth of A, its regional rival, and where the candidate the rival
// beat does, that one's too; none on a small_part); of the candidates so challenged, the one
// whose refined map keeps the shapes' mean curvature best (the least curvature_distance, at the
// first candidate's part_ratio) is kept (without MatchOptions::rival_each_candidate, the best
// candidate alone is challenged, after the last). Each candidate is challenged: on
// TOSCA's victoria21 -> victoria4 the 70-sample candidate (error 0.31) loses to the 50-sample
// one (0.27), both half-turned, and its rival is right (0.05) and keeps the curvature best of
// every map made (docs/evaluation.md, study 21). A human body turned half around keeps its wave
// kernel signatures (signature_distance) about as well as the right map does, and its curvature
// not (docs/evaluation.md). On a whole pair the map kept is then polished (MatchOptions::polish)
// and challenged by its flips (MatchOptions::spectral_flips), on a small part by its mirror
// image (MatchOptions::part_mirror).
// Only the first candidate's errors are the call's (and a cancel): a
// later one that cannot be made (more samples than the mesh has vertices, or a rival matching
// with too few matches) is left out, and so is a flip that cannot be made.
template <class Scalar, class Index>
Result<Candidate<Scalar, Index>> best_candidate(const Mesh<Scalar, Index>& a,
                                                const Mesh<Scalar, Index>& b,
                                                const MatchOptions& options, std::size_t end) {
  const Execution& execution = options.execution;
  const bool refine = options.dense && options.refine;
  Result<std::vector<SpectralBasis<Scalar, Index>>> bases =
      std::vector<SpectralBasis<Scalar, Index>>{};
  if (refine) bases = both_bases(a, b, options, phase_of(execution, 0, 1000, match_total));
  if (!bases) return bases.status();
  // Without a score there is nothing to choose by: one candidate.
  const std::size_t count = bases->empty() ? 1 : options.candidates;
  const bool with_rival = !bases->empty() && options.rival;
  const std::size_t begin = refine ? 1000 : 0;
  // A map allowed to mirror (DenseOptions::mirror) turns over by design: nothing to mend.
  const bool with_regional = with_rival && options.regional_rival && !options.dense_options.mirror;
  // The progress slots: each candidate, then its rival and regional rivals (after the last
  // candidate, once, when only the best is challenged), then the polish.
  const bool each = with_rival && options.rival_each_candidate;
  const std::size_t rivals = (with_rival ? 1 : 0) + (with_regional ? 2 : 0);
  const std::size_t per_candidate = 1 + (each ? rivals : 0);
  const std::size_t polish_slot = count * per_candidate + (each ? 0 : rivals);
  // A map allowed to mirror has no turned share to keep a flip's by.
  const LastChallenges last_challenges{
      !bases->empty() && options.polish,
      !bases->empty() && options.spectral_flips && !options.dense_options.mirror,
      !bases->empty() && options.part_mirror};
  const std::size_t flip_slot = polish_slot + (last_challenges.polish ? 1 : 0);
  const std::size_t share =
      (end - begin) / (flip_slot + (last_challenges.flips || last_challenges.mirror ? 1 : 0));
  auto slot = [&](std::size_t i) {
    return phase_of(execution, begin + i * share, begin + (i + 1) * share, match_total);
  };
  Result<Candidate<Scalar, Index>> best = Status(Error::invalid_argument, "no candidate");
  // The last candidate's samples and maps: the next one's first samples are the same
  // (farthest-point order), and their maps are copied.
  DescribedPair<Scalar, Index> last;
  // Every refined map's curvature_distance, at the first candidate's ratio.
  const bool scored = !bases->empty();
  CurvatureScore<Scalar, Index> curvature;
  // The sparse half of Correspondence::low_confidence reads the first candidate's matching, at
  // `samples`, where its thresholds were chosen, as well as the kept one's: a pair with no
  // correspondence (TOSCA's horse0 -> michael0) can have a later candidate that passes them.
  bool first_doubtful = false;
  double best_own = 0;  // the curvature_distance of the candidate `best` was challenged from
  const auto prior = prior_for(a, b, options);  // a small part's (MatchOptions::part_curvature)
  // A candidate's rivals, from progress slot `first` on.
  auto challenge = [&](Candidate<Scalar, Index>& c, std::size_t first) -> Status {
    return challenge_rivals(a, b, options, *bases, curvature, with_regional, slot, first, c);
  };
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t first = c * per_candidate;
    auto next = candidate(a, b, candidate_samples(options.samples, c), options, *bases, slot(first),
                          c == 0 ? nullptr : &last, prior.at.empty() ? nullptr : &prior);
    if (!next && (c == 0 || next.status().code() == Error::cancelled)) return next.status();
    if (!next) continue;
    if (c + 1 < count) last = next->described;
    if (c == 0) {
      first_doubtful = doubtful_matches(next->matches, next->described.first.fields.size());
      if (scored) curvature = {a, b, part_ratio(a, b, next->dense), curvature_radius};
    }
    if (scored) next->curvature = curvature(next->dense);
    const double own = next->curvature;
    if (each)
      if (Status status = challenge(*next, first + 1); !status) return status;
    if (c == 0 || challenged_better(*next, own, *best, best_own)) {
      best = std::move(next);
      best_own = own;
    }
  }
  if (with_rival && !each && best)
    if (Status status = challenge(*best, count); !status) return status;
  if (best)
    if (Status status = challenge_kept(a, b, options, *bases, curvature, last_challenges,
                                       slot(polish_slot), slot(flip_slot), *best);
        !status)
      return status;
  if (best)
    best->doubted =
        first_doubtful || doubtful_matches(best->matches, best->described.first.fields.size());
  return best;
}

// The correspondence of the kept candidate, with the sparse matches given (on the shapes:
// the candidate's; with proxies: lifted to the full meshes).
template <class Scalar, class Index>
Correspondence<Scalar, Index> correspondence_of(const Candidate<Scalar, Index>& kept,
                                                Matches<Scalar, Index> matches) {
  Correspondence<Scalar, Index> out;
  out.matches = std::move(matches);
  out.samples = kept.described.first.fields.size();
  out.samples_b = kept.samples_b;
  out.refined = kept.refined;
  out.signature_distance = kept.score;
  out.curvature_distance = kept.curvature;
  out.rival = kept.rival;
  out.regional_rival = kept.regional;
  out.spectral_flip = kept.flip;
  out.part_mirror = kept.mirrored;
  return out;
}

// The correspondence from its parts: the flag (see Correspondence::low_confidence) from the
// coverage, the kept candidate's doubt (Candidate::doubted) and the dense map's flag, and the
// last progress report.
template <class Scalar, class Index>
Result<Correspondence<Scalar, Index>> finish_match(Correspondence<Scalar, Index> out, bool doubted,
                                                   const MatchOptions& options) {
  out.low_confidence = out.coverage < static_cast<Scalar>(low_coverage) || doubted ||
                       (options.dense && out.dense.low_confidence);
  const Execution& execution = options.execution;
  if (execution.progress && !execution.progress(match_total, match_total)) return cancelled();
  return out;
}

}  // namespace detail

template <class Scalar, class Index>
Result<Correspondence<Scalar, Index>> match(const Mesh<Scalar, Index>& a,
                                            const Mesh<Scalar, Index>& b,
                                            const MatchOptions& options) {
  Status status = detail::check_mesh(a, "mesh A");
  if (status) status = detail::check_mesh(b, "mesh B");
  if (status) status = detail::check_match_options(options);
  if (!status) return status;
  const MatchOptions used = detail::layout_for(a, b, options);
  auto best = detail::best_candidate(a, b, used, detail::match_total);
  if (!best) return best.status();
  Correspondence<Scalar, Index> out = detail::correspondence_of(*best, best->matches);
  out.sides = used.maps.sides;
  if (options.dense) {
    out.dense = std::move(best->dense);
    out.coverage = detail::dense_coverage(a, out.dense);
  } else {
    out.coverage = detail::sparse_coverage(a, best->described.first.fields, out.matches);
  }
  return detail::finish_match(std::move(out), best->doubted, options);
}

template <class Scalar, class Index>
Result<Correspondence<Scalar, Index>> match(const Mesh<Scalar, Index>& a,
                                            const Mesh<Scalar, Index>& b,
                                            const Proxy<Scalar, Index>& proxy_a,
                                            const Proxy<Scalar, Index>& proxy_b,
                                            const MatchOptions& options) {
  Status status = detail::check_mesh(a, "mesh A");
  if (status) status = detail::check_mesh(b, "mesh B");
  if (status) status = detail::check_proxy(proxy_a, "A");
  if (status) status = detail::check_proxy(proxy_b, "B");
  if (status) status = detail::check_match_options(options);
  if (!status) return status;
  // The proxies' dense map is made (and refined, and chosen by) only when it is refined: its
  // images become the landmarks of the full map.
  MatchOptions coarse_options = detail::layout_for(proxy_a.mesh, proxy_b.mesh, options);
  coarse_options.dense = options.dense && options.refine;
  auto best = detail::best_candidate(proxy_a.mesh, proxy_b.mesh, coarse_options,
                                     options.dense ? 8000 : detail::match_total);
  if (!best) return best.status();
  auto lifted = lift_matches(best->matches, proxy_a, a, proxy_b, b);
  if (!lifted) return lifted.status();
  Correspondence<Scalar, Index> out = detail::correspondence_of(*best, std::move(*lifted));
  out.sides = coarse_options.maps.sides;
  if (!options.dense) {
    out.coverage =
        detail::sparse_coverage(proxy_a.mesh, best->described.first.fields, best->matches);
    return detail::finish_match(std::move(out), best->doubted, options);
  }
  // With the refined map, each match's image on B moves to that map's: the full map is placed
  // by landmarks the whole map agrees with.
  Matches<Scalar, Index> landmarks = best->matches;
  for (auto& m : landmarks) {
    if (best->refined && best->dense.image[m.a] != best->dense.unmatched)
      m.b = best->dense.image[m.a];
  }
  auto dense = dense_correspondence(
      a, b, proxy_a, proxy_b, landmarks, options.dense_options,
      detail::phase_of(options.execution, 8000, detail::match_total, detail::match_total));
  if (!dense) return dense.status();
  out.dense = std::move(*dense);
  out.coverage = detail::dense_coverage(a, out.dense);
  return detail::finish_match(std::move(out), best->doubted, options);
}
