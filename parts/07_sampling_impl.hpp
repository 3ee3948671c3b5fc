// --------------------------------------------------------------------------------------------
// 7. Sampling, definitions
// --------------------------------------------------------------------------------------------
// parts/07_sampling_impl.hpp; the declarations: parts/07_sampling.hpp

namespace detail {

// The first farthest-point sample: the caller's seed (validated, as its canonical vertex), or
// by default (seed < 0) the lowest vertex of the faces of the component with the most area.
template <class Scalar, class Index>
Status first_sample(const Mesh<Scalar, Index>& mesh, long long seed, Id& out) {
  if (seed >= 0) {
    if (static_cast<unsigned long long>(seed) >= mesh.vertex_count()) {
      return failure(Error::index_out_of_range, "seed vertex ", seed,
                     " is out of range: the mesh has ", mesh.vertex_count(), " vertices");
    }
    out = static_cast<Id>(mesh.canonical_vertex(static_cast<Index>(seed)));
    if (mesh.faces_begin(out) == mesh.faces_end(out)) {
      return failure(Error::invalid_argument, "seed vertex ", seed, " is in no face");
    }
    return {};
  }
  std::vector<double> area(mesh.component_count(), 0.0);
  std::vector<Id> lowest(mesh.component_count(), no_id);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::size_t c = mesh.face_component(f);
    area[c] += static_cast<double>(mesh.face_area(f));
    lowest[c] = std::min({lowest[c], mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2)});
  }
  out = lowest[static_cast<std::size_t>(std::max_element(area.begin(), area.end()) - area.begin())];
  return {};
}

// Fills row i of the fields from a finished full run of the solver.
template <class Scalar, class Index>
void store_field(GeodesicSolver<Scalar, Index>& solver, GeodesicFields<Scalar, Index>& fields,
                 std::size_t i) {
  const Mesh<Scalar, Index>& mesh = solver.mesh();
  const std::size_t nv = fields.vertex_count, nf = fields.face_count;
  Scalar* dist = fields.vertex_distance.data() + i * nv;
  Id* pred = fields.predecessor.data() + i * nv;
  for (std::size_t v = 0; v < nv; ++v) {
    dist[v] = solver.distance_id(static_cast<Id>(v));
    pred[v] = solver.predecessor_id(static_cast<Id>(v));
  }
  copy_to_welded(mesh, dist);
  copy_to_welded(mesh, pred);
  Scalar* face = fields.face_distance.data() + i * nf;
  for (std::size_t f = 0; f < nf; ++f) {
    face[f] = face_mean(dist[mesh.corner(f, 0)], dist[mesh.corner(f, 1)], dist[mesh.corner(f, 2)]);
  }
}

// a * b, or false when the product does not fit in std::size_t.
inline bool multiply(std::size_t a, std::size_t b, std::size_t& out) {
  if (a != 0 && b > std::numeric_limits<std::size_t>::max() / a) return false;
  out = a * b;
  return true;
}

template <class Scalar, class Index>
Status check_field_memory(const Mesh<Scalar, Index>& mesh, std::size_t count) {
  const double bytes = static_cast<double>(count) *
                       (static_cast<double>(mesh.vertex_count()) * (sizeof(Scalar) + sizeof(Id)) +
                        static_cast<double>(mesh.face_count()) * sizeof(Scalar));
  if (bytes > static_cast<double>(std::numeric_limits<std::size_t>::max()) / 2) {
    return failure(Error::too_large, count, " distance fields on ", mesh.vertex_count(),
                   " vertices do not fit in memory");
  }
  return {};
}

template <class Scalar, class Index>
GeodesicFields<Scalar, Index> empty_fields(const Mesh<Scalar, Index>& mesh, std::size_t count) {
  GeodesicFields<Scalar, Index> fields;
  fields.mesh_id = mesh.id();
  fields.vertex_count = mesh.vertex_count();
  fields.face_count = mesh.face_count();
  fields.sources.resize(count);
  fields.vertex_distance.resize(count * fields.vertex_count);
  fields.predecessor.resize(count * fields.vertex_count);
  fields.face_distance.resize(count * fields.face_count);
  return fields;
}

