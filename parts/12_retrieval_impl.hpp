// --------------------------------------------------------------------------------------------
// 12. Retrieval, definitions
// --------------------------------------------------------------------------------------------
// parts/12_retrieval_impl.hpp; the declarations: parts/12_retrieval.hpp

template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> retrieval_signature(const Mesh<Scalar, Index>& mesh,
                                                  std::size_t points, const MapOptions& options,
                                                  const Execution& execution) {
  // Progress: the fields, then the maps, each half of the scale.
  auto fields = farthest_point_fields(mesh, points, SamplingOptions{},
                                      detail::phase_of(execution, 0, 1000, 2000));
  if (!fields) return fields.status();
  return bilateral_maps(mesh, *fields, options, nullptr,
                        detail::phase_of(execution, 1000, 2000, 2000));
}

namespace detail {

// The nearest-map distances between two signatures, from the matrix of L1 distances between
// their defined maps, each computed once: the row minima (each of f1's maps to its nearest in
// f2) summed in map order, and with `Columns` the column minima (each of f2's maps to its
// nearest in f1). At retrieval sizes (hundreds of maps) pruning seldom skips a map, so this
// beats two pruned nearest-map passes (380 x 380 maps: 0.86 ms against 1.16 ms), and the sums
// are the nearest-map search's to the last bit.
template <class Scalar>
struct NearestMaps {
  Scalar rows = 0;               // the sum of the row minima
  std::size_t row_count = 0;     // f1's defined maps
  std::size_t column_count = 0;  // f2's defined maps
  std::vector<Scalar> columns;   // with Columns: the column minima, in f2's map order
};

// A query map takes part in the partial ranking on its closed bins (MapSet::open_bins) only
// if they hold at least this share of its region's surface: less is mostly rim.
inline constexpr double least_closed_share = 0.25;

// A query map on its closed bins (MapSet::open_bins): the values there, renormalised to sum
// 1, and their indices. A part's map has lost surface in its open bins, which also leaves the
// rest too large by that share: compared renormalised on the rest, it meets its counterpart
// on the whole, whose own open bins are full.
template <class Scalar>
struct ClosedMap {
  std::vector<std::size_t> at;  // the values on closed bins
  std::vector<Scalar> value;    // x there / their sum
  Scalar share = 0;             // their sum: the share of the region's surface there
};

template <class Scalar>
void close_map(const Scalar* x, const std::uint8_t* open, std::size_t values, std::size_t per_bin,
               ClosedMap<Scalar>& out) {
  out.at.clear();
  out.value.clear();
  out.share = 0;
  for (std::size_t v = 0; v < values; ++v) {
    if (open[v / per_bin]) continue;
    out.at.push_back(v);
    out.value.push_back(x[v]);
    out.share += x[v];
  }
  if (out.share > 0) {
    for (Scalar& value : out.value) value /= out.share;
  }
}

// The L1 distance of a closed query map and y on the query's closed bins, y renormalised
// there too; 2, the largest, where y has nothing there.
template <class Scalar>
Scalar closed_distance(const ClosedMap<Scalar>& x, const Scalar* y) {
  Scalar y_share = 0;
  for (const std::size_t v : x.at) y_share += y[v];
  if (!(y_share > 0)) return Scalar(2);
  const Scalar scale = 1 / y_share;
  Scalar d = 0;
  for (std::size_t i = 0; i < x.at.size(); ++i) d += std::abs(x.value[i] - y[x.at[i]] * scale);
  return d;
}

// With `masked` (the partial ranking), f1's maps with open bins (MapSet::open_bins) are
// compared on their closed bins (closed_distance), and left out when those hold less than
// least_closed_share.
template <bool Columns, class Scalar, class Index>
NearestMaps<Scalar> nearest_maps(const MapSet<Scalar, Index>& f1, const MapSet<Scalar, Index>& f2,
                                 bool masked = false) {
  const std::size_t bins = f1.values_per_map();
  const std::size_t along = f1.recipe.layout.bins, per_bin = bins / along;
  masked = masked && f1.open_bins.size() == f1.map_count() * along;
  std::vector<const Scalar*> columns;
  for (std::size_t k = 0; k < f2.map_count(); ++k) {
    if (f2.states[k] == MapState::defined) columns.push_back(f2.map(k));
  }
  NearestMaps<Scalar> out;
  out.column_count = columns.size();
  if constexpr (Columns) out.columns.assign(columns.size(), infinity<Scalar>());
  ClosedMap<Scalar> closed;
  for (std::size_t k = 0; k < f1.map_count(); ++k) {
    if (f1.states[k] != MapState::defined) continue;
    const Scalar* x = f1.map(k);
    const std::uint8_t* open = masked ? f1.open_bins.data() + k * along : nullptr;
    if (open && std::find(open, open + along, 1) == open + along) open = nullptr;
    if (open) {
      close_map(x, open, bins, per_bin, closed);
      if (closed.share < static_cast<Scalar>(least_closed_share)) continue;
    }
    ++out.row_count;
    // One loop per distance: a test inside the plain one slowed it by a fifth.
    Scalar nearest = infinity<Scalar>();
    if (open) {
      for (std::size_t c = 0; c < columns.size(); ++c) {
        const Scalar d = closed_distance(closed, columns[c]);
        nearest = std::min(nearest, d);
        if constexpr (Columns) out.columns[c] = std::min(out.columns[c], d);
      }
    } else {
      for (std::size_t c = 0; c < columns.size(); ++c) {
        Scalar d = 0;
        for (std::size_t b = 0; b < bins; ++b) d += std::abs(x[b] - columns[c][b]);
        nearest = std::min(nearest, d);
        if constexpr (Columns) out.columns[c] = std::min(out.columns[c], d);
      }
    }
    out.rows += nearest;
  }
  return out;
}

// The partial ranking's nearest maps: the query's masked (nearest_maps), or all of them as
// they are when the mask leaves none (a query that is all rim).
template <bool Columns, class Scalar, class Index>
NearestMaps<Scalar> partial_nearest_maps(const MapSet<Scalar, Index>& query,
                                         const MapSet<Scalar, Index>& shape) {
  NearestMaps<Scalar> m = nearest_maps<Columns>(query, shape, true);
  return m.row_count > 0 ? m : nearest_maps<Columns>(query, shape);
}

// Eq. (5): both sums (+inf when a side has no defined map).
template <class Scalar, class Index>
Scalar eq5_distance(const MapSet<Scalar, Index>& f1, const MapSet<Scalar, Index>& f2) {
  const NearestMaps<Scalar> m = nearest_maps<true>(f1, f2);
  if (m.row_count == 0 || m.column_count == 0) return infinity<Scalar>();
  Scalar cols = 0;
  for (const Scalar d : m.columns) cols += d;
  return m.rows + cols;
}

// Its directed half as a mean over the query's maps (partial_distance).
template <class Scalar, class Index>
Scalar directed_distance(const MapSet<Scalar, Index>& query, const MapSet<Scalar, Index>& shape) {
  const NearestMaps<Scalar> m = partial_nearest_maps<false>(query, shape);
  if (m.row_count == 0 || m.column_count == 0) return infinity<Scalar>();
  return m.rows / static_cast<Scalar>(m.row_count);
}

// The partial ranking's score: the directed distance, plus a quarter of the mean distance from
// the better half of the shape's maps to their nearest in the query. The directed half alone
// never asks whether the shape has what the query has; all of the reverse half counts the maps
// of the part the query lacks (eq. (5)'s fault); its better half is about the part the query
// has. 20-point queries against 30-point members, top-3 (docs/evaluation.md): watertight10 with
// holes 0.675 -> 0.790, cut by 40% 0.855 -> 0.875, complete 0.985 -> 0.990; TOSCA cut 0.947 ->
// 0.974, with holes and complete unchanged (0.934, 1.000). Weights 0.5 and 1 did worse; shares
// 0.3 and 0.6 of the shape's maps came within 2 points of the half.
inline constexpr double partial_reverse_weight = 0.25, partial_reverse_share = 0.5;

template <class Scalar, class Index>
std::pair<Scalar, Scalar> partial_distance_and_score(const MapSet<Scalar, Index>& query,
                                                     const MapSet<Scalar, Index>& shape) {
  NearestMaps<Scalar> m = partial_nearest_maps<true>(query, shape);
  if (m.row_count == 0 || m.column_count == 0) return {infinity<Scalar>(), infinity<Scalar>()};
  const Scalar directed = m.rows / static_cast<Scalar>(m.row_count);
  const std::size_t kept = std::max<std::size_t>(
      1, static_cast<std::size_t>(partial_reverse_share * static_cast<double>(m.columns.size())));
  std::nth_element(m.columns.begin(), m.columns.begin() + static_cast<std::ptrdiff_t>(kept - 1),
                   m.columns.end());
  std::sort(m.columns.begin(), m.columns.begin() + static_cast<std::ptrdiff_t>(kept));
  Scalar covered = 0;
  for (std::size_t i = 0; i < kept; ++i) covered += m.columns[i];
  const Scalar weight = static_cast<Scalar>(partial_reverse_weight);
  return {directed, directed + weight * covered / static_cast<Scalar>(kept)};
}

}  // namespace detail

