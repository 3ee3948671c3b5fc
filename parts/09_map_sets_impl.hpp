// --------------------------------------------------------------------------------------------
// 9. Map sets, definitions
// --------------------------------------------------------------------------------------------
// parts/09_map_sets_impl.hpp; the declarations: parts/09_map_sets.hpp

namespace detail {

inline const char* graph_name(Graph graph) {
  return graph == Graph::edges ? "edges" : graph == Graph::unfolded ? "unfolded" : "strips";
}

// The first way two recipes differ in what shapes a map, as "theta 0.3 and 0.5"; empty when
// they agree. Options a map does not use (theta of the fuzzy region, tau of the path region,
// the strip depth of other graphs) are not compared.
inline std::string recipe_difference(const MapRecipe& a, const MapRecipe& b) {
  auto both = [](const char* what, auto x, auto y) {
    std::string out;
    append_part(out, what);
    append_part(out, " ");
    append_part(out, x);
    append_part(out, " and ");
    append_part(out, y);
    return out;
  };
  auto kind = [](MapKind k) { return k == MapKind::bilateral ? "bilateral" : "single-point"; };
  if (a.kind != b.kind) return both("kinds", kind(a.kind), kind(b.kind));
  const MapOptions &x = a.layout, &y = b.layout;
  if (x.bins != y.bins || x.sides != y.sides || x.across != y.across) {
    std::string out = "layouts ";
    for (const MapOptions* o : {&x, &y}) {
      out += (o == &x ? "" : " and ") + std::to_string(o->bins) + " x " + std::to_string(o->sides) +
             " x " + std::to_string(o->across);
    }
    return out + " (bins along x sides x across)";
  }
  if (a.kind == MapKind::bilateral) {
    auto region = [](Region r) { return r == Region::path ? "path" : "fuzzy"; };
    if (x.region != y.region) return both("regions", region(x.region), region(y.region));
    if (x.region == Region::path && x.theta != y.theta) return both("theta", x.theta, y.theta);
    if (x.region == Region::fuzzy && x.tau != y.tau) return both("tau", x.tau, y.tau);
  } else {
    const GeodesicMapOptions &g = a.geodesic, &h = b.geodesic;
    if (g.scale != h.scale) return both("scales", g.scale, h.scale);
    if (g.radius_reference != h.radius_reference)
      return both("radius references", g.radius_reference, h.radius_reference);
  }
  if (a.graph != b.graph) return both("graphs", graph_name(a.graph), graph_name(b.graph));
  if (a.graph == Graph::strips && a.strip_depth != b.strip_depth)
    return both("strip depths", a.strip_depth, b.strip_depth);
  if (a.face_property != b.face_property) {
    return std::string("properties ") + (a.face_property ? "a face property" : "area") + " and " +
           (b.face_property ? "a face property" : "area");
  }
  return {};
}

// An empty map set of `maps` maps for the points, or too_large when its values would not fit.
template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> empty_map_set(std::uint64_t mesh_id, const std::vector<Index>& points,
                                            std::size_t maps, const MapRecipe& recipe) {
  std::size_t values = 0, bytes = 0;
  if (!multiply(maps, recipe.values_per_map(), values) ||
      !multiply(values, sizeof(Scalar), bytes) ||
      bytes > std::numeric_limits<std::size_t>::max() / 2) {
    return failure(Error::too_large, maps, " maps of ", recipe.values_per_map(),
                   " values do not fit in memory");
  }
  MapSet<Scalar, Index> set;
  set.mesh_id = mesh_id;
  set.recipe = recipe;
  set.points = points;
  set.values.assign(values, Scalar(0));
  set.states.assign(maps, MapState::empty_region);
  return set;
}

// The mesh's boundary (and seam) edges: the ends of each half-edge without a twin.
template <class Scalar, class Index>
std::vector<std::pair<Id, Id>> boundary_edges(const Mesh<Scalar, Index>& mesh) {
  std::vector<std::pair<Id, Id>> out;
  for (Id h = 0; h < 3 * mesh.face_count(); ++h) {
    if (mesh.twin(h) == no_id)
      out.push_back({mesh.origin(h), mesh.origin(Mesh<Scalar, Index>::next(h))});
  }
  return out;
}

// The vertices on the mesh's boundary (or a seam): the ends of its boundary edges.
template <class Scalar, class Index>
std::vector<Id> boundary_vertices(const Mesh<Scalar, Index>& mesh) {
  std::vector<char> on(mesh.vertex_count(), 0);
  for (const auto& [u, v] : boundary_edges(mesh)) on[u] = on[v] = 1;
  std::vector<Id> out;
  for (Id v = 0; v < on.size(); ++v) {
    if (on[v]) out.push_back(v);
  }
  return out;
}

// The bins of the pair (i, j) and of (j, i) that may meet the boundary (MapSet::open_bins),
// `bins` each: those of the boundary vertices between the two points within the ellipse
// d_i + d_j <= reach * delta, by d_i for (i, j) and by d_j for (j, i), as the maps bin faces
// (bin_of), and those between the two ends of a boundary edge that are both there (an edge
// can span bins). Whether there is any such vertex (MapSet::bordered).
template <class Scalar, class Index>
bool open_bins_of(const GeodesicFields<Scalar, Index>& fields, std::size_t i, std::size_t j,
                  const std::vector<std::pair<Id, Id>>& boundary, double reach, std::size_t bins,
                  std::uint8_t* open_ij, std::uint8_t* open_ji) {
  const Scalar* di = fields.distances(i);
  const Scalar* dj = fields.distances(j);
  const Scalar delta = di[static_cast<std::size_t>(fields.sources[j])];
  if (!(delta > 0) || !(delta < infinity<Scalar>())) return false;
  const Scalar bound = static_cast<Scalar>(reach) * delta;
  const auto between = [&](Id v) {
    return di[v] <= delta && dj[v] <= delta && di[v] + dj[v] <= bound;
  };
  const auto mark = [&](const Scalar* d, Id u, Id v, std::uint8_t* open) {
    const std::size_t from = bin_of(std::min(d[u], d[v]), delta, bins);
    const std::size_t to = bin_of(std::max(d[u], d[v]), delta, bins);
    std::fill(open + from, open + to + 1, std::uint8_t(1));
  };
  bool any = false;
  for (const auto& [u, v] : boundary) {
    const bool at_u = between(u), at_v = between(v);
    if (!at_u && !at_v) continue;
    any = true;
    const Id first = at_u ? u : v, second = at_u && at_v ? v : first;
    mark(di, first, second, open_ij);
    mark(dj, first, second, open_ji);
  }
  return any;
}

// The ellipse of MapSet::bordered, over delta.
inline double boundary_reach(const MapOptions& layout) {
  return layout.region == Region::fuzzy ? 1 + layout.tau
                                        : std::sqrt(1 + 4 * layout.theta * layout.theta);
}

template <class Scalar, class Index>
MapRecipe recipe_of(const Mesh<Scalar, Index>& mesh, MapKind kind, const MapOptions& layout,
                    bool face_property) {
  MapRecipe recipe;
  recipe.kind = kind;
  recipe.layout = layout;
  recipe.graph = mesh.graph();
  recipe.strip_depth = mesh.strip_depth();
  recipe.face_property = face_property;
  return recipe;
}

// How many of the fields' first points `known` has maps of, to be copied rather than made
// again: the map of a pair depends on its two fields alone, so the maps of farthest-point
// samples are those of any longer run's first samples (match's candidates). 0 unless known is
// a whole set of bilateral maps on this mesh, of the same recipe, whose points are the first
// of the fields'. The caller vouches that a face property it was made with is the same.
template <class Scalar, class Index>
std::size_t known_prefix(const Mesh<Scalar, Index>& mesh,
                         const GeodesicFields<Scalar, Index>& fields, const MapRecipe& recipe,
                         const MapSet<Scalar, Index>* known) {
  if (!known || known->mesh_id != mesh.id() || !recipe_difference(known->recipe, recipe).empty())
    return 0;
  const std::size_t m = known->points.size();
  const bool whole = m >= 2 && m <= fields.size() && known->map_count() == m * (m - 1) &&
                     known->bordered.size() == known->map_count() &&
                     known->open_bins.size() == known->map_count() * recipe.layout.bins &&
                     std::equal(known->points.begin(), known->points.end(), fields.sources.begin());
  return whole ? m : 0;
}

// bilateral_maps, with the maps among the first points taken from `known` (known_prefix).
template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> bilateral_maps_extending(
    const Mesh<Scalar, Index>& mesh, const GeodesicFields<Scalar, Index>& fields,
    const MapOptions& options, const non_deduced<std::vector<Scalar>>* face_property,
    const Execution& execution, const MapSet<Scalar, Index>* known) {
  Status status = check_mesh(mesh, "the mesh");
  if (status) status = check_map_options(options);
  if (status) status = check_orientable(mesh, options);
  if (status) status = check_face_property(mesh, face_property);
  if (status) status = check_fields(mesh, fields, "the fields");
  if (!status) return status;
  const std::size_t n = fields.size();
  if (n < 2)
    return failure(Error::invalid_argument, "bilateral maps need at least 2 points, got ", n);
  auto made =
      empty_map_set<Scalar>(mesh.id(), fields.sources, n * (n - 1),
                            recipe_of(mesh, MapKind::bilateral, options, face_property != nullptr));
  if (!made) return made.status();
  MapSet<Scalar, Index>& maps = *made;
  const std::size_t size = maps.values_per_map();
  const std::vector<Scalar>& property = face_property ? *face_property : mesh.face_areas();
  maps.bordered.assign(maps.map_count(), 0);
  const std::size_t bins = options.bins;
  maps.open_bins.assign(maps.map_count() * bins, 0);
  // The pairs among the first m points are copied; one unordered pair {i, j}, i < j, of the
  // others per work item: both directions share one ROI.
  const std::size_t m = known_prefix(mesh, fields, maps.recipe, known);
  std::vector<std::pair<std::size_t, std::size_t>> unordered;
  unordered.reserve(n * (n - 1) / 2);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j >= m) {
        unordered.push_back({i, j});
        continue;
      }
      for (const auto& [p, q] : {std::pair{i, j}, std::pair{j, i}}) {
        const std::size_t k = maps.pair_index(p, q), was = known->pair_index(p, q);
        std::copy_n(known->map(was), size, maps.values.data() + k * size);
        maps.states[k] = known->states[was];
        maps.bordered[k] = known->bordered[was];
        std::copy_n(known->open_bins.data() + was * bins, bins, maps.open_bins.data() + k * bins);
      }
    }
  }
  const std::size_t pairs = unordered.size();
  std::vector<PairWorkspace<Scalar, Index>> work(worker_count(execution, pairs),
                                                 PairWorkspace<Scalar, Index>(mesh));
  const std::vector<std::pair<Id, Id>> boundary = boundary_edges(mesh);
  const double reach = boundary_reach(options);
  status = parallel_for(pairs, execution, [&](unsigned w, std::size_t item) {
    const auto [i, j] = unordered[item];
    const std::size_t ij = maps.pair_index(i, j), ji = maps.pair_index(j, i);
    bilateral_histograms(mesh, fields, i, j, options, property, work[w],
                         maps.values.data() + ij * size, maps.states[ij],
                         maps.values.data() + ji * size, &maps.states[ji]);
    const bool open =
        open_bins_of(fields, i, j, boundary, reach, bins, maps.open_bins.data() + ij * bins,
                     maps.open_bins.data() + ji * bins);
    maps.bordered[ij] = maps.bordered[ji] = open ? 1 : 0;
  });
  if (!status) return status;
  for (const auto& w : work) {
    if (w.broken_tree != npos) {
      return failure(Error::invalid_argument, "the fields: the predecessors of field ",
                     w.broken_tree, " are not a tree (a walk back does not reach source ",
                     w.broken_tree, ")");
    }
  }
  return std::move(*made);
}

}  // namespace detail

