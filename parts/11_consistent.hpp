// ============================================================================================
// 11. Consistent correspondence (paper eq. 2-3)
// ============================================================================================
// parts/11_consistent.hpp; the definitions: parts/11_consistent_impl.hpp
//
// Consistent correspondence: matches that fit together, by the paper's objective (Section
// 3, eq. 2 with the bilateral term of eq. 3), which its authors propose and do not evaluate.
// Over the pairs of matches p -> pi(p), q -> pi(q) of a correspondence pi, its two terms are
//   delta(p, q) = (|D(p,q) - D(pi(p),pi(q))|_1 + |D(q,p) - D(pi(q),pi(p))|_1) / 2   (eq. 3: the
//                 bilateral maps of both directions; 2 where a map is undefined), and
//   gamma(p, q) = |s d_A(p, q) - d_B(pi(p), pi(q))|                               (eq. 2),
// s the scale from A to B. With oriented maps delta also tells left from right: a mirrored pair
// of matches costs what a wrong one does. Minimising the sum is NP-hard; the heuristic is
// spectral matching (Leordeanu and Hebert 2005, the paper's [LH05]) on candidates from the
// votes, a refinement over all of B's features, then a location of each match on B's mesh:
//   1. candidates: each feature of A with the `candidates` features of B that got most of its
//      votes (the votes of vote_correspondence);
//   2. the affinity of two candidate matches (p, r), (q, t), p != q, r != t:
//      exp(-(delta / sigma_delta)^2 - alpha (gamma / sigma_gamma)^2), each term over its
//      median on a matching that is mostly right (sigma_delta: the most-voted one; s and
//      sigma_gamma: step 3's), so the weights mean the same on any data; with alpha = 0 (the
//      default) the geodesic term enters at step 5 only;
//   3. the principal eigenvector of the affinity matrix by power iteration, then a greedy
//      one-to-one discretisation: the largest entry first, down to `discretise` of the largest;
//   4. refinement rounds: every feature of A takes the feature of B (among all of them) with
//      the largest support, its summed affinity with the other matches; then one-to-one by
//      support, keeping matches with at least `keep` of the best. The rounds stop when nothing
//      changes. A feature of A with no counterpart on B (a part B lacks) finds no support and is
//      left out;
//   5. location: each match p -> r moves from the feature r to the vertex of B, within the
//      spacing of B's features from r, whose distances to the images of p's `neighbours`
//      nearest other matches best agree with p's (L1, times s): eq. (2)'s geodesic term for p,
//      minimised over B's vertices. A match is then as fine as B's mesh, not B's sampling.
// Match::b is the located vertex and feature_b the feature of B it was found through; matches
// come best first by Match::score, the margin of a match's support over the next best feature
// of B, relative to its own (1: nothing else fits; 0: another feature fits as well), ties by
// feature of A. The defaults are the best of a study over TOSCA's 284 test pairs, complete and
// partial, and SCAPE's 71 (docs/evaluation.md): on feature pairs the geodesic term is mostly
// the features' sampling offset, which the maps' term, relative to the distance, is not.
struct ConsistentOptions {
  std::size_t candidates = 2;   // features of B per feature of A, the most voted (1 to 64)
  double alpha = 0;             // weight of the geodesic term in the affinity (>= 0)
  double discretise = 0.2;      // greedy discretisation down to this share of the largest entry
  std::size_t rounds = 5;       // refinement rounds at most (0: spectral matching alone)
  double keep = 0.3;            // a match stays while its support is this share of the best
  std::size_t neighbours = 20;  // matches that locate each match on B (0: stay on B's features)
  // Leave out the maps whose region may reach a shape's boundary (MapSet::bordered; issue 34):
  // on a part they may have lost surface their counterparts on the whole have. Such maps of A
  // cast no votes, and a pair of matches whose map on A or on B is bordered lends no affinity
  // (as an undefined map). Taken only when at least a tenth of each set's maps are whole, so a
  // part all of whose maps touch its rim is matched as before.
  bool skip_bordered = false;
};

// maps_a and fields_a (and the B pair) must be of the same features on the same mesh: the
// bilateral maps of fields_a's sources, as bilateral_maps() makes them.
template <class Scalar, class Index>
Result<Matches<Scalar, Index>> consistent_correspondence(
    const MapSet<Scalar, Index>& maps_a, const GeodesicFields<Scalar, Index>& fields_a,
    const MapSet<Scalar, Index>& maps_b, const GeodesicFields<Scalar, Index>& fields_b,
    const ConsistentOptions& options = {}, const Execution& execution = {});