template <class Scalar, class Index>
Result<Scalar> set_distance(const MapSet<Scalar, Index>& f1, const MapSet<Scalar, Index>& f2) {
  Status status = detail::check_map_set(f1, "the first signature");
  if (status) status = detail::check_map_set(f2, "the second signature");
  if (status) status = detail::same_recipe(f1.recipe, f2.recipe, "the signatures");
  if (!status) return status;
  return detail::eq5_distance(f1, f2);
}

template <class Scalar, class Index>
Result<Scalar> partial_distance(const MapSet<Scalar, Index>& query,
                                const MapSet<Scalar, Index>& shape) {
  Status status = detail::check_map_set(query, "the query");
  if (status) status = detail::check_map_set(shape, "the shape");
  if (status) status = detail::same_recipe(query.recipe, shape.recipe, "the query and the shape");
  if (!status) return status;
  return detail::directed_distance(query, shape);
}

template <class Scalar>
Scalar neighbourhood_radius(std::vector<Scalar> distances, std::size_t k) {
  distances.erase(std::remove_if(distances.begin(), distances.end(),
                                 [](Scalar d) { return !std::isfinite(d); }),
                  distances.end());
  if (distances.empty() || k == 0) return detail::infinity<Scalar>();
  const std::size_t m = std::min(k, distances.size());
  std::partial_sort(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(m),
                    distances.end());
  Scalar sum = 0;
  for (std::size_t i = 0; i < m; ++i) sum += distances[i];
  return sum / static_cast<Scalar>(m);
}

