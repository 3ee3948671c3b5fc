// ============================================================================================
// 7. Sampling: feature points and their distance fields
// ============================================================================================
// parts/07_sampling.hpp; the definitions: parts/07_sampling_impl.hpp
//
// Every descriptor of a point set needs each point's full distance field, its shortest-path
// tree (to recover paths) and its face distances. GeodesicFields holds them, n x V, once.

// The fields of a set of sources, as the functions below make them. A caller may fill one
// (say, from a file): every function that takes fields checks it first (sizes, the mesh's
// id, sources and predecessors in range, distances >= 0 or +inf) and refuses it by name.
template <class Scalar, class Index>
struct GeodesicFields {
  std::uint64_t mesh_id = 0;   // Mesh::id() of the mesh they were computed on
  std::vector<Index> sources;  // the feature points, caller's vertex ids
  std::size_t vertex_count = 0;
  std::size_t face_count = 0;
  std::vector<Scalar> vertex_distance;  // sources.size() x vertex_count
  std::vector<Id> predecessor;          // shortest-path tree of each source
  std::vector<Scalar> face_distance;    // sources.size() x face_count, mean of the 3 corners

  std::size_t size() const noexcept { return sources.size(); }
  const Scalar* distances(std::size_t i) const { return vertex_distance.data() + i * vertex_count; }
  const Scalar* face_distances(std::size_t i) const {
    return face_distance.data() + i * face_count;
  }
  // The largest finite distance in any field: the "longest geodesic path on the shape" of
  // the paper's geodesic-map baseline (Section 4.1) as seen from these sources.
  Scalar largest_distance() const;
  // The sources' spacing: how far the vertex farthest from them (of those any source reaches)
  // lies from its nearest source, in the caller's units. Farthest-point sampling at
  // SamplingOptions::spacing this value samples another shape as densely.
  Scalar spacing() const;
  // The path from source i to target in source i's shortest-path tree, source first; empty
  // if unreachable.
  Result<std::vector<Index>> path(std::size_t i, Index target) const;
};

struct SamplingOptions {
  // The first sample. Default (-1): the lowest-numbered vertex of the component with the
  // largest area.
  long long seed = -1;
  // The pieces sampled (faces joined by an edge or a vertex: what a geodesic search reaches):
  // those that hold at least this share of the mesh's area, and the seed's whatever its share.
  // A part in two pieces is sampled on both; specks and loose triangles below the share are
  // not. 0: every piece with area.
  double min_component = 0.05;
  // Sampling by density instead of by count: when > 0, sampling stops as soon as every vertex
  // of the pieces sampled lies within this geodesic distance (the caller's units) of a sample,
  // and the count asked for is the most. A part and the whole it came from sampled at one
  // spacing have samples at the same places; at one count, a part of a quarter of the area
  // would be sampled four times as densely, and most of its samples would have no
  // counterpart (match() samples its two shapes alike, MatchOptions::alike).
  double spacing = 0;
  // With a spacing, at least this many samples (at most the count asked for): a bilateral map
  // needs two points. A mesh with fewer distinct vertices than that, or than the count, gets
  // them all: with a spacing the counts are bounds, and running out of vertices ends sampling.
  std::size_t min_samples = 2;
};

// A spacing that ends sampling only where the distinct vertices run out: the count asked for
// is then the most, and a mesh with fewer distinct vertices gets them all (match() samples so).
// The least normal double, not a subnormal one, which flush-to-zero builds would read as 0.
inline constexpr double every_vertex_spacing = std::numeric_limits<double>::min();

// Deterministic geodesic farthest-point sampling: each next sample is the vertex farthest
// from those chosen (ties: lowest id), over the pieces sampled. A piece without a sample is
// infinitely far from them, so each gets its first sample before any gets a second; from then
// on samples go where the surface is farthest from them, which spreads them over the pieces
// in proportion to their area. The samples are chosen on the
// caller's thread, each by a search that stops where an earlier sample is nearer; then their
// full fields are computed on execution.threads, as geodesic_fields() does (the same bits
// for every count).
template <class Scalar, class Index>
Result<GeodesicFields<Scalar, Index>> farthest_point_fields(const Mesh<Scalar, Index>& mesh,
                                                            std::size_t count,
                                                            const SamplingOptions& options = {},
                                                            const Execution& execution = {});
// The fields of the caller's own points (validated; welded duplicates map to their canonical
// vertex). One Dijkstra per point, spread over execution.threads.
template <class Scalar, class Index>
Result<GeodesicFields<Scalar, Index>> geodesic_fields(const Mesh<Scalar, Index>& mesh,
                                                      const std::vector<Index>& points,
                                                      const Execution& execution = {});
