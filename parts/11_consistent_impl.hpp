// --------------------------------------------------------------------------------------------
// 11. Consistent correspondence (paper eq. 2-3), definitions
// --------------------------------------------------------------------------------------------
// parts/11_consistent_impl.hpp; the declarations: parts/11_consistent.hpp

namespace detail {

// The fields describe the map set's points on the map set's mesh (`shape` names them: "A").
template <class Scalar, class Index>
Status check_maps_and_fields(const MapSet<Scalar, Index>& maps,
                             const GeodesicFields<Scalar, Index>& fields, const char* shape) {
  const std::string what = std::string("the fields of ") + shape;
  Status status = check_field_arrays(fields, what.c_str());
  if (!status) return status;
  if (maps.mesh_id != fields.mesh_id) {
    return failure(Error::invalid_argument, "the maps and the fields of ", shape,
                   " were made on different meshes (mesh ", hex(maps.mesh_id), " and mesh ",
                   hex(fields.mesh_id), ")");
  }
  if (maps.points != fields.sources) {
    return failure(Error::invalid_argument, "the maps of ", shape,
                   " are of other points than its fields (", maps.points.size(), " and ",
                   fields.size(), " points)");
  }
  return {};
}

inline Status check_consistent_options(const ConsistentOptions& o) {
  if (o.candidates == 0 || o.candidates > 64) {
    return failure(Error::invalid_argument, "candidates must be between 1 and 64, got ",
                   o.candidates);
  }
  if (Status status = check_non_negative("alpha", o.alpha); !status) return status;
  if (!(o.discretise >= 0 && o.discretise <= 1))
    return failure(Error::invalid_argument, "discretise must be in [0, 1], got ", o.discretise);
  if (!(o.keep >= 0 && o.keep <= 1))
    return failure(Error::invalid_argument, "keep must be in [0, 1], got ", o.keep);
  if (o.rounds > 1000)
    return failure(Error::invalid_argument, "rounds must be at most 1000, got ", o.rounds);
  if (o.neighbours > 1024)
    return failure(Error::invalid_argument, "neighbours must be at most 1024, got ", o.neighbours);
  return {};
}

template <class Scalar>
Scalar median_of(std::vector<Scalar> values, Scalar otherwise) {
  if (values.empty()) return otherwise;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// How well each feature of A fits each feature of B by itself, in [0, 1], na x nb row by row
// (empty: 1 for all). The affinity of two matches p -> r, q -> t is multiplied by the fit of
// both, so it weighs the candidates, the spectral matching and every support alike. match()
// gives a small part one from curvature (detail::curvature_prior); the paper's objective
// has none.
struct FeaturePrior {
  std::vector<double> fit;
  std::size_t nb = 0;
  double operator()(std::size_t p, std::size_t r) const {
    return fit.empty() ? 1 : fit[p * nb + r];
  }
};

// The two terms of eq. (2)-(3) between two matches p -> r and q -> t of A's features to B's,
// each over its typical value on right pairs, and their affinity (see ConsistentOptions),
// times the prior's fit of both matches.
template <class Scalar, class Index>
class PairCost {
 public:
  PairCost(const MapSet<Scalar, Index>& a, const GeodesicFields<Scalar, Index>& fa,
           const MapSet<Scalar, Index>& b, const GeodesicFields<Scalar, Index>& fb, double alpha,
           bool skip_bordered, const FeaturePrior& prior)
      : a_(a),
        fa_(fa),
        b_(b),
        fb_(fb),
        alpha_(static_cast<Scalar>(alpha)),
        skip_bordered_(skip_bordered),
        prior_(prior) {}

  Scalar distance_a(std::size_t p, std::size_t q) const { return distance(fa_, p, q); }
  Scalar distance_b(std::size_t r, std::size_t t) const { return distance(fb_, r, t); }
  Scalar scale() const noexcept { return scale_; }
  // delta: the L1 distance of the two maps of each direction, averaged (2 where undefined).
  Scalar dissimilarity(std::size_t p, std::size_t q, std::size_t r, std::size_t t) const {
    return pair_dissimilarity(a_, b_, p, q, r, t);
  }
  // gamma: |s d_A - d_B| (+inf where a distance is: another component).
  Scalar inconsistency(std::size_t p, std::size_t q, std::size_t r, std::size_t t) const {
    return std::abs(scale_ * distance_a(p, q) - distance_b(r, t));
  }
  // exp(-(delta / sigma_delta)^2 - alpha (gamma / sigma_gamma)^2), the geodesic term once
  // calibrate_geometry() has set its scales, times the prior's fit of p -> r and of q -> t.
  Scalar affinity(std::size_t p, std::size_t q, std::size_t r, std::size_t t) const {
    if (left_out(p, q, r, t)) return Scalar(0);
    const Scalar d = dissimilarity(p, q, r, t) / sigma_delta_;
    Scalar exponent = d * d;
    if (geometry_) {
      const Scalar g = inconsistency(p, q, r, t) / sigma_gamma_;
      exponent += alpha_ * g * g;
    }
    if (!std::isfinite(exponent)) return Scalar(0);
    return std::exp(-exponent) * static_cast<Scalar>(prior_(p, r) * prior_(q, t));
  }
  // sigma_delta: the median delta over the pairs of a matching (per feature of A, a feature
  // of B or npos) that is mostly right: the most-voted one.
  void calibrate_dissimilarity(const std::vector<std::size_t>& image) {
    std::vector<Scalar> deltas;
    for_pairs(image, [&](std::size_t p, std::size_t q) {
      if (!left_out(p, q, image[p], image[q]))
        deltas.push_back(dissimilarity(p, q, image[p], image[q]));
    });
    // The floor keeps the affinity defined where every right pair costs nothing (a shape and
    // its exact copy).
    sigma_delta_ = std::max(median_of(deltas, Scalar(1)), Scalar(1e-6));
  }
  // s, the median ratio d_B / d_A, and sigma_gamma, the median gamma, over the pairs of a
  // matching; from then on the affinity has the geodesic term (when alpha > 0). The most-voted
  // matching would not do for s: on a partial A its wrong matches lie farther apart on B.
  void calibrate_geometry(const std::vector<std::size_t>& image) {
    std::vector<Scalar> ratios, gammas;
    for_pairs(image, [&](std::size_t p, std::size_t q) {
      const Scalar da = distance_a(p, q), db = distance_b(image[p], image[q]);
      if (da > 0 && db > 0 && std::isfinite(da) && std::isfinite(db)) ratios.push_back(db / da);
    });
    scale_ = median_of(ratios, Scalar(1));
    for_pairs(image, [&](std::size_t p, std::size_t q) {
      const Scalar g = inconsistency(p, q, image[p], image[q]);
      if (std::isfinite(g)) gammas.push_back(g);
    });
    sigma_gamma_ = std::max(median_of(gammas, Scalar(1)), Scalar(1e-6) * distance_scale());
    geometry_ = alpha_ > 0;
  }

 private:
  // The maps of p -> r, q -> t are left out (ConsistentOptions::skip_bordered).
  bool left_out(std::size_t p, std::size_t q, std::size_t r, std::size_t t) const {
    return skip_bordered_ && (a_.bordered[a_.pair_index(p, q)] || b_.bordered[b_.pair_index(r, t)]);
  }
  static Scalar distance(const GeodesicFields<Scalar, Index>& f, std::size_t i, std::size_t j) {
    return f.distances(i)[static_cast<std::size_t>(f.sources[j])];
  }
  // B's largest distance, the unit of the floor on sigma_gamma (1 for fields that reach
  // nothing): relative, so the floor means the same at any scale.
  Scalar distance_scale() const {
    const Scalar largest = fb_.largest_distance();
    return largest > 0 ? largest : Scalar(1);
  }
  template <class Visit>
  static void for_pairs(const std::vector<std::size_t>& image, Visit&& visit) {
    for (std::size_t p = 0; p < image.size(); ++p) {
      for (std::size_t q = p + 1; q < image.size(); ++q) {
        if (image[p] != npos && image[q] != npos && image[p] != image[q]) visit(p, q);
      }
    }
  }
  const MapSet<Scalar, Index>& a_;
  const GeodesicFields<Scalar, Index>& fa_;
  const MapSet<Scalar, Index>& b_;
  const GeodesicFields<Scalar, Index>& fb_;
  Scalar alpha_;
  bool skip_bordered_;
  const FeaturePrior& prior_;
  Scalar scale_ = 1, sigma_delta_ = 1, sigma_gamma_ = 1;
  bool geometry_ = false;
};

// Whether fewer than a tenth of the set's defined maps are whole (ConsistentOptions::
// skip_bordered); true for a set that does not know (MapSet::bordered empty).
template <class Scalar, class Index>
bool mostly_bordered(const MapSet<Scalar, Index>& set) {
  if (set.bordered.empty()) return true;
  std::size_t defined = 0, whole = 0;
  for (std::size_t k = 0; k < set.map_count(); ++k) {
    if (set.states[k] != MapState::defined) continue;
    ++defined;
    whole += set.bordered[k] == 0;
  }
  return 10 * whole < defined;
}

// Which features of B each feature of A may take: any (no mask), or those of a mask of
// na x nb, row by row. match()'s rival matching (MatchOptions::rival) is made under masks.
struct Allowed {
  std::vector<char> mask;
  std::size_t nb = 0;
  bool operator()(std::size_t p, std::size_t r) const { return mask.empty() || mask[p * nb + r]; }
};

// Step 1: per feature of A, the `count` allowed features of B with most of its votes (ties:
// lower index; none without votes), as (feature of A, feature of B) pairs, most voted first.
inline std::vector<std::pair<std::size_t, std::size_t>> vote_candidates(const Votes& votes,
                                                                        std::size_t count,
                                                                        const Allowed& allowed) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < votes.na; ++i) {
    order.clear();
    for (std::size_t r = 0; r < votes.nb; ++r) {
      if (allowed(i, r) && votes(i, r) > 0) order.push_back(r);
    }
    const std::size_t kept = std::min(count, order.size());
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(kept), order.end(),
                      [&](std::size_t r, std::size_t t) {
                        return votes(i, r) != votes(i, t) ? votes(i, r) > votes(i, t) : r < t;
                      });
    for (std::size_t k = 0; k < kept; ++k) out.push_back({i, order[k]});
  }
  return out;
}