template <class Scalar>
Scalar ranking_score(Scalar d, Scalar r_query, Scalar r_shape, Ranking ranking) {
  const bool usable =
      r_query > 0 && r_shape > 0 && std::isfinite(r_query) && std::isfinite(r_shape);
  if (ranking == Ranking::set_distance || ranking == Ranking::partial || !usable ||
      !std::isfinite(d))
    return d;
  if (ranking == Ranking::local_scaling) return d / std::sqrt(r_query * r_shape);
  return d - (r_query + r_shape) / 2;
}

namespace detail {

inline Status check_ranking(const RankingOptions& options) {
  if (options.neighbours == 0 || options.neighbours > 1024) {
    return failure(Error::invalid_argument, "neighbours must be between 1 and 1024, got ",
                   options.neighbours);
  }
  return {};
}

// A collection's recipe and ranking are ones the library can make and rank: a collection
// with others holds nothing (add, rank and save_collection say why).
inline Status check_collection(const SignatureRecipe& recipe, const RankingOptions& ranking) {
  const unsigned region = static_cast<unsigned>(recipe.maps.region),
                 graph = static_cast<unsigned>(recipe.graph),
                 method = static_cast<unsigned>(ranking.ranking);
  if (region > 1 || graph > 2 || method > 3 || recipe.strip_depth < 2 || recipe.strip_depth > 8) {
    return failure(Error::invalid_argument,
                   "the collection's recipe or ranking is invalid: region ", region, ", graph ",
                   graph, ", strip depth ", recipe.strip_depth, ", ranking ", method);
  }
  if (recipe.points < 2 || recipe.query_points == 1) {
    return failure(Error::invalid_argument, "the collection's recipe has ",
                   recipe.points < 2 ? recipe.points : recipe.query_points,
                   recipe.points < 2 ? " points" : " query points", "; signatures need at least 2");
  }
  Status status = check_map_options(recipe.maps);
  if (status) status = check_ranking(ranking);
  return status;
}

// The shortlist's summary of a signature: its maps among its first `summary_points` points.
// For farthest-point samples that is the signature of a coarser sampling (the greedy order
// makes every prefix a farthest-point sampling), and eq. (5) between two summaries costs
// 30 x 30 map distances instead of 380 x 380. It bounds nothing, hence "shortlist".
inline constexpr std::size_t summary_points = 6;

template <class Scalar, class Index>
MapSet<Scalar, Index> signature_summary(const MapSet<Scalar, Index>& set) {
  MapSet<Scalar, Index> summary;
  summary.mesh_id = set.mesh_id;
  summary.recipe = set.recipe;
  const std::size_t m = std::min(summary_points, set.points.size());
  summary.points.assign(set.points.begin(), set.points.begin() + static_cast<std::ptrdiff_t>(m));
  auto take = [&](std::size_t k) {
    summary.states.push_back(set.states[k]);
    summary.values.insert(summary.values.end(), set.map(k), set.map(k) + set.values_per_map());
  };
  for (std::size_t i = 0; i < m; ++i) {
    if (!set.pairwise()) take(i);
    for (std::size_t j = 0; set.pairwise() && j < m; ++j) {
      if (j != i) take(set.pair_index(i, j));
    }
  }
  return summary;
}

// The shortlist's first stage, among many members: a vector of fixed length per signature, so
// that a scan over 10^5 members takes milliseconds where their summaries would take seconds.
// Each defined map gives the positions (in [0, 1] along its values: for the paper's layout,
// along the path from p) of the 1/6, ..., 5/6 quantiles of its area; the vector holds, per
// quantile, the histogram of those positions over the maps, at 16 positions with linear
// interpolation. L1 between two vectors compares how the two shapes' maps are distributed.
// Alone it finds fewer of a shape's 10 nearest than the summaries (within the 20 nearest by
// it: 0.85 against 0.83 on watertight10, 0.80 against 0.95 on TOSCA), so it only narrows the
// members to prefilter_factor times the shortlist, among which the summaries choose.
inline constexpr std::size_t vector_quantiles = 5, vector_positions = 16;
inline constexpr std::size_t vector_length = vector_quantiles * vector_positions;
inline constexpr std::size_t prefilter_factor = 8;

template <class Scalar, class Index>
void append_summary_vector(const MapSet<Scalar, Index>& set, std::vector<Scalar>& out) {
  const std::size_t at = out.size(), size = set.values_per_map();
  out.resize(at + vector_length, Scalar(0));
  Scalar* histogram = out.data() + at;
  std::size_t maps = 0;
  for (std::size_t k = 0; k < set.map_count(); ++k) {
    if (set.states[k] != MapState::defined) continue;
    const Scalar* x = set.map(k);
    Scalar total = 0;
    for (std::size_t b = 0; b < size; ++b) total += x[b];
    if (!(total > 0)) continue;
    ++maps;
    Scalar before = 0;  // the area of the values before b
    std::size_t b = 0;
    for (std::size_t q = 0; q < vector_quantiles; ++q) {
      const Scalar wanted = total * Scalar(q + 1) / Scalar(vector_quantiles + 1);
      for (; b + 1 < size && before + x[b] < wanted; ++b) before += x[b];
      const Scalar inside = x[b] > 0 ? std::min(Scalar(1), (wanted - before) / x[b]) : Scalar(0.5);
      const Scalar position = (Scalar(b) + inside) / Scalar(size);  // in [0, 1]
      const Scalar t = std::max(Scalar(0), position * Scalar(vector_positions) - Scalar(0.5));
      const std::size_t low = std::min(static_cast<std::size_t>(t), vector_positions - 1);
      const Scalar high_share = low + 1 < vector_positions ? t - Scalar(low) : Scalar(0);
      histogram[q * vector_positions + low] += 1 - high_share;
      if (high_share > 0) histogram[q * vector_positions + low + 1] += high_share;
    }
  }
  for (std::size_t i = 0; maps > 0 && i < vector_length; ++i) histogram[i] /= Scalar(maps);
}

// measure(member) for each listed member, in parallel, `chunk` members per work item.
template <class T, class Measure>
Result<std::vector<T>> measure_listed(const std::vector<std::size_t>& listed, std::size_t chunk,
                                      const Execution& execution, Measure&& measure) {
  std::vector<T> out(listed.size());
  Status status =
      parallel_for((listed.size() + chunk - 1) / chunk, execution, [&](unsigned, std::size_t c) {
        for (std::size_t i = c * chunk; i < std::min(listed.size(), (c + 1) * chunk); ++i)
          out[i] = measure(listed[i]);
      });
  if (!status) return status;
  return out;
}

// The `keep` of the listed members with the smallest keys (ties: lower index), in index order.
template <class Scalar, class Key>
Result<std::vector<std::size_t>> nearest_listed(const std::vector<std::size_t>& listed,
                                                std::size_t keep, const Execution& execution,
                                                Key&& key) {
  const Execution quiet = detail::quiet(execution);  // one progress report per call: the distances'
  // 256 members per work item: a key can take 0.1 us.
  auto keys = measure_listed<Scalar>(listed, 256, quiet, key);
  if (!keys) return keys.status();
  std::vector<std::pair<Scalar, std::size_t>> keyed(listed.size());
  for (std::size_t i = 0; i < listed.size(); ++i) keyed[i] = {(*keys)[i], listed[i]};
  if (keyed.size() > keep) {
    std::nth_element(keyed.begin(), keyed.begin() + static_cast<std::ptrdiff_t>(keep), keyed.end());
    keyed.resize(keep);
  }
  std::vector<std::size_t> out;
  out.reserve(keyed.size());
  for (const auto& entry : keyed) out.push_back(entry.second);
  std::sort(out.begin(), out.end());
  return out;
}

// The map recipe of a collection's signatures.
inline MapRecipe map_recipe(const SignatureRecipe& recipe) {
  MapRecipe out;
  out.layout = recipe.maps;
  out.graph = recipe.graph;
  out.strip_depth = recipe.graph == Graph::strips ? recipe.strip_depth : 0;
  return out;
}

// A signature may join a collection: whole, bilateral, with the recipe's points and maps.
template <class Scalar, class Index>
Status check_member(const SignatureRecipe& recipe, const MapSet<Scalar, Index>& signature,
                    const std::string& what) {
  Status status = check_map_set(signature, what.c_str());
  if (status)
    status = same_recipe(signature.recipe, map_recipe(recipe), what + " and the collection");
  if (!status) return status;
  if (signature.points.size() != recipe.points) {
    return failure(Error::invalid_argument, what, " has ", signature.points.size(),
                   " points; the collection's recipe has ", recipe.points);
  }
  return {};
}

// Keeps the k smallest of a sorted list after offering it d.
template <class Scalar>
void offer_nearest(std::vector<Scalar>& nearest, Scalar d, std::size_t k) {
  if (!std::isfinite(d) || (nearest.size() == k && !(d < nearest.back()))) return;
  nearest.insert(std::upper_bound(nearest.begin(), nearest.end(), d), d);
  if (nearest.size() > k) nearest.pop_back();
}

}  // namespace detail

