// --------------------------------------------------------------------------------------------
// 8. Descriptor, definitions
// --------------------------------------------------------------------------------------------
// parts/08_descriptor_impl.hpp; the declarations: parts/08_descriptor.hpp

namespace detail {

inline Status check_map_options(const MapOptions& options) {
  if (static_cast<unsigned>(options.region) > 1) {
    return failure(Error::invalid_argument, "region is ", static_cast<unsigned>(options.region),
                   ", which is neither path nor fuzzy");
  }
  if (options.bins == 0 || options.bins > (1u << 20)) {
    return failure(Error::invalid_argument, "bins must be between 1 and 1048576, got ",
                   options.bins);
  }
  Status status = check_positive("theta", options.theta);
  if (status) status = check_positive("tau", options.tau);
  if (!status) return status;
  if (options.sides != 1 && options.sides != 2) {
    return failure(Error::invalid_argument, "sides must be 1 or 2, got ", options.sides);
  }
  if (options.across == 0 || options.across > 1024) {
    return failure(Error::invalid_argument, "across must be between 1 and 1024, got ",
                   options.across);
  }
  if (options.size() > (1u << 20)) {
    return failure(Error::invalid_argument, "bins x sides x across must be at most 1048576, got ",
                   options.size());
  }
  if (options.sides == 2 && options.region == Region::fuzzy) {
    return failure(
        Error::invalid_argument,
        "sides = 2 needs the path region: the fuzzy region has no path to tell left from right");
  }
  return {};
}

// A face property is a weight, as area is: finite and >= 0 (the maps are its share per bin).
template <class Scalar>
Status check_weight(Scalar value, const char* what, const char* element, std::size_t id) {
  if (std::isfinite(value) && value >= 0) return {};
  return failure(Error::invalid_argument, "the ", what, " of ", element, " ", id, " is ", value,
                 ": a property is a weight, finite and >= 0");
}

template <class Scalar, class Index>
Status check_face_property(const Mesh<Scalar, Index>& mesh, const std::vector<Scalar>* property) {
  if (property == nullptr) return {};
  if (property->size() != mesh.face_count()) {
    return failure(Error::invalid_argument, "the face property has ", property->size(),
                   " values for ", mesh.face_count(), " faces (use face_property_from_faces)");
  }
  for (std::size_t f = 0; f < property->size(); ++f) {
    Status status = check_weight((*property)[f], "face property", "face", mesh.input_face(f));
    if (!status) return status;
  }
  return {};
}

// Oriented maps tell left from right by the surface's normals, which a seam contradicts.
template <class Scalar, class Index>
Status check_orientable(const Mesh<Scalar, Index>& mesh, const MapOptions& options) {
  if (options.sides == 2 && mesh.report().orientation_seams > 0) {
    return failure(Error::non_orientable, "sides = 2 needs an orientable surface: the mesh has ",
                   mesh.report().orientation_seams,
                   " orientation seams (NonOrientablePolicy::seam); use sides = 1");
  }
  return {};
}

// The vertices of the path from q back to source i in i's shortest-path tree; false when the
// predecessors of a caller's fields are not a tree.
template <class Scalar, class Index>
bool path_from_tree(const GeodesicFields<Scalar, Index>& fields, std::size_t i, Id q,
                    std::vector<Id>& path) {
  path.clear();
  const Id* pred = fields.predecessor.data() + i * fields.vertex_count;
  return walk_back(
      q, fields.vertex_count, [pred](Id u) { return pred[u]; }, path);
}

// True when (i, j) and (j, i) search around the same path (p's tree and q's tree agree),
// so one search serves both directions.
template <class Scalar, class Index>
bool same_path(const GeodesicFields<Scalar, Index>& fields, std::size_t i, std::size_t j,
               std::vector<Id>& path_ij, std::vector<Id>& path_ji) {
  const bool trees = path_from_tree(fields, i, static_cast<Id>(fields.sources[j]), path_ij) &&
                     path_from_tree(fields, j, static_cast<Id>(fields.sources[i]), path_ji);
  return trees && path_ij.size() == path_ji.size() &&
         std::equal(path_ij.begin(), path_ij.end(), path_ji.rbegin());
}

// Whether the map of an ordered pair is defined, from p, q and delta = d_p(q).
inline MapState pair_state(Id p, Id q, double delta) {
  if (p == q) return MapState::same_point;
  if (!(delta < infinity<double>())) return MapState::unreachable;
  if (!(delta > 0)) return MapState::same_point;
  return MapState::defined;
}

// bins equal intervals of d over [0, delta]; d = delta falls in the last.
template <class Scalar>
std::size_t bin_of(Scalar d, Scalar delta, std::size_t bins) {
  return std::min(static_cast<std::size_t>(d / delta * static_cast<Scalar>(bins)), bins - 1);
}

// The faces one ordered pair keeps, by its own delta, and the bin of each. The filter (Figure
// 6 b) and the region, within theta * delta of the path (Figure 2) or with
// |d_p + d_q - delta| / delta < tau (Figure 3, eq. 1). d_p is the distance from the pair's
// first point.
template <class Scalar>
struct RoiTest {
  RoiTest(Scalar pair_delta, const MapOptions& options)
      : delta(pair_delta),
        width(static_cast<Scalar>(options.theta) * pair_delta),
        tau(static_cast<Scalar>(options.tau)),
        fuzzy(options.region == Region::fuzzy),
        along(options.bins),
        sides(options.sides),
        across(options.across) {}
  bool accepts(Scalar dp, Scalar dq, Scalar to_path) const {
    if (!(dp <= delta && dq <= delta)) return false;
    return fuzzy ? std::abs(dp + dq - delta) / delta < tau : to_path <= width;
  }
  // The bin of an accepted face: ((along * sides) + side) * across + across bin, where the
  // across bin splits the distance to the path (or the fuzzy excess) into `across` intervals.
  std::size_t bin(Scalar dp, Scalar dq, Scalar to_path, std::size_t side) const {
    const std::size_t a = bin_of(dp, delta, along);
    if (sides == 1 && across == 1) return a;  // the paper's layout
    const Scalar spread = fuzzy ? static_cast<Scalar>(across) * (dp + dq - delta) / (tau * delta)
                                : static_cast<Scalar>(across) * to_path / width;
    const std::size_t c =
        spread > 0 ? static_cast<std::size_t>(std::min(spread, static_cast<Scalar>(across - 1)))
                   : 0;
    return (a * sides + side) * across + c;
  }
  Scalar delta, width, tau;
  bool fuzzy;
  std::size_t along, sides, across;
};

// Sums the property into bins and divides by the total (paper Section 3, "normalization").
template <class Scalar>
MapState normalize(Scalar* bins, std::size_t count, MapState state) {
  if (state != MapState::defined) {
    std::fill(bins, bins + count, Scalar(0));
    return state;
  }
  Scalar total = 0;
  for (std::size_t k = 0; k < count; ++k) total += bins[k];
  if (!(total != 0) || !std::isfinite(total)) {
    std::fill(bins, bins + count, Scalar(0));
    return MapState::empty_region;
  }
  for (std::size_t k = 0; k < count; ++k) bins[k] /= total;
  return MapState::defined;
}

using Vec3 = std::array<double, 3>;
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// A vertex's position in the mesh's frame (Mesh::unit()), where the side tests and the dense
// map's probes compute: relative, so neither the mesh's scale nor its distance from the
// origin costs them precision.
template <class Scalar, class Index>
Vec3 frame_point(const Mesh<Scalar, Index>& mesh, Id v) {
  const auto x = mesh.frame_position(static_cast<Index>(v));
  return {static_cast<double>(x[0]), static_cast<double>(x[1]), static_cast<double>(x[2])};
}

// The sides of a directed path (MapOptions::sides = 2; conventions in section 7):
// per path vertex u_i its position and the direction n(u_i) x t_i that points to the left.
struct PathSides {
  std::vector<Vec3> origin, left;