// The largest affinity matrix spectral matching makes: 2^28 entries (2 GiB of doubles), for
// instance 256 features of A with 64 candidates each.
inline constexpr std::size_t max_affinity_entries = std::size_t{1} << 28;

// The affinity of n candidate matches of na features is n x n: checked like every allocation
// whose size comes from the input.
inline Status check_affinity(std::size_t n, std::size_t na) {
  std::size_t entries = 0;
  if (multiply(n, n, entries) && entries <= max_affinity_entries) return {};
  return failure(Error::too_large, "the affinity of ", n, " candidate matches (", na,
                 " features of A) would have ", static_cast<double>(n) * static_cast<double>(n),
                 " entries; at most ", max_affinity_entries,
                 " are allowed: use fewer candidates or fewer features");
}

// Steps 2 and 3: the affinity matrix of the candidates, its principal eigenvector by power
// iteration (Leordeanu and Hebert 2005), and the greedy one-to-one discretisation. Returns,
// per feature of A, its feature of B or npos.
template <class Scalar, class Index>
Result<std::vector<std::size_t>> spectral_matching(
    const PairCost<Scalar, Index>& cost,
    const std::vector<std::pair<std::size_t, std::size_t>>& candidates, std::size_t na,
    std::size_t nb, double discretise, const Execution& execution) {
  const std::size_t n = candidates.size();
  if (Status status = check_affinity(n, na); !status) return status;
  const std::size_t entries = n * n;
  std::vector<Scalar> affinity(entries, Scalar(0));
  Status status = parallel_for(n, execution, [&](unsigned, std::size_t x) {
    const auto [p, r] = candidates[x];
    for (std::size_t y = 0; y < n; ++y) {
      const auto [q, t] = candidates[y];
      if (p != q && r != t) affinity[x * n + y] = cost.affinity(p, q, r, t);
    }
  });
  if (!status) return status;
  std::vector<Scalar> v(n, Scalar(1)), next(n);
  for (int iteration = 0; iteration < 100; ++iteration) {
    Scalar norm = 0;
    for (std::size_t x = 0; x < n; ++x) {
      Scalar sum = 0;
      for (std::size_t y = 0; y < n; ++y) sum += affinity[x * n + y] * v[y];
      next[x] = sum;
      norm += sum * sum;
    }
    if (!(norm > 0)) break;  // no two candidates agree: nothing to match
    norm = std::sqrt(norm);
    Scalar change = 0;
    for (std::size_t x = 0; x < n; ++x) {
      change += std::abs(next[x] / norm - v[x]);
      v[x] = next[x] / norm;
    }
    if (change < Scalar(1e-7)) break;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t x, std::size_t y) { return v[x] != v[y] ? v[x] > v[y] : x < y; });
  std::vector<std::size_t> image(na, npos);
  std::vector<char> taken(nb, 0);
  const Scalar floor = n ? static_cast<Scalar>(discretise) * v[order.front()] : Scalar(0);
  for (const std::size_t x : order) {
    const auto [p, r] = candidates[x];
    if (!(v[x] > 0) || v[x] < floor) break;
    if (image[p] != npos || taken[r]) continue;
    image[p] = r;
    taken[r] = 1;
  }
  return image;
}