template <class Scalar, class Index>
SignatureRecipe signature_recipe(const MapSet<Scalar, Index>& set) {
  SignatureRecipe out;
  out.points = set.points.size();
  out.maps = set.recipe.layout;
  out.graph = set.recipe.graph;
  if (set.recipe.graph == Graph::strips) out.strip_depth = set.recipe.strip_depth;
  return out;
}

template <class Scalar, class Index>
Collection<Scalar, Index>::Collection(const SignatureRecipe& recipe, const RankingOptions& ranking)
    : recipe_(recipe), ranking_(ranking) {}

template <class Scalar, class Index>
Scalar Collection<Scalar, Index>::radius(std::size_t i) const {
  return neighbourhood_radius(nearest_[i], ranking_.neighbours);
}

// Every member before `until` but `exclude`, or the shortlist of them: among many, first the
// prefilter_factor x shortlist nearest by summary vector, then the shortlist nearest among those
// by summary.
template <class Scalar, class Index>
Result<std::vector<std::size_t>> Collection<Scalar, Index>::candidates(
    const MapSet<Scalar, Index>& summary, const Scalar* vector, std::size_t exclude,
    std::size_t until, const Execution& execution) const {
  std::vector<std::size_t> listed;
  listed.reserve(until);
  for (std::size_t i = 0; i < until; ++i) {
    if (i != exclude) listed.push_back(i);
  }
  const std::size_t shortlist = ranking_.shortlist;
  if (shortlist == 0 || listed.size() <= shortlist) return listed;
  if (listed.size() > detail::prefilter_factor * shortlist) {
    auto near = detail::nearest_listed<Scalar>(
        listed, detail::prefilter_factor * shortlist, execution, [&](std::size_t i) {
          const Scalar* other = vectors_.data() + i * detail::vector_length;
          Scalar d = 0;
          for (std::size_t b = 0; b < detail::vector_length; ++b)
            d += std::abs(vector[b] - other[b]);
          return d;
        });
    if (!near) return near.status();
    listed = std::move(*near);
  }
  return detail::nearest_listed<Scalar>(listed, shortlist, execution, [&](std::size_t i) {
    return detail::eq5_distance(summary, summaries_[i]);
  });
}

