// ============================================================================================
// 14. Dense correspondence: every vertex of A mapped onto B
// ============================================================================================
// parts/14_dense.hpp; the definitions: parts/14_dense_impl.hpp
//
// Beyond the paper. The best matches (consistent correspondence's, or voting's) become
// landmarks: vertex pairs (a on A, b on B), each with its distance field on both meshes. Those
// that do not agree are dropped: their geodesic distances on A, times one scale, must be those
// on B (within `tolerance`), and at each the shortest paths to the others must turn the same
// way on both surfaces (or, with `mirror`, the majority's way): a mirrored landmark, which
// distances cannot tell, reverses those turns for most pairs, near or far. Each vertex v of A then
// goes to the vertex w of B whose distances to the images of v's `nearest` landmarks (the
// nearest on A) best agree, in L1, with v's own times the scale: far landmarks carry the most
// distortion between poses and the least information about where v is. The search walks B's
// graph from the image of v's neighbour nearer to the landmarks (vertices are mapped outward
// from the landmarks, in the order a search from all of them settles them) and from the image
// of v's nearest landmark, downhill to a local minimum; Search::exact compares v with every
// vertex of B instead (the reference, for small meshes and tests). Refinement rounds add
// landmarks where the map is sure of itself (farthest points of A whose images are confident)
// and keep a round while the residual measured with the first landmarks falls. The finished
// map is tested for orientation on B's surface points: where a landmark's cell (the faces
// nearest to it on A) mostly turns over on B, it came from a mirrored match, and without
// `mirror` it is dropped and the map made again. A few agreeing
// landmarks give a map all the same, flagged: never a refusal of a valid pair. Scale-invariant
// (the scale is the median ratio of landmark distances); A may be a part of B.

enum class Search : std::uint8_t {
  local,  // default: walks of B's graph, near-linear in the vertex count
  exact,  // every vertex of B for every vertex of A: the reference (quadratic)
};

struct DenseOptions {
  double top = 1.0;  // share of the matches (best first) offered as landmarks, in (0, 1]
  double tolerance =
      0.3;  // |s d_A - d_B| <= tolerance * max(s d_A, d_B) for two landmarks to agree
  double agreement = 0.8;          // a landmark stays while it agrees with this share of the others
  std::size_t nearest = 10;        // landmarks that place each vertex (0: every landmark)
  std::size_t refine_points = 80;  // farthest points of A added per refinement round (0: none)
  std::size_t rounds = 3;          // refinement rounds at most
  // A vertex whose residual (L1 distance of the two vectors over the sum of its own) is above
  // this is left unmatched: it has no counterpart on B (a part A has and B lacks).
  double unmatched = 0.25;
  // Unless A is a part of B or as large as B (A's area at most 1 / 0.85 of B's, scaled by the
  // map's scale where the shapes are at different scales): then every vertex of A has a
  // counterpart, and one whose residual is above `unmatched` is one the landmarks place badly,
  // not one B lacks. It keeps its best image, with confidence 0. On all 284 TOSCA pairs, with
  // match()'s defaults, this took the mean error (unmatched points counted as 1) from 0.051 /
  // 0.058 / 0.052 to 0.047 / 0.054 / 0.044 (complete / cut by 40% / holes; docs/evaluation.md).
  // False: a vertex above `unmatched` is left unmatched whatever the areas.
  bool fill_part = true;
  // Allow a map that turns the surface over (a left shoe onto a right one). Off, a landmark
  // whose neighbourhood maps mirrored is dropped.
  bool mirror = false;
  Search search = Search::local;
  // Also place each vertex of A at a point of a face of B: of the faces around its image, the
  // point whose interpolated landmark distances are nearest (least squares) to the vertex's.
  bool surface_points = false;
};