// The support of p -> r: its summed affinity with the other matches of `image`.
template <class Scalar, class Index>
Scalar support(const PairCost<Scalar, Index>& cost, const std::vector<std::size_t>& image,
               std::size_t p, std::size_t r) {
  Scalar sum = 0;
  for (std::size_t q = 0; q < image.size(); ++q) {
    if (q != p && image[q] != npos && image[q] != r) sum += cost.affinity(p, q, r, image[q]);
  }
  return sum;
}

// Step 4, one round: every feature of A takes the allowed feature of B with the largest
// support (ties: lower index), all at once; then one-to-one by support (ties: lower feature of A),
// keeping those with `keep` of the best support. Returns the new matches; `supports` gets
// theirs.
template <class Scalar, class Index>
Result<std::vector<std::size_t>> refine_once(const PairCost<Scalar, Index>& cost,
                                             const std::vector<std::size_t>& image, std::size_t nb,
                                             double keep, const Allowed& allowed,
                                             const Execution& execution,
                                             std::vector<Scalar>& supports) {
  const std::size_t na = image.size();
  std::vector<std::size_t> best(na, npos);
  std::vector<Scalar> best_support(na, Scalar(0));
  Status status = parallel_for(na, execution, [&](unsigned, std::size_t p) {
    for (std::size_t r = 0; r < nb; ++r) {
      if (!allowed(p, r)) continue;
      const Scalar s = support(cost, image, p, r);
      if (s > best_support[p]) best_support[p] = s, best[p] = r;
    }
  });
  if (!status) return status;
  std::vector<std::size_t> order(na);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return best_support[x] != best_support[y] ? best_support[x] > best_support[y] : x < y;
  });
  const Scalar floor = na ? static_cast<Scalar>(keep) * best_support[order.front()] : Scalar(0);
  std::vector<std::size_t> next(na, npos);
  std::vector<char> taken(nb, 0);
  supports.assign(na, Scalar(0));
  for (const std::size_t p : order) {
    if (best[p] == npos || !(best_support[p] > 0) || best_support[p] < floor) break;
    if (taken[best[p]]) continue;
    next[p] = best[p];
    taken[best[p]] = 1;
    supports[p] = best_support[p];
  }
  return next;
}

