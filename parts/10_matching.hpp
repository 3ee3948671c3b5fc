// ============================================================================================
// 10. Matching: voting (paper Section 4.1) and the nearest descriptor
// ============================================================================================
// parts/10_matching.hpp; the definitions: parts/10_matching_impl.hpp
//
// Voting: each bilateral map (p, q) of shape A votes for the point matches p->r and q->s
// implied by its nearest map (r, s) of shape B under the L1 norm. Each feature of A takes the
// feature of B with most votes; then each feature of B keeps only the A feature with most votes
// for it (one-to-one). Matches are ranked by votes; ties go to the lower A feature index.
// Matches of map sets made on one mesh each carry those meshes' ids (Matches::mesh_a, _b).

// One match of a feature point of A with a point of B. Each field means one thing, whichever
// function made the match:
template <class Scalar, class Index>
struct Match {
  Index a = 0;  // vertex of shape A (a feature point)
  Index b = 0;  // vertex of shape B
  // The votes of voting (paper Section 4.1) for feature_a -> feature_b: of the 2(n - 1) maps
  // of A that involve feature_a, how many voted for it. 0 where no voting took place
  // (nearest_correspondence).
  std::size_t votes = 0;
  // How far apart the match's descriptors are, in L1: for single-point maps the two maps'
  // distance; for bilateral maps the mean of eq. (3)'s delta between the match and each other
  // match of the list whose maps with it are defined on A (the maps of (a, a') and (a', a)
  // against those of their images, 2 where one is undefined). 0: they agree exactly.
  Scalar distance = 0;
  std::size_t feature_a = 0;  // a's index among A's feature points
  std::size_t feature_b = 0;  // the feature of B it was matched through (b is it, or lies near)
  // The match's confidence in [0, 1], by which the list comes best first: voting, the share of
  // feature_a's maps that voted for it; nearest matching, 1 - distance / 2; consistent
  // correspondence, the margin of its support over the next best feature of B.
  Scalar score = 0;
};

// Matches, best first, with the meshes they are of: Mesh::id() of A and of B (the maps'
// mesh ids). Functions that take matches with meshes refuse those of other meshes, or of the
// other direction (B -> A), by name; a caller making matches by hand sets both ids.
template <class Scalar, class Index>
struct Matches : std::vector<Match<Scalar, Index>> {
  Matches() = default;
  Matches(std::vector<Match<Scalar, Index>> list, std::uint64_t of_a, std::uint64_t of_b)
      : std::vector<Match<Scalar, Index>>(std::move(list)), mesh_a(of_a), mesh_b(of_b) {}
  std::uint64_t mesh_a = 0;
  std::uint64_t mesh_b = 0;
};

// The nearest descriptor of a set to a query under L1, exactly as a brute-force scan finds it
// (smallest distance, then lowest index), but pruned by four lower bounds on the L1 distance
// |x - y|_1: candidates are visited in order of a one-dimensional key whose gap bounds it; a
// candidate whose block sums (8 runs of bins) differ by more than the best so far is skipped,
// and so is one whose sums of consecutive pairs of bins do (on TOSCA's maps the first test
// lets about half of the candidates visited through, the second a sixth of those); and each
// remaining distance stops accumulating once it passes the best.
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
  std::size_t pairs_ = 0;       // (bins_ + 1) / 2
  std::vector<Scalar> values_;  // defined descriptors, sorted by key, contiguous
  std::vector<Scalar> keys_;
  std::vector<Scalar> pair_sums(const Scalar* descriptor) const;
  std::vector<std::array<Scalar, blocks>> block_sums_;
  std::vector<Scalar> pair_sums_;  // per row, pair_sums of its descriptor
  std::vector<std::size_t> ids_;
  std::vector<std::size_t> row_of_id_;  // per map index of the set: its row, or npos
  Scalar largest_mass_ = 0;             // the largest sum of |values| of a stored descriptor
};

template <class Scalar, class Index>
Result<Matches<Scalar, Index>> vote_correspondence(const MapSet<Scalar, Index>& a,
                                                   const MapSet<Scalar, Index>& b,
                                                   const Execution& execution = {});
// The paper's single-point baseline: each feature of A takes the feature of B with the
// nearest descriptor (geodesic maps); ranked by distance, ties by A feature index.
template <class Scalar, class Index>
Result<Matches<Scalar, Index>> nearest_correspondence(const MapSet<Scalar, Index>& a,
                                                      const MapSet<Scalar, Index>& b,
                                                      const Execution& execution = {});