template <class Scalar, class Index>
struct DenseCorrespondence {
  static constexpr Index unmatched = no_vertex<Index>;  // the build keeps it from every vertex
  static constexpr std::size_t no_face = npos;
  std::vector<Index> image;        // per vertex of A: its vertex of B, or `unmatched`
  std::vector<Scalar> confidence;  // per vertex of A: 1 - residual / DenseOptions::unmatched, in
                                   // [0, 1] (0 where fill_part kept a vertex above `unmatched`)
  // With DenseOptions::surface_points (else empty), per vertex of A: a triangle of B, as its
  // index in the caller's index buffer of B (no_face when unmatched), and the weights of its
  // three corners in the caller's order (indices[3 face], [3 face + 1], [3 face + 2]),
  // summing to 1.
  std::vector<std::size_t> face;
  std::vector<std::array<Scalar, 3>> barycentric;
  std::vector<std::pair<Index, Index>> landmarks;  // the (A, B) vertex pairs of the last round
  Scalar scale = 0;                                // d_B / d_A
  std::size_t rounds = 0;                          // refinement rounds kept
  // How far to trust the map as a whole: the matches offered and how many of them agreed, the
  // share of A's area (among faces whose corners are all matched) whose image turns over on
  // B, and a flag when fewer than 3 landmarks agreed or most of the map turns over (without
  // DenseOptions::mirror): the map is then the best found, not a sure one.
  std::size_t offered = 0, agreed = 0;
  Scalar turned_over = 0;
  bool low_confidence = false;
};

// The matches' a and b are vertices of mesh_a and mesh_b, best first, as consistent_correspondence
// and vote_correspondence give them; matches of other meshes, or of B -> A, are refused by name
// (Matches::mesh_a, mesh_b). Matches made on coarse proxies of the meshes go through
// lift_matches first. Progress: the landmarks' fields, the map, each refinement round.
template <class Scalar, class Index>
Result<DenseCorrespondence<Scalar, Index>> dense_correspondence(
    const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
    const Matches<Scalar, Index>& matches, const DenseOptions& options = {},
    const Execution& execution = {});

// Coarse proxies (beyond the paper). What the sparse stage measures (areas of regions between
// feature points, in 20 bins) needs no 10^6 triangles, and its cost grows with them: the
// paper's results come from 20K faces. So compute sampling, maps and matching on a simplified
// copy of each mesh (its proxy), and the dense map on the full meshes. A Proxy is the
// simplified mesh and, per vertex of it, the vertex of the full mesh it stands for (a
// simplifier that keeps a subset of the vertices, as meshoptimizer's meshopt_simplify does,
// gives it directly; docs/matching.md shows how).
template <class Scalar, class Index>
struct Proxy {
  Mesh<Scalar, Index> mesh;
  std::vector<Index> full_vertex;  // per vertex of `mesh`: its vertex of the full mesh
};

// The proxies' matches on the full meshes: matches of proxy_a.mesh -> proxy_b.mesh (refused
// otherwise, by name), each vertex replaced by the full vertex it stands for; features, votes,
// distances and scores are kept, and the mesh ids become full_a's and full_b's.
template <class Scalar, class Index>
Result<Matches<Scalar, Index>> lift_matches(const Matches<Scalar, Index>& matches,
                                            const Proxy<Scalar, Index>& proxy_a,
                                            const Mesh<Scalar, Index>& full_a,
                                            const Proxy<Scalar, Index>& proxy_b,
                                            const Mesh<Scalar, Index>& full_b);

// The dense map of the full meshes a and b from matches of their proxies (proxy_a.mesh ->
// proxy_b.mesh): the matches lifted, the refinement rounds tried on the proxies first, and
// the full meshes' map made with as many rounds as the proxies kept (a round costs two
// searches per added landmark on the full meshes, two thirds of the time on a 10^6-vertex
// pair, and is seldom kept). Progress: the proxies' map a fifth of the scale, the full one
// the rest.
template <class Scalar, class Index>
Result<DenseCorrespondence<Scalar, Index>> dense_correspondence(
    const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b, const Proxy<Scalar, Index>& proxy_a,
    const Proxy<Scalar, Index>& proxy_b, const Matches<Scalar, Index>& proxy_matches,
    const DenseOptions& options = {}, const Execution& execution = {});