// The score of a match: the margin of its support over the next best allowed feature of B,
// relative to its own (1: no other feature of B fits nearly as well; 0: another fits as well). A
// feature whose true image lies between two features of B, or near a symmetric twin, scores
// low, so the best matches come first.
template <class Scalar, class Index>
Scalar support_margin(const PairCost<Scalar, Index>& cost, const std::vector<std::size_t>& image,
                      std::size_t p, std::size_t nb, const Allowed& allowed, Scalar own) {
  if (!(own > 0)) return Scalar(0);
  Scalar second = 0;
  for (std::size_t t = 0; t < nb; ++t) {
    if (t != image[p] && allowed(p, t)) second = std::max(second, support(cost, image, p, t));
  }
  return std::max(Scalar(0), own - second) / own;
}

// Step 5: the vertex of B where matched feature p lies, near its feature r = image[p]: of the
// vertices within `radius` of r (r included), the one whose distances to the images of p's
// `neighbours` nearest other matches (on A) best agree, in L1, with p's own times the scale:
// eq. (2)'s geodesic term for p, minimised over B's vertices (ties: lower vertex).
template <class Scalar, class Index>
Index locate(const PairCost<Scalar, Index>& cost, const GeodesicFields<Scalar, Index>& fb,
             const std::vector<std::size_t>& image, std::size_t p, std::size_t neighbours,
             Scalar radius, std::vector<std::pair<Scalar, std::size_t>>& near) {
  const std::size_t r = image[p];
  near.clear();
  for (std::size_t q = 0; q < image.size(); ++q) {
    const Scalar d = cost.distance_a(p, q);
    if (q != p && image[q] != npos && std::isfinite(d)) near.push_back({d, q});
  }
  const std::size_t k = std::min(neighbours, near.size());
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
  near.resize(k);
  const Scalar* from_r = fb.distances(r);
  Index best_vertex = fb.sources[r];
  Scalar best = infinity<Scalar>();
  for (std::size_t w = 0; w < fb.vertex_count && k > 0; ++w) {
    if (!(from_r[w] <= radius)) continue;
    Scalar sum = 0;
    for (const auto& [d, q] : near) sum += std::abs(cost.scale() * d - fb.distances(image[q])[w]);
    if (sum < best) best = sum, best_vertex = static_cast<Index>(w);
  }

  return best_vertex;
}

