// ============================================================================================
// 8. Descriptor: the bilateral map (paper Section 3) and the geodesic map (Section 4.1)
// ============================================================================================
// parts/08_descriptor.hpp; the definitions: parts/08_descriptor_impl.hpp
//
// Conventions (the paper leaves these open; fixed so results can be reproduced):
//   d_p, d_q: graph distances from p and q; delta = d_p(q). Face values are corner means.
//   path region: faces whose distance to the shortest p-q path (p's shortest-path tree) is
//     <= theta * delta (Figure 2); fuzzy region: |d_p + d_q - delta| / delta < tau (eq. 1).
//   filter: d_p <= delta and d_q <= delta (Figure 6b); ROI = region and filter (Figure 6c).
//   bins: `bins` equal intervals of d_p over [0, delta], d_p = delta in the last; each sums
//     its faces' areas (or the caller's property) and the vector is divided by its sum.
//
// Beyond the paper (its Section 5 proposes a 2D layout): each bin along the path can also be
// split `across` it, by distance to the path, and by the `side` of the directed path p->q a
// face lies on. An area histogram cannot tell a region from its mirror image; the side can,
// because a mirror reverses the surface orientation (see Orientation). Conventions:
//   path u_0 = p .. u_k = q (p's shortest-path tree); the search from its vertices gives each
//     vertex v its distance d_P(v) and its label, the path index of the source whose search
//     set v's final distance (equal distances: the smaller index).
//   a face's reference corner: its corner of least d_P (ties: the smaller label), u = u_i its
//     label's vertex; tangent t = x(u_{i+1}) - x(u_{i-1}) (one-sided at the ends); normal
//     n(u) = sum over the faces (a, b, c) around u of (x_b - x_a) x (x_c - x_a).
//   side 0 (left) when (n(u) x t) . (centroid - x(u)) > 0, else 1 (right).
//   across bin min(A - 1, floor(A d_P(f) / (theta delta))); for the fuzzy region the excess
//     (d_p + d_q - delta) / (tau delta) is split instead, and sides are refused (no path).
//   bin index ((along * sides) + side) * across + across_bin; the vector still sums to 1.
//   (q, p) sharing (p, q)'s search (same path): along bins from d_q, sides swapped.
// sides = across = 1 is the paper's layout, bit for bit.

enum class Region : std::uint8_t { path, fuzzy };

struct MapOptions {
  std::size_t bins = 20;  // along the path: intervals of d_p over [0, delta]
  double theta = 0.30;    // path region width, relative to delta
  Region region = Region::path;
  double tau = 0.30;       // fuzzy region threshold, relative to delta
  std::size_t sides = 1;   // 1, or 2: left and right of the directed path (path region)
  std::size_t across = 1;  // bins of distance to the path (fuzzy: of the excess)

  // Values per map: bins x sides x across.
  std::size_t size() const noexcept { return bins * sides * across; }
  // The paper's layout (the defaults): 20 bins along the path, theta = 0.3.
  static MapOptions paper() { return {}; }
  // The recommended layout for correspondence: 20 along x 2 sides x 2 across (80 values),
  // theta = 0.5. It tells left from right, which the paper's maps cannot (their Section 5).
  // The across bins keep near and far apart, so the region can be wider than the paper's:
  // on TOSCA pairs with 40% cut away, theta 0.5 matched 6 points more than 0.3
  // (docs/evaluation.md), and within 1.5 points of it on complete pairs.
  static MapOptions oriented() {
    MapOptions options;
    options.sides = 2;
    options.across = 2;
    options.theta = 0.5;
    return options;
  }
};

// Why a map has no value. Undefined maps are reported, never returned as NaN.
enum class MapState : std::uint8_t {
  defined = 0,
  same_point,    // p = q, or p and q at zero distance
  unreachable,   // q is not on p's component
  empty_region,  // the ROI is empty, or its property sums to zero
};

inline const char* map_state_name(MapState state) noexcept {
  switch (state) {
    case MapState::defined: return "defined";
    case MapState::same_point: return "same_point";
    case MapState::unreachable: return "unreachable";
    case MapState::empty_region: return "empty_region";
  }
  return "unknown";
}

template <class Scalar>
struct Map {
  MapState state = MapState::empty_region;
  std::vector<Scalar> values;  // options.size() values; sum to 1 when defined, all zero otherwise
};

// The ROI of one ordered pair: its faces, as indices of triangles in the caller's index
// buffer, with the bin of each, and the path. A face's bin is ((along * sides) + side) *
// across + across_bin, as in the maps.
template <class Scalar, class Index>
struct RegionOfInterest {
  MapState state = MapState::empty_region;
  Scalar delta = 0;
  std::vector<Index> path;         // p ... q
  std::vector<std::size_t> faces;  // in the order the region was collected
  std::vector<std::uint32_t> face_bins;
};

// A property to sum instead of face area, resolved to one value per mesh face: finite and
// >= 0 (a weight, as area is; the maps are its share per bin).
template <class Scalar, class Index>
Result<std::vector<Scalar>> face_property_from_faces(const Mesh<Scalar, Index>& mesh,
                                                     const Scalar* per_input_face,
                                                     std::size_t count);
template <class Scalar, class Index>
Result<std::vector<Scalar>> face_property_from_vertices(const Mesh<Scalar, Index>& mesh,
                                                        const Scalar* per_vertex,
                                                        std::size_t count);

// One map of the ordered pair (p, q): two Dijkstra runs plus the region. For many pairs use
// bilateral_maps(), which shares the distance fields.
template <class Scalar, class Index>
Result<Map<Scalar>> pair_map(
    const Mesh<Scalar, Index>& mesh, Index p, Index q, const MapOptions& options = {},
    const detail::non_deduced<std::vector<Scalar>>* face_property = nullptr);
template <class Scalar, class Index>
Result<RegionOfInterest<Scalar, Index>> pair_region(const Mesh<Scalar, Index>& mesh, Index p,
                                                    Index q, const MapOptions& options = {});

// The paper's single-point baseline (Section 4.1): for each source, `bins` concentric bins
// of d_p out to radius = scale * radius_reference.
struct GeodesicMapOptions {
  // 0.6: the best of the paper's scales 0.2 to 1.0 on complete TOSCA and SCAPE pairs
  // (docs/evaluation.md); partial shapes favour smaller ones (0.4 at a 40% cut).
  double scale = 0.6;
  std::size_t bins = 20;
  double radius_reference = 0;  // 0: fields.largest_distance(), the paper's "longest path"
};