template <class Scalar, class Index>
Status Collection<Scalar, Index>::insert(MapSet<Scalar, Index> signature, std::string name) {
  Status status = detail::check_collection(recipe_, ranking_);
  if (status) status = detail::check_member(recipe_, signature, "signature '" + name + "'");
  if (!status) return status;
  summaries_.push_back(detail::signature_summary(signature));
  detail::append_summary_vector(signature, vectors_);
  signatures_.push_back(std::move(signature));
  names_.push_back(std::move(name));
  nearest_.emplace_back();
  return {};
}

template <class Scalar, class Index>
Result<std::vector<MemberDistance<Scalar>>> Collection<Scalar, Index>::distances(
    std::size_t first, std::size_t last, const Execution& execution) const {
  if (first > last || last > size()) {
    return detail::failure(Error::invalid_argument, "members ", first, " to ", last,
                           " are not a block of a collection of ", size());
  }
  std::vector<MemberDistance<Scalar>> out;
  // Eq. (5) and the partial distance rank without radii: their members need no distances.
  if (ranking_.ranking == Ranking::set_distance || ranking_.ranking == Ranking::partial) return out;
  // Progress: each member's distances one step of the scale.
  const std::size_t total = 1000 * (last - first);
  for (std::size_t added = first; added < last; ++added) {
    const std::size_t step = 1000 * (added - first);
    auto listed = candidates(summaries_[added], vectors_.data() + added * detail::vector_length,
                             npos, added, detail::quiet(execution));
    if (!listed) return listed.status();
    const Execution phase = detail::phase_of(execution, step, step + 1000, total);
    auto found = detail::measure_listed<Scalar>(*listed, 1, phase, [&](std::size_t i) {
      return detail::eq5_distance(signatures_[added], signatures_[i]);
    });
    if (!found) return found.status();
    for (std::size_t i = 0; i < listed->size(); ++i)
      out.push_back({added, (*listed)[i], (*found)[i]});
  }
  return out;
}