inline std::string hex(std::uint64_t value) {
  char buffer[24];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

template <class Scalar, class Index>
std::string mesh_name(const Mesh<Scalar, Index>& mesh) {
  return "mesh " + hex(mesh.id()) + ", " + std::to_string(mesh.vertex_count()) + " vertices";
}

// What every function that takes fields checks first: they were computed on this mesh, and
// (for fields a caller filled) every array has its size, every source and predecessor is a
// vertex, every distance is >= 0 or +inf. `what` names them ("the fields", "the fields of A").
template <class Scalar, class Index>
Status check_field_arrays(const GeodesicFields<Scalar, Index>& fields, const char* what);

template <class Scalar, class Index>
Status check_fields(const Mesh<Scalar, Index>& mesh, const GeodesicFields<Scalar, Index>& fields,
                    const char* what) {
  if (fields.mesh_id != mesh.id() || fields.vertex_count != mesh.vertex_count() ||
      fields.face_count != mesh.face_count()) {
    return failure(Error::invalid_argument, what, " were computed on another mesh (mesh ",
                   hex(fields.mesh_id), ", ", fields.vertex_count,
                   " vertices) than the one given (", mesh_name(mesh), ")");
  }
  return check_field_arrays(fields, what);
}

// The arrays of fields are whole and in range, whatever mesh they belong to.
template <class Scalar, class Index>
Status check_field_arrays(const GeodesicFields<Scalar, Index>& fields, const char* what) {
  const std::size_t n = fields.size(), nv = fields.vertex_count, nf = fields.face_count;
  std::size_t vertex_values = 0, face_values = 0;
  if (!multiply(n, nv, vertex_values) || !multiply(n, nf, face_values) ||
      fields.vertex_distance.size() != vertex_values ||
      fields.predecessor.size() != vertex_values || fields.face_distance.size() != face_values) {
    return failure(Error::invalid_argument, what, " are not whole: ", n, " sources need ", n, " x ",
                   nv, " vertex distances and predecessors and ", n, " x ", nf,
                   " face distances; they have ", fields.vertex_distance.size(), ", ",
                   fields.predecessor.size(), " and ", fields.face_distance.size());
  }
  for (std::size_t i = 0; i < n; ++i) {
    bool in_range;
    if constexpr (std::is_signed<Index>::value) {
      in_range = fields.sources[i] >= 0 && static_cast<unsigned long long>(fields.sources[i]) < nv;
    } else {
      in_range = static_cast<unsigned long long>(fields.sources[i]) < nv;
    }
    if (!in_range) {
      return failure(Error::index_out_of_range, what, ": source ", i, " is vertex ",
                     fields.sources[i], ", but the mesh has ", nv, " vertices");
    }
  }
  auto bad_distance = [](Scalar d) { return !(d >= 0); };  // NaN and negative
  for (std::size_t k = 0; k < vertex_values; ++k) {
    if (bad_distance(fields.vertex_distance[k]) ||
        (fields.predecessor[k] != no_id && fields.predecessor[k] >= nv)) {
      return failure(Error::invalid_argument, what, ": field ", k / nv, " at vertex ", k % nv,
                     " has distance ", fields.vertex_distance[k], " and predecessor ",
                     fields.predecessor[k], " (distances are >= 0 or +inf, predecessors vertices)");
    }
  }
  for (std::size_t k = 0; k < face_values; ++k) {
    if (bad_distance(fields.face_distance[k])) {
      return failure(Error::invalid_argument, what, ": field ", k / nf, " at face ", k % nf,
                     " has distance ", fields.face_distance[k], " (distances are >= 0 or +inf)");
    }
  }
  return {};
}

}  // namespace detail

template <class Scalar, class Index>
Scalar GeodesicFields<Scalar, Index>::largest_distance() const {
  Scalar largest = 0;
  for (const Scalar d : vertex_distance) {
    if (d < detail::infinity<Scalar>() && d > largest) largest = d;
  }
  return largest;
}

