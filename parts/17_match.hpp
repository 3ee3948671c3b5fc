// ============================================================================================
// 17. One call: from two meshes to a correspondence
// ============================================================================================
// parts/17_match.hpp; the definitions: parts/17_match_impl.hpp
//
// match() runs the whole pipeline of sections 7 to 16 with the recommended settings (those of
// the command-line tool bilateral_match): farthest-point samples on both shapes, their
// oriented bilateral maps, consistent correspondence, the dense map of every vertex of A, and
// its spectral refinement. The step-by-step functions stay for those who need the parts;
// match() with the same options gives the same matches and maps as they do.

// Every stage's options, with the tool's defaults.
struct MatchOptions {
  // Farthest-point samples on the smaller shape (by area); a shape with fewer distinct
  // vertices gets them all (Correspondence::samples says how many).
  std::size_t samples = 50;
  // Sample both shapes alike (issue 34): the larger one at the spacing (GeodesicFields::
  // spacing) of the smaller one's `samples`, with at most max(samples, max_samples) samples. A
  // part of a quarter of the whole then has its samples where the whole has its own; with
  // the same count on both (false: the paper's setting) it is sampled four times as densely
  // and most of its samples have no counterpart. Shapes of one area get about `samples` each.
  bool alike = true;
  std::size_t max_samples = 160;
  SamplingOptions sampling;                  // where the samples go (its spacing is set by `alike`)
  MapOptions maps = MapOptions::oriented();  // the maps' layout (MapOptions::paper(): the paper's)
  ConsistentOptions consistent;              // the sparse matching (eq. 2-3)
  bool dense = true;                         // also map every vertex of A
  DenseOptions dense_options;                // how
  // Refine the dense map as a whole (refine_dense, in bases of `spectral` on both shapes; on
  // the proxies when there are proxies). On every 4th TOSCA pair it takes the mean error from
  // 0.079 / 0.136 / 0.101 (complete / cut / holes) to 0.064 / 0.132 / 0.088, and with the
  // second candidate to 0.062 / 0.105 / 0.089, the complete pairs with the rival (below) to
  // 0.048 (docs/evaluation.md); the bases cost about half a second per 5K-vertex shape on one
  // core (docs/performance.md).
  bool refine = true;
  SpectralOptions spectral;
  RefineOptions refine_options;
  // Sparse matchings tried when the map is refined: `samples`, then 1.4 times as many for each
  // next one; each becomes a refined dense map, and the map that keeps the shapes' mean
  // curvature best (curvature_distance) is kept. A human body is nearly symmetric front to
  // back, and one sample count may turn it half around where another does not; the half-turned
  // map keeps the wave kernel signatures (signature_distance) about as well as the right one,
  // its curvature not (docs/evaluation.md).
  std::size_t candidates = 2;
  // And for each candidate, its rival: a consistent matching kept away from that map's partners,
  // which finds the matching a near-symmetry of the shapes makes (on a human body, the half turn,
  // which keeps orientation), then again near its own map; it is kept when its refined map keeps
  // the curvature better and the call would not flag it unless it flags the other too
  // (docs/matching.md). With both chosen by curvature_distance instead of signature_distance, the
  // mean error on every 4th TOSCA pair goes from 0.048 / 0.090 / 0.088 (complete / cut 40% / 5
  // holes) to 0.046 / 0.085 / 0.061, on every 4th SCAPE pair from 0.111 / 0.076 / 0.153 to 0.028 /
  // 0.105 / 0.079 (docs/evaluation.md). A part of less than half of B's area gets its rival only
  // when the call would flag the candidate's map, and keeps it only when it would not flag the
  // rival's: no score we have chooses between two maps it trusts there (docs/evaluation.md).
  bool rival = true;
  // And, when the map kept so far turns over on a tenth or more of A (detail::turned_region:
  // faces whose images face against B's normals, smoothed over A), its regional rival: the
  // consistent matching with the features where it turns over kept away from their images and
  // the others near theirs, then again near its own map, refined and kept by the rival's rule
  // with its curvature_distance weighed by how much the map tears A apart (the seam between a
  // right and a turned region, detail::regional_better). When the rival has beaten the best
  // candidate, that candidate gets its regional rival too (where it turns over a tenth of A),
  // kept by the rival's rule: the rival may have mended the wrong region.
  // A human body matched half right and half turned around comes out right this way where no
  // whole candidate is: on all 284 TOSCA pairs the mean error goes from 0.047 / 0.054 / 0.044
  // (complete / cut 40% / holes) to 0.038 / 0.052 / 0.041, and the complete pairs wrong by a
  // symmetry from 16 to 5. Mending the map from its right part alone does not work: a region
  // with no right landmark is placed by distances to landmarks elsewhere, nearly the same on
  // either side of a body (docs/evaluation.md).
  bool regional_rival = true;
  // The rivals above for each candidate, not only for the one whose own map keeps the curvature
  // best; of the candidates so challenged, that one's map is kept unless another's keeps the
  // curvature better by more than a twentieth (detail::challenged_better). On TOSCA's human
  // bodies one sample count's candidate may lose while its rival is right: over all 284 TOSCA
  // complete pairs the half-turned ones go from 5 to 3 (mean error 0.0375 -> 0.0356), the holed
  // pairs of every 4th from 0.052 to 0.045; SCAPE's 71 complete pairs from 0.0388 to 0.0386,
  // and one holed pair of every 4th gets worse (0.197 -> 0.543). It costs a fifth to two fifths
  // more time (3.7 -> 4.6 s on a 5K TOSCA pair; false: the call as before; docs/evaluation.md,
  // study 21).
  bool rival_each_candidate = true;
  // Then, when A and the kept map's image cover about as much surface (a whole pair: their
  // scaled area ratio within [0.85, 1 / 0.85]), that map refined once more with its images
  // free to go anywhere on B (RefineOptions::reach = +inf). The reach keeps a part's images on
  // the part of B it covers; on a whole pair there is no such part, and the bound only keeps
  // the first refinement off where the dense map left B bare (a region crushed onto a few
  // vertices of B). The choice among the candidates is made with the reach, as before: without
  // it the choice got worse (TOSCA's complete pairs half-turned 3 -> 7). Over all complete pairs
  // the mean error goes from 0.0355 to 0.0346 on TOSCA (284) and from 0.0400 to 0.0367 on SCAPE
  // (71), for one more refinement (cat0 -> cat1 on 2 threads: 4.8 -> 5.1 s; docs/evaluation.md).
  bool polish = true;
  // Then, on a whole pair and without DenseOptions::mirror, the kept map against its flips: the
  // map with the sign of one of B's eigenfunctions 1 to 5 turned (the lowest, in the bases of
  // `spectral`), refined, kept when it keeps the curvature better by a twentieth, turns over on
  // less than 0.3 of A, and the bilateral maps agree with it better than with the kept map (the
  // mean Match::distance of a consistent matching made near each; detail::challenge_flips). A
  // human body turned half around keeps every one of the lowest eigenfunctions but one, whose
  // sign it turns: on SCAPE's two complete pairs that every candidate and rival turned half
  // around, the flip of the fourth is right (0.242 -> 0.030, 0.301 -> 0.026). Over all complete
  // pairs the mean error goes from 0.0367 to 0.0299 on SCAPE (71; half-turned 2 -> 0); TOSCA's
  // 284 keep their maps (docs/evaluation.md, study 28). It costs five short refinements and,
  // when one passes, a full one and two consistent matchings (SCAPE mesh000 -> mesh004 on 2
  // threads 11.3 -> 12.0 s, no flip kept).
  bool spectral_flips = true;
  // Then, on a part of less than half of B's area (detail::small_part), the kept map against
  // its mirror image: the map followed by B's own mirror (found on B alone among the maps its
  // sign flips make: detail::own_mirror), the consistent matching made within three spacings of
  // that, and its dense map, refined; kept when it keeps the mean curvature, smoothed over 0.08
  // of sqrt(area), better by a tenth (detail::challenge_mirror). A third of a human body is
  // often matched half turned (left to right and front to back); on the re-tessellated parts
  // of every 8th TOSCA pair, scored at about 150 points each, a third goes from 0.295 to 0.273,
  // a fifth from 0.365 to 0.354, half in holes from 0.309 to 0.300 (docs/evaluation.md, study
  // 34). It costs five self-maps of B, a consistent matching and a refined dense map: about 2 s
  // of 8-9 against a 5,000-vertex whole on 2 threads (docs/matching.md).
  bool part_mirror = true;
  // And before all of these, on a part under 0.4 of B's area (unscaled), every consistent
  // matching weighs each match by how well its two features' mean curvatures agree, smoothed
  // over 0.04 and 0.08 of sqrt(area), each feature within half a sample spacing of the other
  // (detail::curvature_prior; a feature on A's rim fits every one). The bilateral maps sum
  // areas, and a third of a body finds its front and back, or its legs, about alike. On the
  // re-tessellated parts of every 8th TOSCA pair the mean error goes from 0.293 to 0.246 on a
  // third, 0.367 to 0.366 on a fifth, 0.304 to 0.309 on half in holes; larger parts and whole
  // pairs are unchanged (docs/evaluation.md, study 35).
  bool part_curvature = true;
  // Threads and progress for the whole call: one scale from 0 to a total that is the same in
  // every call; done never decreases, and the last call has done == total.
  Execution execution;
};