// The spacing of B's features: the median distance from a feature to its nearest other.
template <class Scalar, class Index>
Scalar feature_spacing(const GeodesicFields<Scalar, Index>& f) {
  std::vector<Scalar> nearest;
  for (std::size_t r = 0; r < f.size(); ++r) {
    Scalar d = infinity<Scalar>();
    for (std::size_t t = 0; t < f.size(); ++t) {
      const Scalar x = f.distances(r)[static_cast<std::size_t>(f.sources[t])];
      if (t != r && x > 0) d = std::min(d, x);
    }
    if (std::isfinite(d)) nearest.push_back(d);
  }
  return median_of(nearest, Scalar(0));
}

// Step 4's rounds, until nothing changes; `image` and `supports` become the last round's.
// Progress: the rounds share [begin, end) of the job's scale.
template <class Scalar, class Index>
Status refine_rounds(const PairCost<Scalar, Index>& cost, std::size_t nb,
                     const ConsistentOptions& options, const Allowed& allowed,
                     std::vector<std::size_t>& image, std::vector<Scalar>& supports,
                     const Execution& execution, std::size_t begin, std::size_t end,
                     std::size_t total) {
  const std::size_t rounds = options.rounds;
  for (std::size_t round = 0; round < rounds; ++round) {
    std::vector<Scalar> next_supports;
    const Execution phase = phase_of(execution, begin + (end - begin) * round / rounds,
                                     begin + (end - begin) * (round + 1) / rounds, total);
    auto next = refine_once(cost, image, nb, options.keep, allowed, phase, next_supports);
    if (!next) return next.status();
    const bool settled = *next == image;
    image = std::move(*next);
    supports = std::move(next_supports);
    if (settled) break;
  }
  return {};
}

