// ============================================================================================
// 10. Matching: voting (paper Section 4.1) and the nearest descriptor
// ============================================================================================
// parts/10_matching.hpp; the definitions: parts/10_matching_impl.hpp
//
// Voting: each bilateral map (p, q) of shape A votes for the point matches p->r and q->s
// implied by its nearest map (r, s) of shape B under the L1 norm. Each feature of A takes the
// feature of B with most votes; then each feature of B keeps only the A feature with most votes
// for it (one-to-one). Matches are ranked by votes; ties go to the lower A feature index.

template <class Scalar, class Index>
struct Match {
  Index a = 0;                // vertex of shape A
  Index b = 0;                // vertex of shape B
  std::size_t votes = 0;      // voting (and consistent): the votes for this match; nearest: 0
  Scalar distance = 0;        // nearest matching: L1 distance of the two descriptors; else 0
  std::size_t feature_a = 0;  // index of a in A's feature points
  std::size_t feature_b = 0;  // the feature of B it was matched to (consistent: b lies near it)
  Scalar score = 0;           // consistent matching: the match's confidence in [0, 1]; else 0
};

// The nearest descriptor of a set to a query under L1, exactly as a brute-force scan finds it
// (smallest distance, then lowest index), but pruned by three lower bounds on the L1 distance
// |x - y|_1: candidates are visited in order of a one-dimensional key whose gap bounds it; a
// candidate whose block sums (8 runs of bins) differ by more than the best so far is skipped;
// and each remaining distance stops accumulating once it passes the best.
template <class Scalar>
class NearestMap {
 public:
  NearestMap() = default;
  template <class Index>
  explicit NearestMap(const MapSet<Scalar, Index>& set);
  // (map index in the set, L1 distance); (npos, +inf) if the set has no defined map.
  // A hint (a map index of the set: say the answer to a similar query) changes nothing
  // but the speed: the search starts with the hint's distance as the best so far.
  std::pair<std::size_t, Scalar> nearest(const Scalar* query, std::size_t hint = npos) const;
  std::size_t size() const noexcept { return ids_.size(); }

 private:
  static constexpr std::size_t blocks = 8;
  Scalar key_of(const Scalar* descriptor) const;
  std::array<Scalar, blocks> block_sums(const Scalar* descriptor) const;
  std::size_t bins_ = 0;
  std::vector<Scalar> values_;  // defined descriptors, sorted by key, contiguous
  std::vector<Scalar> keys_;
  std::vector<std::array<Scalar, blocks>> block_sums_;
  std::vector<std::size_t> ids_;
  std::vector<std::size_t> row_of_id_;  // per map index of the set: its row, or npos
  Scalar largest_mass_ = 0;             // the largest sum of |values| of a stored descriptor
};

template <class Scalar, class Index>
Result<std::vector<Match<Scalar, Index>>> vote_correspondence(const MapSet<Scalar, Index>& a,
                                                              const MapSet<Scalar, Index>& b,
                                                              const BatchOptions& batch = {});
// The paper's single-point baseline: each feature of A takes the feature of B with the
// nearest descriptor (geodesic maps); ranked by distance, ties by A feature index.
template <class Scalar, class Index>
Result<std::vector<Match<Scalar, Index>>> nearest_correspondence(const MapSet<Scalar, Index>& a,
                                                                 const MapSet<Scalar, Index>& b);