template <class Scalar, class Index>
Scalar GeodesicFields<Scalar, Index>::spacing() const {
  Scalar farthest = 0;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    Scalar nearest = detail::infinity<Scalar>();
    for (std::size_t i = 0; i < size(); ++i) nearest = std::min(nearest, distances(i)[v]);
    if (nearest < detail::infinity<Scalar>() && nearest > farthest) farthest = nearest;
  }
  return farthest;
}

template <class Scalar, class Index>
Result<std::vector<Index>> GeodesicFields<Scalar, Index>::path(std::size_t i, Index target) const {
  if (i >= size()) {
    return detail::failure(Error::index_out_of_range, "field ", i, " is out of range: there are ",
                           size(), " fields");
  }
  bool in_range;
  if constexpr (std::is_signed<Index>::value) {
    in_range = target >= 0 && static_cast<unsigned long long>(target) < vertex_count;
  } else {
    in_range = static_cast<unsigned long long>(target) < vertex_count;
  }
  if (!in_range || vertex_distance.size() < (i + 1) * vertex_count ||
      predecessor.size() < (i + 1) * vertex_count) {
    return detail::failure(Error::index_out_of_range, "target vertex ", target,
                           " is out of range: the fields have ", vertex_count, " vertices");
  }
  std::vector<Index> out;
  const Id v = static_cast<Id>(target);
  if (!(distances(i)[v] < detail::infinity<Scalar>())) return out;
  const Id* pred = predecessor.data() + i * vertex_count;
  if (!detail::walk_back(
          v, vertex_count, [pred](Id u) { return pred[u]; }, out)) {
    return detail::failure(Error::invalid_argument, "the predecessors of field ", i,
                           " are not a tree: the walk back from vertex ", target,
                           " does not reach the source");
  }
  std::reverse(out.begin(), out.end());
  return out;
}

template <class Scalar, class Index>
Result<GeodesicFields<Scalar, Index>> geodesic_fields(const Mesh<Scalar, Index>& mesh,
                                                      const std::vector<Index>& points,
                                                      const Execution& execution) {
  Status status = detail::check_mesh(mesh, "the mesh");
  if (status && points.empty())
    status = detail::failure(Error::invalid_argument, "no points were given");
  if (status) status = detail::check_field_memory(mesh, points.size());
  if (!status) return status;
  auto fields = detail::empty_fields(mesh, points.size());
  std::vector<Id> ids(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    status = detail::checked_vertex(mesh, points[i], ("point " + std::to_string(i) + ":").c_str(),
                                    ids[i]);
    if (!status) return status;
    fields.sources[i] = static_cast<Index>(ids[i]);
  }
  std::vector<GeodesicSolver<Scalar, Index>> solvers(detail::worker_count(execution, points.size()),
                                                     GeodesicSolver<Scalar, Index>(mesh));
  status = detail::parallel_for(points.size(), execution, [&](unsigned w, std::size_t i) {
    solvers[w].run_ids(&ids[i], 1, detail::infinity<Scalar>());
    detail::store_field(solvers[w], fields, i);
  });
  if (!status) return status;
  return fields;
}

namespace detail {

// The vertices farthest-point sampling chooses among, by id: those in a face of a connected
// piece of the graph (faces joined by an edge or a vertex: what a search can reach) that holds
// at least `min_component` of the area, and those of the seed's piece.
template <class Scalar, class Index>
std::vector<Id> sampled_vertices(const Mesh<Scalar, Index>& mesh, Id seed, double min_component) {
  UnionFind pieces(mesh.vertex_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    pieces.unite(mesh.corner(f, 0), mesh.corner(f, 1));
    pieces.unite(mesh.corner(f, 0), mesh.corner(f, 2));
  }
  std::vector<double> area(mesh.vertex_count(), 0.0);  // per piece, at its lowest vertex
  double total = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    area[pieces.find(mesh.corner(f, 0))] += static_cast<double>(mesh.face_area(f));
    total += static_cast<double>(mesh.face_area(f));
  }
  const Id seed_piece = pieces.find(seed);
  std::vector<Id> out;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Id id = static_cast<Id>(v);
    if (mesh.faces_begin(id) == mesh.faces_end(id)) continue;  // in no face, or welded away
    const Id piece = pieces.find(id);
    if (piece == seed_piece || (area[piece] > 0 && area[piece] >= min_component * total))
      out.push_back(id);
  }
  return out;
}