  // `path` runs from the target back to the source, as path_from_tree gives it: u_i is
  // path[k - i].
  template <class Scalar, class Index>
  void prepare(const Mesh<Scalar, Index>& mesh, const std::vector<Id>& path) {
    const std::size_t k = path.size() - 1;
    origin.resize(path.size());
    left.resize(path.size());
    for (std::size_t i = 0; i <= k; ++i) origin[i] = frame_point(mesh, path[k - i]);
    for (std::size_t i = 0; i <= k; ++i) {
      const Vec3& ahead = origin[std::min(i + 1, k)];
      const Vec3& behind = origin[i > 0 ? i - 1 : 0];
      const Vec3 tangent = {ahead[0] - behind[0], ahead[1] - behind[1], ahead[2] - behind[2]};
      const auto n = mesh.vertex_normal(static_cast<Index>(path[k - i]));
      left[i] =
          cross({static_cast<double>(n[0]), static_cast<double>(n[1]), static_cast<double>(n[2])},
                tangent);
    }
  }

  // 0 (left) or 1 (right) for a face whose corners the labelled search has settled, at
  // distances d[0..2] from the path.
  // The choices are arithmetic, not branches: which way they go is a coin toss per face.
  template <class Scalar, class Index>
  std::size_t side(const Mesh<Scalar, Index>& mesh, const GeodesicSolver<Scalar, Index>& solver,
                   Id f, const Scalar* d) const {
    const Id l[3] = {solver.label_id(mesh.corner(f, 0)), solver.label_id(mesh.corner(f, 1)),
                     solver.label_id(mesh.corner(f, 2))};
    auto before = [&](std::size_t a, std::size_t b) {
      return (d[a] < d[b]) | ((d[a] == d[b]) & (l[a] < l[b]));
    };
    const std::size_t first = static_cast<std::size_t>(before(1, 0));
    const std::size_t reference = first + (2 - first) * static_cast<std::size_t>(before(2, first));
    const Vec3& x = origin[l[reference]];
    const Vec3& toward = left[l[reference]];
    const auto centroid = mesh.frame_centroid(f);
    double s = 0;
    for (std::size_t k = 0; k < 3; ++k) s += toward[k] * (static_cast<double>(centroid[k]) - x[k]);
    return static_cast<std::size_t>(!(s > 0));
  }
};

// Per-thread scratch for the pair loop: the solver and buffers that warm pairs reuse.
template <class Scalar, class Index>
struct PairWorkspace {
  explicit PairWorkspace(const Mesh<Scalar, Index>& mesh) : solver(mesh) {}
  GeodesicSolver<Scalar, Index> solver;
  std::vector<Id> path, reverse_path, labels, faces, candidates;
  PathSides sides;
  std::size_t broken_tree = npos;  // a field whose predecessors are not a tree (caller-filled)
};

// The faces that pass `keep`, in storage order, into the front of `out`; returns how many.
// One sequential sweep, and no branch per face: a branch mispredicts along the ragged edge
// of a region (measured 1.18x on the fuzzy maps).
template <class Keep>
std::size_t select_faces(std::size_t face_count, std::vector<Id>& out, Keep&& keep) {
  out.resize(face_count);
  std::size_t count = 0;
  for (std::size_t f = 0; f < face_count; ++f) {
    out[count] = static_cast<Id>(f);
    count += static_cast<std::size_t>(keep(f));
  }
  return count;
}

// The region search, one function per region (paper Section 3, Figures 2, 3 and 6). Each
// calls visit(face, distance to the path, side) for every face that can be in the ROI of a
// pair around sources i and j whose delta is at most `delta` - a superset, which each
// direction then tests with its own delta (RoiTest). One search serves (p, q) and (q, p)
// when they share a path: the distances to the path do not depend on delta, and searching to
// the larger delta's width settles everything the smaller one needs.

// Fuzzy region: a face of either direction's region has d_p + d_q < (1 + tau) delta; the
// slack covers rounding, so this only drops faces no direction keeps. Sweeping the face
// arrays in storage order beats walking a nearest-first face order, which reads d_p and d_q
// out of order (measured 1.8x).
template <class Scalar, class Index, class Visit>
void fuzzy_region_faces(const GeodesicFields<Scalar, Index>& fields, std::size_t i, std::size_t j,
                        const MapOptions& options, Scalar delta, PairWorkspace<Scalar, Index>& work,
                        Visit&& visit) {
  const Scalar* dp = fields.face_distances(i);
  const Scalar* dq = fields.face_distances(j);
  const Scalar sum_bound =
      (Scalar(1) + static_cast<Scalar>(options.tau)) * delta * (Scalar(1) + Scalar(1e-6));
  const std::size_t count = select_faces(fields.face_count, work.faces, [&](std::size_t f) {
    return (dp[f] <= delta) & (dq[f] <= delta) & (dp[f] + dq[f] < sum_bound);  // & : no branch
  });
  for (std::size_t k = 0; k < count; ++k) visit(work.faces[k], Scalar(0), std::size_t{0});
}

// Path region (Figure 2): distance to the shortest path, by a multi-source search from its
// vertices, settled first out to the region width w. A face with corner mean <= w has a
// corner within w, so faces with a settled corner are the only candidates. With sides = 2
// the search labels every vertex with its nearest path vertex (PathSides).
template <class Scalar, class Index, class Visit>
void path_region_faces(const Mesh<Scalar, Index>& mesh, const GeodesicFields<Scalar, Index>& fields,
                       std::size_t i, std::size_t j, const MapOptions& options, Scalar delta,
                       PairWorkspace<Scalar, Index>& work, Visit&& visit) {
  const Scalar* dp = fields.face_distances(i);
  const Scalar* dq = fields.face_distances(j);
  GeodesicSolver<Scalar, Index>& solver = work.solver;
  if (!path_from_tree(fields, i, static_cast<Id>(fields.sources[j]), work.path)) {
    work.broken_tree = i;  // reported by the caller; the map is not used
    return;
  }
  const Scalar width = static_cast<Scalar>(options.theta) * delta;
  const bool oriented = options.sides == 2;
  if (oriented) {
    const std::size_t k = work.path.size() - 1;  // path[m] is u_{k - m}
    work.labels.resize(work.path.size());
    for (std::size_t m = 0; m <= k; ++m) work.labels[m] = static_cast<Id>(k - m);
    work.sides.prepare(mesh, work.path);
  }
  solver.run_ids(work.path.data(), work.path.size(), width,
                 oriented ? work.labels.data() : nullptr);
  auto emit = [&](Id f, const Scalar* d) {
    visit(f, face_mean(d[0], d[1], d[2]),
          oriented ? work.sides.side(mesh, solver, f, d) : std::size_t{0});
  };
  // Faces whose corners are all settled are final now; the others wait in `candidates`.
  // Such a face's unsettled corner c (distance > w) matters only if the face could still
  // have mean <= w: then d(c) <= 3w - (the other corners), and d(c) <= d(x) + |xc| for each
  // settled corner x. Settling out to the largest such need makes every corner that can
  // matter exact, so the search bound never changes the result.
  // The faces are swept in storage order, filter (Figure 6 b) first: sequential reads of d_p
  // and d_q cost less than walking the stars of the settled vertices (measured 1.35x).
  std::vector<Id>& faces = work.faces;
  const std::size_t count = select_faces(
      fields.face_count, faces, [&](std::size_t f) { return (dp[f] <= delta) & (dq[f] <= delta); });
  std::vector<Id>& candidates = work.candidates;
  candidates.clear();
  Scalar reach = width;
  for (std::size_t n = 0; n < count; ++n) {
    const Id f = faces[n];
    const Id c0 = mesh.corner(f, 0), c1 = mesh.corner(f, 1), c2 = mesh.corner(f, 2);
    if (!solver.is_settled(c0) && !solver.is_settled(c1) && !solver.is_settled(c2)) continue;
    const Scalar d0 = solver.distance_id(c0), d1 = solver.distance_id(c1),
                 d2 = solver.distance_id(c2);
    const Scalar mean = face_mean(d0, d1, d2);
    if (mean < infinity<Scalar>()) {  // every corner settled: final
      const Scalar d[3] = {d0, d1, d2};
      if (mean <= width) emit(f, d);
      continue;
    }
    Scalar known = 0, unsettled = 0;
    for (const Scalar d : {d0, d1, d2}) {
      if (d < infinity<Scalar>())
        known += d;
      else
        unsettled += 1;
    }
    candidates.push_back(f);
    for (int k = 0; k < 3; ++k) {
      const Id c = mesh.corner(f, k);
      if (solver.is_settled(c)) continue;
      Scalar need = Scalar(3) * width - known - (unsettled - Scalar(1)) * width;
      // The face's two edges at corner k: half-edges 3f+k (k -> k+1) and 3f+k-1 (k-1 -> k).
      const Id out = static_cast<Id>(3 * std::size_t{f} + static_cast<std::size_t>(k));
      const Id in = static_cast<Id>(3 * std::size_t{f} + static_cast<std::size_t>((k + 2) % 3));
      const Id after = mesh.corner(f, (k + 1) % 3), before = mesh.corner(f, (k + 2) % 3);
      if (solver.is_settled(after))
        need = std::min(need, solver.distance_id(after) + mesh.edge_length(mesh.edge_of(out)));
      if (solver.is_settled(before))
        need = std::min(need, solver.distance_id(before) + mesh.edge_length(mesh.edge_of(in)));
      reach = std::max(reach, need);
    }
  }
  if (reach > width) solver.extend(reach);
  for (const Id f : candidates) {
    const Scalar d[3] = {solver.distance_id(mesh.corner(f, 0)),
                         solver.distance_id(mesh.corner(f, 1)),
                         solver.distance_id(mesh.corner(f, 2))};
    if (face_mean(d[0], d[1], d[2]) <= width) emit(f, d);
  }
}

template <class Scalar, class Index, class Visit>
void for_each_region_face(const Mesh<Scalar, Index>& mesh,
                          const GeodesicFields<Scalar, Index>& fields, std::size_t i, std::size_t j,
                          const MapOptions& options, Scalar delta,
                          PairWorkspace<Scalar, Index>& work, Visit&& visit) {
  if (options.region == Region::fuzzy) {
    fuzzy_region_faces(fields, i, j, options, delta, work, visit);
  } else {
    path_region_faces(mesh, fields, i, j, options, delta, work, visit);
  }
}

// The maps of (i, j) into out_ij and, when given, of (j, i) into out_ji: from one region
// search when the two share a path (always, for the fuzzy region), else from one each. A
// shared search serves (j, i) with its sides swapped: its path runs the other way.
template <class Scalar, class Index>
void bilateral_histograms(const Mesh<Scalar, Index>& mesh,
                          const GeodesicFields<Scalar, Index>& fields, std::size_t i, std::size_t j,
                          const MapOptions& options, const std::vector<Scalar>& property,
                          PairWorkspace<Scalar, Index>& work, Scalar* out_ij, MapState& state_ij,
                          Scalar* out_ji, MapState* state_ji) {
  const std::size_t size = options.size();
  const Scalar* di = fields.face_distances(i);
  const Scalar* dj = fields.face_distances(j);
  const Id p = static_cast<Id>(fields.sources[i]), q = static_cast<Id>(fields.sources[j]);
  const Scalar delta_ij = fields.distances(i)[q], delta_ji = fields.distances(j)[p];
  const RoiTest<Scalar> test_ij(delta_ij, options), test_ji(delta_ji, options);
  std::fill(out_ij, out_ij + size, Scalar(0));
  if (out_ji != nullptr) std::fill(out_ji, out_ji + size, Scalar(0));
  state_ij = pair_state(p, q, static_cast<double>(delta_ij));
  MapState reverse = out_ji ? pair_state(q, p, static_cast<double>(delta_ji)) : MapState::defined;
  const bool shared =
      out_ji != nullptr && state_ij == MapState::defined && reverse == MapState::defined &&
      (options.region == Region::fuzzy || same_path(fields, i, j, work.path, work.reverse_path));
  const std::size_t flip = options.sides - 1;  // 1 - side swaps the sides; 0 - 0 keeps the one side
  if (state_ij == MapState::defined) {
    for_each_region_face(
        mesh, fields, i, j, options, shared ? std::max(delta_ij, delta_ji) : delta_ij, work,
        [&](Id f, Scalar to_path, std::size_t side) {
          // The test is symmetric in p and q: with equal deltas one answer serves both.
          const bool in_ij = test_ij.accepts(di[f], dj[f], to_path);
          const bool in_ji =
              shared && (delta_ij == delta_ji ? in_ij : test_ji.accepts(dj[f], di[f], to_path));
          if (in_ij) out_ij[test_ij.bin(di[f], dj[f], to_path, side)] += property[f];
          if (in_ji) out_ji[test_ji.bin(dj[f], di[f], to_path, flip - side)] += property[f];
        });
  }
  state_ij = normalize(out_ij, size, state_ij);
  if (out_ji == nullptr) return;
  if (!shared && reverse == MapState::defined) {
    for_each_region_face(mesh, fields, j, i, options, delta_ji, work,
                         [&](Id f, Scalar to_path, std::size_t side) {
                           if (test_ji.accepts(dj[f], di[f], to_path))
                             out_ji[test_ji.bin(dj[f], di[f], to_path, side)] += property[f];
                         });
  }
  *state_ji = normalize(out_ji, size, reverse);
}

template <class Scalar, class Index>
Result<GeodesicFields<Scalar, Index>> pair_fields(const Mesh<Scalar, Index>& mesh, Index p,
                                                  Index q) {
  Id checked = 0;
  Status status = checked_vertex(mesh, p, "p", checked);
  if (status) status = checked_vertex(mesh, q, "q", checked);
  if (!status) return status;
  return geodesic_fields(mesh, std::vector<Index>{p, q});
}

}  // namespace detail