template <class Scalar, class Index>
Status Collection<Scalar, Index>::offer(const std::vector<MemberDistance<Scalar>>& distances) {
  for (std::size_t k = 0; k < distances.size(); ++k) {
    const MemberDistance<Scalar>& d = distances[k];
    if (d.added >= size() || d.member >= size() || d.added == d.member || std::isnan(d.distance) ||
        d.distance < 0) {
      return detail::failure(Error::invalid_argument, "distance ", k, " (members ", d.added,
                             " and ", d.member, ", ", d.distance,
                             ") is not one of a collection of ", size(),
                             ": two members, a distance >= 0; nothing was offered");
    }
  }
  for (const MemberDistance<Scalar>& d : distances) {
    detail::offer_nearest(nearest_[d.member], d.distance, ranking_.neighbours);
    detail::offer_nearest(nearest_[d.added], d.distance, ranking_.neighbours);
  }
  return {};
}

template <class Scalar, class Index>
Status Collection<Scalar, Index>::add(MapSet<Scalar, Index> signature, std::string name,
                                      const Execution& execution) {
  Status status = insert(std::move(signature), std::move(name));
  if (!status) return status;
  auto found = distances(size() - 1, size(), execution);
  if (!found) {  // a cancel: the collection as it was
    summaries_.pop_back();
    vectors_.resize(vectors_.size() - detail::vector_length);
    signatures_.pop_back();
    names_.pop_back();
    nearest_.pop_back();
    return found.status();
  }
  return offer(*found);
}