template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> bilateral_maps(
    const Mesh<Scalar, Index>& mesh, const GeodesicFields<Scalar, Index>& fields,
    const MapOptions& options, const detail::non_deduced<std::vector<Scalar>>* face_property,
    const Execution& execution) {
  return detail::bilateral_maps_extending(mesh, fields, options, face_property, execution,
                                          static_cast<const MapSet<Scalar, Index>*>(nullptr));
}

template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> geodesic_maps(
    const Mesh<Scalar, Index>& mesh, const GeodesicFields<Scalar, Index>& fields,
    const GeodesicMapOptions& options,
    const detail::non_deduced<std::vector<Scalar>>* face_property, const Execution& execution) {
  const double scale = options.scale;
  const std::size_t bins = options.bins;
  Status status = detail::check_mesh(mesh, "the mesh");
  if (status) status = detail::check_positive("scale", scale);
  if (status && (bins == 0 || bins > (1u << 20))) {
    status =
        detail::failure(Error::invalid_argument, "bins must be between 1 and 1048576, got ", bins);
  }
  if (status) status = detail::check_face_property(mesh, face_property);
  if (status) status = detail::check_non_negative("radius_reference", options.radius_reference);
  if (status) status = detail::check_fields(mesh, fields, "the fields");
  if (!status) return status;
  const Scalar reference = options.radius_reference > 0
                               ? static_cast<Scalar>(options.radius_reference)
                               : fields.largest_distance();
  const Scalar radius = static_cast<Scalar>(scale) * reference;
  const std::vector<Scalar>& property = face_property ? *face_property : mesh.face_areas();
  MapOptions layout;
  layout.bins = bins;
  MapRecipe recipe =
      detail::recipe_of(mesh, MapKind::single_point, layout, face_property != nullptr);
  recipe.geodesic = options;
  auto made = detail::empty_map_set<Scalar>(mesh.id(), fields.sources, fields.size(), recipe);
  if (!made) return made.status();
  MapSet<Scalar, Index>& maps = *made;
  status = detail::parallel_for(fields.size(), execution, [&](unsigned, std::size_t i) {
    Scalar* out = maps.values.data() + i * bins;
    if (radius > 0) {
      const Scalar* dp = fields.face_distances(i);
      for (std::size_t f = 0; f < fields.face_count; ++f) {
        if (dp[f] <= radius) out[detail::bin_of(dp[f], radius, bins)] += property[f];
      }
    }
    maps.states[i] = detail::normalize(out, bins, MapState::defined);
  });
  if (!status) return status;
  return std::move(*made);
}
