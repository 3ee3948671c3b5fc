// --------------------------------------------------------------------------------------------
// 10. Matching, definitions
// --------------------------------------------------------------------------------------------
// parts/10_matching_impl.hpp; the declarations: parts/10_matching.hpp

namespace detail {

// Two sets compare only when their recipes agree; `what` names them ("the map sets").
inline Status same_recipe(const MapRecipe& a, const MapRecipe& b, const std::string& what) {
  const std::string difference = recipe_difference(a, b);
  if (difference.empty()) return {};
  return failure(Error::invalid_argument, what, " were made differently: ", difference);
}

// A map set is whole: a recipe the library can make, one state per map (n(n-1) bilateral
// maps or n single-point ones), values_per_map() values each, finite and >= 0 (a caller may
// fill a set; the nearest-map search sorts by these values and must not see a NaN).
template <class Scalar, class Index>
Status check_map_set(const MapSet<Scalar, Index>& set, const char* what) {
  const MapRecipe& r = set.recipe;
  if (r.kind != MapKind::bilateral && r.kind != MapKind::single_point) {
    return failure(Error::invalid_argument, what, " have an unknown kind ",
                   static_cast<unsigned>(r.kind));
  }
  Status status = check_map_options(r.layout);
  if (!status) return failure(Error::invalid_argument, what, ": ", status.message());
  const std::size_t n = set.points.size();
  const std::size_t maps = set.pairwise() ? (n < 2 ? 0 : n * (n - 1)) : n;
  std::size_t values = 0;
  if (set.states.size() != maps || !multiply(maps, set.values_per_map(), values) ||
      set.values.size() != values) {
    return failure(Error::invalid_argument, what, " are not whole: ", n, " points need ", maps,
                   " maps of ", set.values_per_map(), " values; they have ", set.states.size(),
                   " states and ", set.values.size(), " values");
  }
  if (!set.bordered.empty() && set.bordered.size() != maps) {
    return failure(Error::invalid_argument, what, " have ", set.bordered.size(),
                   " entries of bordered for ", maps, " maps; none or one each");
  }
  if (!set.open_bins.empty() && set.open_bins.size() != maps * r.layout.bins) {
    return failure(Error::invalid_argument, what, " have ", set.open_bins.size(),
                   " entries of open_bins for ", maps, " maps of ", r.layout.bins,
                   " bins; none or one per bin");
  }
  for (std::size_t k = 0; k < maps; ++k) {
    if (static_cast<unsigned>(set.states[k]) > static_cast<unsigned>(MapState::empty_region)) {
      return failure(Error::invalid_argument, what, ": map ", k, " has state ",
                     static_cast<unsigned>(set.states[k]), ", which is none of the four");
    }
  }
  for (std::size_t i = 0; i < values; ++i) {
    if (!(set.values[i] >= 0) || !std::isfinite(set.values[i])) {
      return failure(Error::invalid_argument, what, ": value ", i % set.values_per_map(),
                     " of map ", i / set.values_per_map(), " is ", set.values[i],
                     " (values are finite and >= 0)");
    }
  }
  return {};
}

// Two sets for matching: whole, of the kind the method needs, made the same way.
template <class Scalar, class Index>
Status check_comparable(const MapSet<Scalar, Index>& a, const MapSet<Scalar, Index>& b,
                        MapKind kind) {
  Status status = check_map_set(a, "the maps of A");
  if (status) status = check_map_set(b, "the maps of B");
  if (!status) return status;
  if (a.recipe.kind != kind || b.recipe.kind != kind) {
    return failure(Error::invalid_argument, kind == MapKind::bilateral
                                                ? "voting needs bilateral (pairwise) map sets"
                                                : "nearest matching needs single-point map sets");
  }
  return same_recipe(a.recipe, b.recipe, "the map sets");
}

}  // namespace detail

// The key is the mass of the first half of the bins: |key(x) - key(y)| <= |x - y|_1.
template <class Scalar>
Scalar NearestMap<Scalar>::key_of(const Scalar* descriptor) const {
  Scalar key = 0;
  for (std::size_t k = 0; k < bins_ / 2; ++k) key += descriptor[k];
  return key;
}

// The sums of 8 consecutive runs of bins: the sum of their gaps is <= |x - y|_1.
template <class Scalar>
std::array<Scalar, NearestMap<Scalar>::blocks> NearestMap<Scalar>::block_sums(
    const Scalar* descriptor) const {
  std::array<Scalar, blocks> sums{};
  for (std::size_t k = 0; k < bins_; ++k) sums[k * blocks / bins_] += descriptor[k];
  return sums;
}