template <class Scalar, class Index>
struct Correspondence {
  Matches<Scalar, Index> matches;            // best first, with the meshes' ids
  DenseCorrespondence<Scalar, Index> dense;  // with MatchOptions::dense (else empty)
  // The dense map was refined (MatchOptions::refine): false when not asked, or when a shape
  // has no basis (its shifted Laplacian cannot be factorised), which leaves the map as
  // dense_correspondence made it.
  bool refined = false;
  std::size_t samples = 0;    // the samples on A of the matching kept (see `candidates`)
  std::size_t samples_b = 0;  // and on B
  // The maps' sides: MatchOptions::maps.sides, or 1 when that is 2 and a shape has
  // orientation seams (NonOrientablePolicy::seam): such a surface has no left and right, so
  // both shapes get one-sided maps rather than a refusal.
  std::size_t sides = 0;
  // signature_distance and curvature_distance of the kept map (the maps are chosen by the
  // second: MatchOptions::candidates); -1 when not refined.
  double signature_distance = -1;
  double curvature_distance = -1;
  // The kept map is the rival's (MatchOptions::rival), not one of the candidates'; and it is
  // the regional rival's (MatchOptions::regional_rival).
  bool rival = false;
  bool regional_rival = false;
  // B's eigenfunction whose sign the kept map's flip turned (MatchOptions::spectral_flips); 0:
  // none.
  std::size_t spectral_flip = 0;
  // The kept map is its mirror image's (MatchOptions::part_mirror).
  bool part_mirror = false;
  // The share of A's area the correspondence covers: with the dense map, of the faces whose
  // three corners are mapped; without it, of the faces nearest (geodesically) to a matched
  // sample of A. A part of B in A leaves A's other parts uncovered.
  Scalar coverage = 0;
  // The correspondence is likely wrong, or covers too little of A: the best found, not a sure
  // one. Set when the coverage is below low_coverage; when fewer than min_matched_share of A's
  // samples found a match that fits with the others and, at once, the matches' maps disagree
  // with their images by more than max_match_distance on average (Match::distance), or they
  // disagree by more than unrelated_match_distance however many matched, in the kept matching
  // or in the first candidate's (at `samples`, where these were chosen); or when the dense map
  // is flagged (its landmarks mostly disagree, or its image turns over).
  bool low_confidence = false;
};