template <class Scalar, class Index>
Result<std::vector<Scalar>> face_property_from_faces(const Mesh<Scalar, Index>& mesh,
                                                     const Scalar* per_input_face,
                                                     std::size_t count) {
  if (Status status = detail::check_mesh(mesh, "the mesh"); !status) return status;
  if (count != mesh.report().input_faces || per_input_face == nullptr) {
    return detail::failure(Error::invalid_argument, "the face property has ", count,
                           " values, but the mesh was built from ", mesh.report().input_faces,
                           " faces");
  }
  std::vector<Scalar> out(mesh.face_count());
  for (std::size_t f = 0; f < out.size(); ++f) {
    out[f] = per_input_face[mesh.input_face(f)];
    Status status = detail::check_weight(out[f], "face property", "face", mesh.input_face(f));
    if (!status) return status;
  }
  return out;
}

template <class Scalar, class Index>
Result<std::vector<Scalar>> face_property_from_vertices(const Mesh<Scalar, Index>& mesh,
                                                        const Scalar* per_vertex,
                                                        std::size_t count) {
  if (Status status = detail::check_mesh(mesh, "the mesh"); !status) return status;
  if (count != mesh.vertex_count() || per_vertex == nullptr) {
    return detail::failure(Error::invalid_argument, "the vertex property has ", count,
                           " values, but the mesh has ", mesh.vertex_count(), " vertices");
  }
  for (std::size_t v = 0; v < count; ++v) {
    Status status = detail::check_weight(per_vertex[v], "vertex property", "vertex", v);
    if (!status) return status;
  }
  return face_values(mesh, std::vector<Scalar>(per_vertex, per_vertex + count));
}