// Step 5 and the scores, each from the final matching alone: the matches, best first.
template <class Scalar, class Index>
Result<Matches<Scalar, Index>> located_matches(
    const PairCost<Scalar, Index>& cost, const MapSet<Scalar, Index>& maps_a,
    const MapSet<Scalar, Index>& maps_b, const GeodesicFields<Scalar, Index>& fields_b,
    const Votes& votes, const std::vector<std::size_t>& image, const std::vector<Scalar>& supports,
    const ConsistentOptions& options, const Allowed& allowed, const Execution& execution) {
  const std::size_t na = image.size(), nb = maps_b.points.size();
  std::vector<Index> located(na);
  std::vector<Scalar> scores(na, Scalar(0));
  const Scalar radius = feature_spacing(fields_b);
  Status status = parallel_for(na, execution, [&](unsigned, std::size_t p) {
    const std::size_t r = image[p];
    if (r == npos) return;
    std::vector<std::pair<Scalar, std::size_t>> near;
    located[p] = options.neighbours == 0
                     ? maps_b.points[r]
                     : locate(cost, fields_b, image, p, options.neighbours, radius, near);
    scores[p] = support_margin(cost, image, p, nb, allowed, supports[p]);
  });
  if (!status) return status;
  Matches<Scalar, Index> matches({}, maps_a.mesh_id, maps_b.mesh_id);
  for (std::size_t p = 0; p < na; ++p) {
    const std::size_t r = image[p];
    if (r != npos)
      matches.push_back({maps_a.points[p], located[p], votes(p, r), Scalar(0), p, r, scores[p]});
  }
  std::sort(matches.begin(), matches.end(), [](const auto& x, const auto& y) {
    return x.score != y.score ? x.score > y.score : x.feature_a < y.feature_a;
  });
  set_match_distances(maps_a, maps_b, matches);
  return matches;
}

// The options, both map sets and their fields, as consistent correspondence needs them.
template <class Scalar, class Index>
Status check_consistent_inputs(const MapSet<Scalar, Index>& maps_a,
                               const GeodesicFields<Scalar, Index>& fields_a,
                               const MapSet<Scalar, Index>& maps_b,
                               const GeodesicFields<Scalar, Index>& fields_b,
                               const ConsistentOptions& options) {
  Status status = check_consistent_options(options);
  if (status) status = check_comparable(maps_a, maps_b, MapKind::bilateral);
  if (status) status = check_maps_and_fields(maps_a, fields_a, "A");
  if (status) status = check_maps_and_fields(maps_b, fields_b, "B");
  return status;
}

// Whether the consistent matching of these sets leaves bordered maps out
// (ConsistentOptions::skip_bordered): not when either set is mostly bordered.
template <class Scalar, class Index>
bool skips_bordered(const MapSet<Scalar, Index>& maps_a, const MapSet<Scalar, Index>& maps_b,
                    const ConsistentOptions& options) {
  return options.skip_bordered && !mostly_bordered(maps_a) && !mostly_bordered(maps_b);
}

// The votes consistent correspondence starts from (cast_votes, without the maps it leaves
// out). They do not depend on which features may be taken, so match()'s rival matchings
// reuse its candidate's.
template <class Scalar, class Index>
Result<Votes> consistent_votes(const MapSet<Scalar, Index>& maps_a,
                               const MapSet<Scalar, Index>& maps_b,
                               const ConsistentOptions& options, const Execution& execution) {
  return cast_votes(maps_a, maps_b, execution, skips_bordered(maps_a, maps_b, options));
}