template <class Scalar, class Index>
Result<std::vector<Ranked<Scalar>>> Collection<Scalar, Index>::rank(
    const MapSet<Scalar, Index>& query, std::size_t exclude, const Execution& execution) const {
  Status status = detail::check_collection(recipe_, ranking_);
  if (status) status = detail::check_map_set(query, "the query");
  if (status) {
    status = detail::same_recipe(query.recipe, detail::map_recipe(recipe_),
                                 "the query and the collection's signatures");
  }
  if (!status) return status;
  std::vector<Scalar> vector;
  detail::append_summary_vector(query, vector);
  auto shortlisted =
      candidates(detail::signature_summary(query), vector.data(), exclude, size(), execution);
  if (!shortlisted) return shortlisted.status();
  const std::vector<std::size_t>& listed = *shortlisted;
  // Each listed shape's distance to the query, and the partial ranking's own score.
  const bool partial = ranking_.ranking == Ranking::partial;
  auto measured =
      detail::measure_listed<std::pair<Scalar, Scalar>>(listed, 1, execution, [&](std::size_t i) {
        if (partial) return detail::partial_distance_and_score(query, signatures_[i]);
        const Scalar d = detail::eq5_distance(query, signatures_[i]);
        return std::pair<Scalar, Scalar>(d, d);
      });
  if (!measured) return measured.status();
  std::vector<Scalar> distances(listed.size());
  for (std::size_t i = 0; i < listed.size(); ++i) distances[i] = (*measured)[i].first;
  const Scalar r_query = neighbourhood_radius(distances, ranking_.neighbours);
  std::vector<Ranked<Scalar>> ranked(listed.size());
  for (std::size_t i = 0; i < listed.size(); ++i) {
    const auto [d, partial_score] = (*measured)[i];
    const Scalar score =
        partial ? partial_score : ranking_score(d, r_query, radius(listed[i]), ranking_.ranking);
    ranked[i] = {listed[i], score, d};
  }
  std::sort(ranked.begin(), ranked.end(), [](const Ranked<Scalar>& x, const Ranked<Scalar>& y) {
    return x.score != y.score ? x.score < y.score : x.shape < y.shape;
  });
  return ranked;
}

template <class Scalar, class Index>
Result<std::vector<Ranked<Scalar>>> rank_collection(
    const MapSet<Scalar, Index>& query, const std::vector<MapSet<Scalar, Index>>& collection,
    const RankingOptions& ranking, const Execution& execution) {
  Status status = detail::check_ranking(ranking);
  if (status) status = detail::check_map_set(query, "the query");
  if (!status) return status;
  // The members' recipe (the first one's; the others must agree), which the query must share.
  const SignatureRecipe recipe = signature_recipe(collection.empty() ? query : collection.front());
  Collection<Scalar, Index> held(recipe, ranking);
  // Progress: each addition one step of the scale, the ranking the last.
  const std::size_t total = 1000 * (collection.size() + 1);
  for (std::size_t c = 0; c < collection.size(); ++c) {
    status = held.add(collection[c], std::to_string(c),
                      detail::phase_of(execution, 1000 * c, 1000 * (c + 1), total));
    if (!status) return status;
  }
  return held.rank(query, npos, detail::phase_of(execution, total - 1000, total, total));
}