// The sums of bins 2k and 2k + 1 (the last alone when the count is odd): the sum of their
// gaps is <= |x - y|_1, and closer to it than the block sums' (runs of 2 instead of bins / 8).
template <class Scalar>
std::vector<Scalar> NearestMap<Scalar>::pair_sums(const Scalar* descriptor) const {
  std::vector<Scalar> sums(pairs_, Scalar(0));
  for (std::size_t k = 0; k < bins_; ++k) sums[k / 2] += descriptor[k];
  return sums;
}

template <class Scalar>
template <class Index>
NearestMap<Scalar>::NearestMap(const MapSet<Scalar, Index>& set)
    : bins_(set.values_per_map()), pairs_((set.values_per_map() + 1) / 2) {
  // The defined maps whose values are all there and finite: the functions that build an index
  // check their sets first, and one built from a caller's set by hand leaves the rest out.
  auto usable = [&](std::size_t k) {
    if (set.states[k] != MapState::defined || (k + 1) * bins_ > set.values.size()) return false;
    return std::all_of(set.map(k), set.map(k) + bins_, [](Scalar x) { return std::isfinite(x); });
  };
  std::vector<std::pair<Scalar, std::size_t>> keyed;
  for (std::size_t k = 0; k < set.map_count(); ++k) {
    if (usable(k)) keyed.push_back({key_of(set.map(k)), k});
  }
  std::sort(keyed.begin(), keyed.end());
  values_.resize(keyed.size() * bins_);
  row_of_id_.assign(set.map_count(), npos);
  for (std::size_t r = 0; r < keyed.size(); ++r) {
    keys_.push_back(keyed[r].first);
    ids_.push_back(keyed[r].second);
    row_of_id_[keyed[r].second] = r;
    Scalar mass = 0;
    for (std::size_t k = 0; k < bins_; ++k) mass += std::abs(set.map(keyed[r].second)[k]);
    largest_mass_ = std::max(largest_mass_, mass);
    block_sums_.push_back(block_sums(set.map(keyed[r].second)));
    const std::vector<Scalar> sums = pair_sums(set.map(keyed[r].second));
    pair_sums_.insert(pair_sums_.end(), sums.begin(), sums.end());
    std::copy(set.map(keyed[r].second), set.map(keyed[r].second) + bins_,
              values_.begin() + static_cast<std::ptrdiff_t>(r * bins_));
  }
}

template <class Scalar>
std::pair<std::size_t, Scalar> NearestMap<Scalar>::nearest(const Scalar* query,
                                                           std::size_t hint) const {
  std::size_t best_id = npos;
  Scalar best = detail::infinity<Scalar>();
  if (ids_.empty()) return {best_id, best};
  // Rounding can make the computed key gap exceed the computed L1 distance by a few ulps of
  // the descriptors' mass (1 for maps; more for the dense step's distance vectors): stop only
  // past that slack, so pruning never drops the brute-force answer.
  Scalar query_mass = 0;
  for (std::size_t k = 0; k < bins_; ++k) query_mass += std::abs(query[k]);
  const Scalar slack = Scalar(64) * static_cast<Scalar>(bins_) *
                       std::numeric_limits<Scalar>::epsilon() *
                       std::max({Scalar(1), query_mass, largest_mass_});
  const Scalar key = key_of(query);
  auto distance_below = [&](std::size_t r, Scalar limit) {
    const Scalar* x = values_.data() + r * bins_;
    Scalar sum = 0;
    std::size_t k = 0;
    for (; k + 4 <= bins_; k += 4) {
      sum += std::abs(query[k] - x[k]);
      sum += std::abs(query[k + 1] - x[k + 1]);
      sum += std::abs(query[k + 2] - x[k + 2]);
      sum += std::abs(query[k + 3] - x[k + 3]);
      if (sum > limit) return sum;  // partial sums only grow: it cannot win
    }
    for (; k < bins_; ++k) sum += std::abs(query[k] - x[k]);
    return sum;
  };
  const auto query_blocks = block_sums(query);
  const std::vector<Scalar> query_pairs = pair_sums(query);
  auto consider = [&](std::size_t r) {
    Scalar bound = 0;
    for (std::size_t b = 0; b < blocks; ++b) bound += std::abs(query_blocks[b] - block_sums_[r][b]);
    if (bound > best + slack) return;
    const Scalar* sums = pair_sums_.data() + r * pairs_;
    bound = 0;
    for (std::size_t b = 0; b < pairs_; ++b) bound += std::abs(query_pairs[b] - sums[b]);
    if (bound > best + slack) return;
    const Scalar d = distance_below(r, best);
    if (d < best || (d == best && ids_[r] < best_id)) {
      best = d;
      best_id = ids_[r];
    }
  };
  if (hint < row_of_id_.size() && row_of_id_[hint] != npos) {
    best = distance_below(row_of_id_[hint], detail::infinity<Scalar>());
    best_id = hint;
  }
  // Walk outwards from the query's key, nearest key first, until both sides are out of reach.
  std::size_t right =
      static_cast<std::size_t>(std::lower_bound(keys_.begin(), keys_.end(), key) - keys_.begin());
  std::size_t left = right;  // candidates [left-1] and [right]
  for (;;) {
    const bool has_left = left > 0 && key - keys_[left - 1] <= best + slack;
    const bool has_right = right < keys_.size() && keys_[right] - key <= best + slack;
    if (!has_left && !has_right) break;
    if (has_left && (!has_right || key - keys_[left - 1] <= keys_[right] - key)) {
      consider(--left);
    } else {
      consider(right++);
    }
  }
  return {best_id, best};
}