template <class Scalar, class Index>
Result<Map<Scalar>> pair_map(const Mesh<Scalar, Index>& mesh, Index p, Index q,
                             const MapOptions& options,
                             const detail::non_deduced<std::vector<Scalar>>* face_property) {
  Status status = detail::check_mesh(mesh, "the mesh");
  if (status) status = detail::check_map_options(options);
  if (status) status = detail::check_orientable(mesh, options);
  if (status) status = detail::check_face_property(mesh, face_property);
  if (!status) return status;
  auto fields = detail::pair_fields(mesh, p, q);
  if (!fields) return fields.status();
  detail::PairWorkspace<Scalar, Index> work(mesh);
  Map<Scalar> out;
  out.values.resize(options.size());
  detail::bilateral_histograms(
      mesh, *fields, 0, 1, options, face_property ? *face_property : mesh.face_areas(), work,
      out.values.data(), out.state, static_cast<Scalar*>(nullptr), nullptr);
  return out;
}

template <class Scalar, class Index>
Result<RegionOfInterest<Scalar, Index>> pair_region(const Mesh<Scalar, Index>& mesh, Index p,
                                                    Index q, const MapOptions& options) {
  Status status = detail::check_mesh(mesh, "the mesh");
  if (status) status = detail::check_map_options(options);
  if (status) status = detail::check_orientable(mesh, options);
  if (!status) return status;
  auto fields = detail::pair_fields(mesh, p, q);
  if (!fields) return fields.status();
  detail::PairWorkspace<Scalar, Index> work(mesh);
  RegionOfInterest<Scalar, Index> roi;
  roi.delta = fields->distances(0)[static_cast<std::size_t>(fields->sources[1])];
  const Scalar* dp = fields->face_distances(0);
  const Scalar* dq = fields->face_distances(1);
  roi.state =
      detail::pair_state(static_cast<Id>(fields->sources[0]), static_cast<Id>(fields->sources[1]),
                         static_cast<double>(roi.delta));
  const detail::RoiTest<Scalar> test(roi.delta, options);
  if (roi.state == MapState::defined) {
    detail::for_each_region_face(
        mesh, *fields, 0, 1, options, roi.delta, work, [&](Id f, Scalar to_path, std::size_t side) {
          if (!test.accepts(dp[f], dq[f], to_path)) return;
          roi.faces.push_back(mesh.input_face(f));
          roi.face_bins.push_back(
              static_cast<std::uint32_t>(test.bin(dp[f], dq[f], to_path, side)));
        });
  }
  if (roi.state == MapState::defined && roi.faces.empty()) roi.state = MapState::empty_region;
  if (roi.state != MapState::unreachable) roi.path = *fields->path(0, fields->sources[1]);
  return roi;
}
