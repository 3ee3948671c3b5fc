// ============================================================================================
// 15. One call: from two meshes to a correspondence
// ============================================================================================
// parts/15_match.hpp; the definitions: parts/15_match_impl.hpp
//
// match() runs the whole pipeline of sections 7 to 14 with the recommended settings (those of
// the command-line tool bilateral_match): farthest-point samples on both shapes, their
// oriented bilateral maps, consistent correspondence, and the dense map of every vertex of A.
// The step-by-step functions stay for those who need the parts; match() with the same options
// gives the same matches as they do.

// Every stage's options, with the tool's defaults.
struct MatchOptions {
  std::size_t samples = 50;                  // farthest-point samples on each shape
  SamplingOptions sampling;                  // where the samples go
  MapOptions maps = MapOptions::oriented();  // the maps' layout (MapOptions::paper(): the paper's)
  ConsistentOptions consistent;              // the sparse matching (eq. 2-3)
  bool dense = true;                         // also map every vertex of A
  DenseOptions dense_options;                // how
  // Threads and progress for the whole call: one scale from 0 to a total that is the same in
  // every call; done never decreases, and the last call has done == total.
  Execution execution;
};

template <class Scalar, class Index>
struct Correspondence {
  Matches<Scalar, Index> matches;            // best first, with the meshes' ids
  DenseCorrespondence<Scalar, Index> dense;  // with MatchOptions::dense (else empty)
  // The share of A's area the correspondence covers: with the dense map, of the faces whose
  // three corners are mapped; without it, of the faces nearest (geodesically) to a matched
  // sample of A. A part of B in A leaves A's other parts uncovered.
  Scalar coverage = 0;
  // The map is likely wrong (the dense map's landmarks mostly disagree, or its image turns
  // over), or it covers less than a third of A (low_coverage): the best found, not a sure one.
  bool low_confidence = false;
};

// The coverage below which a correspondence is flagged (Correspondence::low_confidence).
inline constexpr double low_coverage = 1.0 / 3.0;

// Two meshes to their correspondence A -> B.
template <class Scalar, class Index>
Result<Correspondence<Scalar, Index>> match(const Mesh<Scalar, Index>& a,
                                            const Mesh<Scalar, Index>& b,
                                            const MatchOptions& options = {});

// The same for large meshes, with the caller's coarse proxies (see Proxy): samples, maps and
// the sparse matching on the proxies, the matches lifted to the full meshes a and b, and the
// dense map on the full meshes, its refinement rounds tried on the proxies first (a round
// costs two searches per added landmark on the full meshes, and is seldom kept).
template <class Scalar, class Index>
Result<Correspondence<Scalar, Index>> match(const Mesh<Scalar, Index>& a,
                                            const Mesh<Scalar, Index>& b,
                                            const Proxy<Scalar, Index>& proxy_a,
                                            const Proxy<Scalar, Index>& proxy_b,
                                            const MatchOptions& options = {});