namespace detail {

// Voting's first half (paper Section 4.1): each defined map (p, q) of A finds its nearest map
// (r, s) of B and votes once for p -> r and once for q -> s.
struct Votes {
  std::size_t na = 0, nb = 0;
  std::vector<std::size_t> count;  // na x nb: votes for feature i of A -> feature r of B
  std::size_t operator()(std::size_t i, std::size_t r) const { return count[i * nb + r]; }
};

// With `skip_bordered`, A's maps that may reach its boundary (MapSet::bordered) do not vote.
template <class Scalar, class Index>
Result<Votes> cast_votes(const MapSet<Scalar, Index>& a, const MapSet<Scalar, Index>& b,
                         const Execution& execution, bool skip_bordered = false) {
  const NearestMap<Scalar> index(b);
  Votes votes;
  votes.na = a.points.size();
  votes.nb = b.points.size();
  std::vector<std::size_t> nearest(a.map_count(), npos);
  // The nearest-map search is the hot loop; rows of A are independent.
  const std::size_t row = votes.na - 1;
  Status status = parallel_for(votes.na, execution, [&](unsigned, std::size_t i) {
    for (std::size_t k = i * row; k < (i + 1) * row; ++k) {
      if (a.states[k] != MapState::defined || (skip_bordered && a.bordered[k])) continue;
      nearest[k] = index.nearest(a.map(k)).first;
    }
  });
  if (!status) return status;
  votes.count.assign(votes.na * votes.nb, 0);
  for (std::size_t k = 0; k < nearest.size(); ++k) {
    if (nearest[k] == npos) continue;
    const auto [p, q] = a.pair_of(k);
    const auto [r, s] = b.pair_of(nearest[k]);
    ++votes.count[p * votes.nb + r];
    ++votes.count[q * votes.nb + s];
  }
  return votes;
}

// The L1 distance of map ka of A and map kb of B (2, the largest, where either is undefined).
template <class Scalar, class Index>
Scalar map_distance(const MapSet<Scalar, Index>& a, std::size_t ka, const MapSet<Scalar, Index>& b,
                    std::size_t kb) {
  if (a.states[ka] != MapState::defined || b.states[kb] != MapState::defined) return Scalar(2);
  const Scalar* x = a.map(ka);
  const Scalar* y = b.map(kb);
  Scalar sum = 0;
  for (std::size_t k = 0; k < a.values_per_map(); ++k) sum += std::abs(x[k] - y[k]);
  return sum;
}

// Eq. (3)'s delta between the matches p -> r and q -> t of A's features to B's: the distance
// of the maps of each direction, averaged.
template <class Scalar, class Index>
Scalar pair_dissimilarity(const MapSet<Scalar, Index>& a, const MapSet<Scalar, Index>& b,
                          std::size_t p, std::size_t q, std::size_t r, std::size_t t) {
  return (map_distance(a, a.pair_index(p, q), b, b.pair_index(r, t)) +
          map_distance(a, a.pair_index(q, p), b, b.pair_index(t, r))) /
         Scalar(2);
}

// Each match's distance (Match::distance, bilateral maps): the mean delta to the other
// matches of the list whose maps with it are defined on A (0 when there are none): a match on
// another piece of A has no map to agree or disagree with.
template <class Scalar, class Index>
void set_match_distances(const MapSet<Scalar, Index>& a, const MapSet<Scalar, Index>& b,
                         std::vector<Match<Scalar, Index>>& matches) {
  for (auto& m : matches) {
    Scalar sum = 0;
    std::size_t count = 0;
    for (const auto& other : matches) {
      if (other.feature_a == m.feature_a || other.feature_b == m.feature_b) continue;
      if (a.states[a.pair_index(m.feature_a, other.feature_a)] != MapState::defined &&
          a.states[a.pair_index(other.feature_a, m.feature_a)] != MapState::defined)
        continue;
      sum += pair_dissimilarity(a, b, m.feature_a, other.feature_a, m.feature_b, other.feature_b);
      ++count;
    }
    m.distance = count ? sum / static_cast<Scalar>(count) : Scalar(0);
  }
}

}  // namespace detail