// SamplingOptions in range (farthest_point_fields and match check them first).
inline Status check_sampling_options(const SamplingOptions& options) {
  if (!(options.min_component >= 0 && options.min_component <= 1)) {
    return failure(Error::invalid_argument, "min_component must be in [0, 1], got ",
                   options.min_component);
  }
  if (!(options.spacing >= 0 && options.spacing < infinity<double>())) {
    return failure(Error::invalid_argument, "spacing must be a finite distance >= 0, got ",
                   options.spacing);
  }
  return {};
}

// The farthest-point samples themselves. nearest[v] is v's distance to the nearest sample so
// far (+inf on a component without one); each new sample's search is capped by it, so it
// visits only the vertices the sample brings nearer (its Voronoi cell), and those get the
// distances a full search gives, bit for bit. The next sample is the candidate with the
// largest nearest[v] (ties: lowest id); with a spacing, sampling stops early once that is
// within it and there are min_samples. Progress: samples i of `count`.
template <class Scalar, class Index>
Result<std::vector<Index>> farthest_points(const Mesh<Scalar, Index>& mesh, Id seed,
                                           std::size_t count, const SamplingOptions& options,
                                           const std::vector<Id>& candidates,
                                           const Execution& execution) {
  GeodesicSolver<Scalar, Index> solver(mesh);
  std::vector<Scalar> nearest(mesh.vertex_count(), infinity<Scalar>());
  std::vector<Index> samples;
  Id sample = seed;
  for (std::size_t i = 0; i < count; ++i) {
    if (execution.progress && !execution.progress(i, count)) return cancelled();
    samples.push_back(static_cast<Index>(sample));
    solver.run_capped(sample, nearest.data());
    for (const Id v : solver.settled()) nearest[v] = solver.distance_id(v);
    Scalar farthest = -1;
    Id next = no_id;
    for (const Id v : candidates) {
      if (nearest[v] > farthest)
        farthest = nearest[v], next = v;  // ascending ids: ties keep the lower
    }
    const bool spaced = options.spacing > 0 && static_cast<double>(farthest) <= options.spacing;
    if (spaced && (i + 1 >= options.min_samples || !(farthest > 0))) break;
    if (i + 1 < count && !(farthest > 0)) {
      return failure(Error::invalid_argument, "asked for ", count,
                     " samples, but the sampled components have only ", i + 1,
                     " distinct vertices");
    }
    sample = next;
  }
  if (execution.progress && !execution.progress(count, count)) return cancelled();
  return samples;
}

}  // namespace detail

template <class Scalar, class Index>
Result<GeodesicFields<Scalar, Index>> farthest_point_fields(const Mesh<Scalar, Index>& mesh,
                                                            std::size_t count,
                                                            const SamplingOptions& options,
                                                            const Execution& execution) {
  Status status = detail::check_mesh(mesh, "the mesh");
  if (status && count == 0)
    status = detail::failure(Error::invalid_argument, "asked for 0 samples");
  if (status) status = detail::check_sampling_options(options);
  Id seed = 0;
  if (status) status = detail::first_sample(mesh, options.seed, seed);
  if (status) status = detail::check_field_memory(mesh, count);
  if (!status) return status;
  // The samples are the first half of the work, their fields the second.
  auto samples = detail::farthest_points(
      mesh, seed, count, options, detail::sampled_vertices(mesh, seed, options.min_component),
      detail::phase_of(execution, 0, count, 2 * count));
  if (!samples) return samples.status();
  return geodesic_fields(mesh, *samples, detail::phase_of(execution, count, 2 * count, 2 * count));
}