// The thresholds of Correspondence::low_confidence. On TOSCA with the default options (50
// samples, oriented maps) they flag 43 of 46 pairs of a human and an animal, which have no
// correspondence, 1 of 71 same-class pairs, 0 of 24 with holes and 6 of 24 cut by 40% (2 of
// them wrong maps); either test alone flags most of the cut pairs (docs/evaluation.md).
inline constexpr double low_coverage = 1.0 / 3.0;
inline constexpr double min_matched_share = 0.64;
inline constexpr double max_match_distance = 0.44;
// Half the largest L1 distance between two maps (2): matches whose maps differ from their
// images' by more than this on average are not a correspondence, whatever their share. The
// most any pair with one reached on TOSCA is 0.46 complete and 0.56 cut by 40% or holed (every
// 4th pair), pairs of a human and an animal 0.56, re-tessellated parts of a fifth to a half 0.83; a
// tetrahedron matched to cat0, all four of its samples matched, reads 1.9 (docs/evaluation.md).
inline constexpr double unrelated_match_distance = 1.0;

// Two meshes to their correspondence A -> B.
template <class Scalar, class Index>
Result<Correspondence<Scalar, Index>> match(const Mesh<Scalar, Index>& a,
                                            const Mesh<Scalar, Index>& b,
                                            const MatchOptions& options = {});

// The same for large meshes, with the caller's coarse proxies (see Proxy): samples, maps and
// the sparse matching on the proxies, the matches lifted to the full meshes a and b, and the
// dense map on the full meshes, its landmark rounds tried on the proxies first (a round
// costs two searches per added landmark on the full meshes, and is seldom kept). With
// `refine`, the proxies' dense map is refined, and the matches' images on B become those of
// the refined map before they are lifted: the full map is placed by landmarks the whole map
// agrees with.
template <class Scalar, class Index>
Result<Correspondence<Scalar, Index>> match(const Mesh<Scalar, Index>& a,
                                            const Mesh<Scalar, Index>& b,
                                            const Proxy<Scalar, Index>& proxy_a,
                                            const Proxy<Scalar, Index>& proxy_b,
                                            const MatchOptions& options = {});
