// ============================================================================================
// 9. Map sets: all pairs from shared fields
// ============================================================================================
// parts/09_map_sets.hpp; the definitions: parts/09_map_sets_impl.hpp
//
// A map set holds the maps of a point set on one mesh, with the recipe they were made by.

// How a map set was made. Two sets compare (matching, retrieval) only when their recipes
// agree in everything that shapes a map; the functions that compare them refuse the others,
// naming what differs.
enum class MapKind : std::uint8_t {
  bilateral,     // all ordered pairs of the points (bilateral_maps)
  single_point,  // one per point: geodesic_maps, or a caller's own single-point descriptors
};

struct MapRecipe {
  MapKind kind = MapKind::bilateral;
  MapOptions layout;            // bilateral maps; geodesic maps: bins, sides = across = 1
  GeodesicMapOptions geodesic;  // geodesic maps (single_point) only
  Graph graph = Graph::edges;   // the mesh's graph (BuildOptions::graph)
  std::size_t strip_depth = 0;  // Graph::strips only (0 for the other graphs)
  bool face_property = false;   // a caller's face property was summed instead of area

  std::size_t values_per_map() const noexcept { return layout.size(); }
};

// A set of maps in one contiguous block (row-major, values_per_map() values each), laid out
// for the nearest-neighbour loops of matching and retrieval. Bilateral maps: all ordered
// pairs (i, j), i != j, row by row; geodesic maps: one per point.
template <class Scalar, class Index>
struct MapSet {
  std::uint64_t mesh_id = 0;  // Mesh::id() of the mesh the maps were made on
  MapRecipe recipe;
  std::vector<Index> points;     // the feature points
  std::vector<Scalar> values;    // map_count() x values_per_map()
  std::vector<MapState> states;  // map_count()
  // Per map, 1 where its region may reach the mesh's boundary: a boundary vertex lies between
  // p and q (d_p, d_q <= delta) with d_p + d_q within the ellipse through the region's widest
  // points (sqrt(1 + 4 theta^2) delta; fuzzy region: (1 + tau) delta). On a part, such a map
  // may have lost surface its counterpart on the whole has (issue 34);
  // ConsistentOptions::skip_bordered leaves such maps out. bilateral_maps fills it; empty: not
  // known (a caller's set, a file), every map taken as whole.
  std::vector<std::uint8_t> bordered;
  // Per map and bin along the path (map_count() x layout.bins, row by row), 1 where such a
  // boundary vertex lies at that bin's distance from p: the bins that may have lost surface
  // (a map is bordered exactly when one of its bins is open). The partial ranking compares a
  // query's maps on their other bins (Ranking::partial, partial_distance). bilateral_maps
  // fills it; empty: not known, no bin open.
  std::vector<std::uint8_t> open_bins;

  bool pairwise() const noexcept { return recipe.kind == MapKind::bilateral; }
  std::size_t values_per_map() const noexcept { return recipe.values_per_map(); }
  std::size_t map_count() const noexcept { return states.size(); }
  std::size_t pair_index(std::size_t i, std::size_t j) const {
    BILATERAL_MAP_ASSERT(pairwise() && i != j);
    return i * (points.size() - 1) + (j < i ? j : j - 1);
  }
  // The two feature indices of map k (pairwise sets).
  std::pair<std::size_t, std::size_t> pair_of(std::size_t k) const {
    const std::size_t i = k / (points.size() - 1), r = k % (points.size() - 1);
    return {i, r < i ? r : r + 1};
  }
  const Scalar* map(std::size_t k) const { return values.data() + k * values_per_map(); }
};

// The n(n-1) maps of the fields' sources: n Dijkstra runs for the fields, then per unordered
// pair one sweep of the face arrays, plus (path region) one search bounded to the region's
// reach around the path; (p, q) and (q, p) share both.
template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> bilateral_maps(
    const Mesh<Scalar, Index>& mesh, const GeodesicFields<Scalar, Index>& fields,
    const MapOptions& options = {},
    const detail::non_deduced<std::vector<Scalar>>* face_property = nullptr,
    const Execution& execution = {});

template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> geodesic_maps(
    const Mesh<Scalar, Index>& mesh, const GeodesicFields<Scalar, Index>& fields,
    const GeodesicMapOptions& options = {},
    const detail::non_deduced<std::vector<Scalar>>* face_property = nullptr,
    const Execution& execution = {});