template <class Scalar, class Index>
Result<Matches<Scalar, Index>> vote_correspondence(const MapSet<Scalar, Index>& a,
                                                   const MapSet<Scalar, Index>& b,
                                                   const Execution& execution) {
  Status status = detail::check_comparable(a, b, MapKind::bilateral);
  if (!status) return status;
  auto cast = detail::cast_votes(a, b, execution);
  if (!cast) return cast.status();
  const detail::Votes& votes = *cast;
  const std::size_t na = votes.na, nb = votes.nb;
  // Each A feature's best B feature (ties: lower B index) ...
  std::vector<std::size_t> choice(na, nb);
  for (std::size_t i = 0; i < na; ++i) {
    std::size_t best = 0;
    for (std::size_t r = 0; r < nb; ++r) {
      if (votes(i, r) > best) {
        best = votes(i, r);
        choice[i] = r;
      }
    }
  }
  // ... then, for each B feature, the A feature with most votes for it (ties: lower A index).
  std::vector<std::size_t> owner(nb, na);
  for (std::size_t i = 0; i < na; ++i) {
    const std::size_t r = choice[i];
    if (r == nb) continue;
    if (owner[r] == na || votes(i, r) > votes(owner[r], r)) owner[r] = i;
  }
  // A feature is in 2(na - 1) ordered pairs, each voting once for it.
  const Scalar ballots = static_cast<Scalar>(std::max<std::size_t>(1, 2 * (na - 1)));
  Matches<Scalar, Index> matches({}, a.mesh_id, b.mesh_id);
  for (std::size_t r = 0; r < nb; ++r) {
    if (owner[r] == na) continue;
    const std::size_t i = owner[r];
    const Scalar score = static_cast<Scalar>(votes(i, r)) / ballots;
    matches.push_back({a.points[i], b.points[r], votes(i, r), Scalar(0), i, r, score});
  }
  std::sort(matches.begin(), matches.end(), [](const auto& x, const auto& y) {
    return x.votes != y.votes ? x.votes > y.votes : x.feature_a < y.feature_a;
  });
  detail::set_match_distances(a, b, matches);
  return matches;
}

template <class Scalar, class Index>
Result<Matches<Scalar, Index>> nearest_correspondence(const MapSet<Scalar, Index>& a,
                                                      const MapSet<Scalar, Index>& b,
                                                      const Execution& execution) {
  Status status = detail::check_comparable(a, b, MapKind::single_point);
  if (!status) return status;
  const NearestMap<Scalar> index(b);
  std::vector<std::pair<std::size_t, Scalar>> nearest(a.map_count(), {npos, Scalar(0)});
  status = detail::parallel_for(a.map_count(), execution, [&](unsigned, std::size_t i) {
    if (a.states[i] == MapState::defined) nearest[i] = index.nearest(a.map(i));
  });
  if (!status) return status;
  Matches<Scalar, Index> matches({}, a.mesh_id, b.mesh_id);
  for (std::size_t i = 0; i < a.map_count(); ++i) {
    const auto [r, d] = nearest[i];
    if (r == npos) continue;
    const Scalar score = std::max(Scalar(0), Scalar(1) - d / Scalar(2));
    matches.push_back({a.points[i], b.points[r], 0, d, i, r, score});
  }
  std::sort(matches.begin(), matches.end(), [](const auto& x, const auto& y) {
    return x.distance != y.distance ? x.distance < y.distance : x.feature_a < y.feature_a;
  });
  return matches;
}