// consistent_correspondence from its votes (consistent_votes of the same sets and options),
// with the features of B each feature of A may take and how well each fits by itself; on
// [1000, 4000) of its scale of 4000 (the votes, [0, 1000)).
template <class Scalar, class Index>
Result<Matches<Scalar, Index>> consistent_matching(
    const MapSet<Scalar, Index>& maps_a, const GeodesicFields<Scalar, Index>& fields_a,
    const MapSet<Scalar, Index>& maps_b, const GeodesicFields<Scalar, Index>& fields_b,
    const ConsistentOptions& options, const Allowed& allowed, const Votes& votes,
    const Execution& execution, const FeaturePrior& prior = {}) {
  Status status = check_consistent_inputs(maps_a, fields_a, maps_b, fields_b, options);
  if (!status) return status;
  const std::size_t na = maps_a.points.size(), nb = maps_b.points.size();
  if (votes.na != na || votes.nb != nb || votes.count.size() != na * nb) {
    return failure(Error::invalid_argument, "the votes are not those of the map sets' features");
  }
  if (!prior.fit.empty() && (prior.nb != nb || prior.fit.size() != na * nb)) {
    return failure(Error::invalid_argument, "the prior is not of the map sets' features");
  }
  constexpr std::size_t total = 4000;
  const auto candidates = vote_candidates(votes, options.candidates, allowed);
  PairCost<Scalar, Index> cost(maps_a, fields_a, maps_b, fields_b, options.alpha,
                               skips_bordered(maps_a, maps_b, options), prior);
  std::vector<std::size_t> top(na, npos);
  for (const auto& [p, r] : candidates) {
    if (top[p] == npos) top[p] = r;  // each feature's most voted comes first
  }
  cost.calibrate_dissimilarity(top);
  auto image = spectral_matching(cost, candidates, na, nb, options.discretise,
                                 phase_of(execution, 1000, 2000, total));
  if (!image) return image.status();
  cost.calibrate_geometry(*image);
  std::vector<Scalar> supports(na, Scalar(0));
  for (std::size_t p = 0; p < na; ++p) {
    if ((*image)[p] != npos) supports[p] = support(cost, *image, p, (*image)[p]);
  }
  status =
      refine_rounds(cost, nb, options, allowed, *image, supports, execution, 2000, 3000, total);
  if (!status) return status;
  return located_matches(cost, maps_a, maps_b, fields_b, votes, *image, supports, options, allowed,
                         phase_of(execution, 3000, total, total));
}

// consistent_correspondence, and the votes it started from.
template <class Scalar, class Index>
struct VotedMatches {
  Matches<Scalar, Index> matches;
  Votes votes;
};

template <class Scalar, class Index>
Result<VotedMatches<Scalar, Index>> voted_matching(
    const MapSet<Scalar, Index>& maps_a, const GeodesicFields<Scalar, Index>& fields_a,
    const MapSet<Scalar, Index>& maps_b, const GeodesicFields<Scalar, Index>& fields_b,
    const ConsistentOptions& options, const Execution& execution, const FeaturePrior& prior = {}) {
  Status status = check_consistent_inputs(maps_a, fields_a, maps_b, fields_b, options);
  if (!status) return status;
  auto votes = consistent_votes(maps_a, maps_b, options, phase_of(execution, 0, 1000, 4000));
  if (!votes) return votes.status();
  auto matches = consistent_matching(maps_a, fields_a, maps_b, fields_b, options, Allowed{}, *votes,
                                     execution, prior);
  if (!matches) return matches.status();
  return VotedMatches<Scalar, Index>{std::move(*matches), std::move(*votes)};
}

}  // namespace detail

template <class Scalar, class Index>
Result<Matches<Scalar, Index>> consistent_correspondence(
    const MapSet<Scalar, Index>& maps_a, const GeodesicFields<Scalar, Index>& fields_a,
    const MapSet<Scalar, Index>& maps_b, const GeodesicFields<Scalar, Index>& fields_b,
    const ConsistentOptions& options, const Execution& execution) {
  auto voted = detail::voted_matching(maps_a, fields_a, maps_b, fields_b, options, execution);
  if (!voted) return voted.status();
  return std::move(voted->matches);
}
