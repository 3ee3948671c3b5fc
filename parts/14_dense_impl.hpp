// --------------------------------------------------------------------------------------------
// 14. Dense correspondence, definitions
// --------------------------------------------------------------------------------------------
// parts/14_dense_impl.hpp; the declarations: parts/14_dense.hpp

namespace detail {

// The distance fields of a set of landmark vertices, vertex by vertex: row v holds v's
// distances to every landmark, so the search reads one vertex's row at a time. Stored as
// float, whatever the scalar: the map compares them in L1, where float's 24 bits are ample,
// at half the memory of double (fields of 100 landmarks on 10^6 vertices take 400 MB). In
// the mesh's frame (distances over Mesh::unit()), so that float holds them at any scale; the
// map needs only their ratios between the meshes.
struct LandmarkFields {
  std::size_t landmarks = 0;
  std::vector<float> values;  // vertex_count x landmarks (+inf: unreachable)
  const float* row(std::size_t v) const { return values.data() + v * landmarks; }
};

// Fields of `width` landmarks on the mesh's vertices, all +inf, or an error if they cannot fit.
inline Result<LandmarkFields> empty_fields(std::size_t vertices, std::size_t width) {
  std::size_t values = 0;
  if (!multiply(vertices, width, values) || values > std::numeric_limits<std::size_t>::max() / 8) {
    return failure(Error::too_large, width, " landmark fields on ", vertices,
                   " vertices do not fit in memory");
  }
  LandmarkFields out;
  out.landmarks = width;
  out.values.assign(values, std::numeric_limits<float>::infinity());
  return out;
}

// Columns first, first + 1, ... of `out` from one Dijkstra per source, on execution.threads;
// welded-away vertices then take their canonical's whole row.
template <class Scalar, class Index>
Status fill_fields(const Mesh<Scalar, Index>& mesh, const std::vector<Id>& sources,
                   std::size_t first, const Execution& execution, LandmarkFields& out) {
  const std::size_t l = out.landmarks;
  std::vector<GeodesicSolver<Scalar, Index>> solvers(worker_count(execution, sources.size()),
                                                     GeodesicSolver<Scalar, Index>(mesh));
  Status status = parallel_for(sources.size(), execution, [&](unsigned w, std::size_t i) {
    GeodesicSolver<Scalar, Index>& solver = solvers[w];
    solver.run_ids(&sources[i], 1, infinity<Scalar>());
    for (const Id v : solver.settled())
      out.values[v * l + first + i] =
          static_cast<float>(static_cast<double>(solver.distance_id(v)) / mesh.unit());
  });
  if (!status) return status;
  for (const auto& [vertex, canonical] : mesh.welded()) {
    std::copy(out.row(canonical), out.row(canonical) + l, out.values.data() + vertex * l);
  }
  return {};
}

// Landmarks: vertex pairs (on A, on B), internal ids, with their fields on both meshes.
struct Landmarks {
  std::vector<Id> a, b;
  LandmarkFields on_a, on_b;
  std::size_t size() const noexcept { return a.size(); }
  float distance_a(std::size_t i, std::size_t j) const { return on_a.row(a[j])[i]; }
  float distance_b(std::size_t i, std::size_t j) const { return on_b.row(b[j])[i]; }
};

// `marks` and the landmarks (a, b) more: the others' fields are copied into wider rows, and
// only the new ones' computed (with no `marks`, the landmarks (a, b) alone). Progress: A's
// fields, then B's, each half of the scale.
template <class Scalar, class Index>
Result<Landmarks> add_landmarks(const Mesh<Scalar, Index>& mesh_a,
                                const Mesh<Scalar, Index>& mesh_b, const Landmarks& marks,
                                const std::vector<Id>& a, const std::vector<Id>& b,
                                const Execution& execution) {
  Landmarks out;
  out.a = marks.a;
  out.a.insert(out.a.end(), a.begin(), a.end());
  out.b = marks.b;
  out.b.insert(out.b.end(), b.begin(), b.end());
  std::size_t half = 0;
  for (auto [mesh, sources, old, to] : {std::make_tuple(&mesh_a, &a, &marks.on_a, &out.on_a),
                                        std::make_tuple(&mesh_b, &b, &marks.on_b, &out.on_b)}) {
    const Execution phase = phase_of(execution, 500 * half, 500 * (half + 1), 1000);
    ++half;
    auto made = empty_fields(mesh->vertex_count(), old->landmarks + sources->size());
    if (!made) return made.status();
    *to = std::move(*made);
    for (std::size_t v = 0; old->landmarks > 0 && v < mesh->vertex_count(); ++v)
      std::copy(old->row(v), old->row(v) + old->landmarks, to->values.data() + v * to->landmarks);
    if (Status status = fill_fields(*mesh, *sources, old->landmarks, phase, *to); !status)
      return status;
  }
  return out;
}

// The landmarks `kept` (ascending indices into `marks`), their fields' columns moved left in
// place: the rows only shrink, so no second copy of the fields is ever held.
inline Landmarks select_landmarks(Landmarks marks, const std::vector<std::size_t>& kept) {
  BILATERAL_MAP_ASSERT(std::is_sorted(kept.begin(), kept.end()));
  for (std::size_t k = 0; k < kept.size(); ++k) {
    marks.a[k] = marks.a[kept[k]];
    marks.b[k] = marks.b[kept[k]];
  }
  marks.a.resize(kept.size());
  marks.b.resize(kept.size());
  for (LandmarkFields* fields : {&marks.on_a, &marks.on_b}) {
    const std::size_t width = fields->landmarks;
    const std::size_t n = width ? fields->values.size() / width : 0;
    // Entry (v, k) moves to v * |kept| + k, never after where it was read (v * width + kept[k]).
    for (std::size_t v = 0; v < n; ++v)
      for (std::size_t k = 0; k < kept.size(); ++k)
        fields->values[v * kept.size() + k] = fields->values[v * width + kept[k]];
    fields->landmarks = kept.size();
    fields->values.resize(n * kept.size());
  }
  return marks;
}

// The median ratio d_B / d_A over the landmark pairs with finite, positive distances (0 if none).
inline double landmark_scale(const Landmarks& marks, const std::vector<std::size_t>& among) {
  std::vector<double> ratios;
  for (std::size_t x = 0; x < among.size(); ++x) {
    for (std::size_t y = x + 1; y < among.size(); ++y) {
      const double da = marks.distance_a(among[x], among[y]),
                   db = marks.distance_b(among[x], among[y]);
      if (da > 0 && db > 0 && std::isfinite(da) && std::isfinite(db)) ratios.push_back(db / da);
    }
  }
  return median_of(ratios, 0.0);
}

// Drops, one at a time, the landmark that agrees with the smallest share of the others (ties:
// the later one), until every one left agrees with `agreement` of the others.
inline std::vector<std::size_t> agreeing(const Landmarks& marks, const DenseOptions& options) {
  const std::size_t n = marks.size();
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), std::size_t{0});
  const double s = landmark_scale(marks, all);
  // Only landmarks on one piece of A compare: another piece is at no distance to disagree
  // with (a part in two pieces keeps the landmarks of both).
  std::vector<char> agree(n * n, 0), compared(n * n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const double da = s * marks.distance_a(i, j), db = marks.distance_b(i, j);
      compared[i * n + j] = i != j && std::isfinite(da);
      agree[i * n + j] = compared[i * n + j] && std::isfinite(db) &&
                         std::abs(da - db) <= options.tolerance * std::max(da, db);
    }
  }
  std::vector<char> kept(n, 1);
  for (std::size_t left = n; left > 1; --left) {
    std::size_t worst = n;
    double worst_share = 2;
    for (std::size_t i = 0; i < n; ++i) {
      if (!kept[i]) continue;
      std::size_t count = 0, others = 0;
      for (std::size_t j = 0; j < n; ++j) {
        count += static_cast<std::size_t>(kept[j] && agree[i * n + j]);
        others += static_cast<std::size_t>(kept[j] && compared[i * n + j]);
      }
      const double share = others ? static_cast<double>(count) / static_cast<double>(others) : 1.0;
      if (share <= worst_share) {
        worst_share = share;
        worst = i;
      }
    }
    if (worst_share >= options.agreement) break;
    kept[worst] = 0;
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (kept[i]) out.push_back(i);
  }
  return out;
}

// Orientation of landmarks, intrinsically: at landmark x, the directions of the shortest paths
// to two others j and k turn one way about the surface normal; a map that keeps orientation
// keeps that turn at x's image, and a mirrored landmark (a left foot matched to the right one)
// reverses it for most pairs (j, k), near or far. Distances cannot see this (a mirror keeps
// them), which is why the landmarks that agree on distances are tested again here.

template <class Scalar, class Index>
Vec3 unit_normal(const Mesh<Scalar, Index>& mesh, Id v) {
  const auto n = mesh.vertex_normal(static_cast<Index>(v));
  const double length = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
  if (!(length > 0)) return {0, 0, 0};
  return {n[0] / length, n[1] / length, n[2] / length};
}

// The direction from vertex x towards landmark j in the tangent plane at x: down j's distance
// field (each step to the neighbour nearest to j) for `length` (half the way at most),
// normalised (zero at j itself). A length, not a count of steps: on a finer mesh a few steps
// are a shorter probe, which the graph's few directions and any noise of the surface then
// turn more, until a mirrored landmark no longer reads as one.
template <class Scalar, class Index>
Vec3 direction_to(const Mesh<Scalar, Index>& mesh, const LandmarkFields& fields, Id x,
                  std::size_t j, const Vec3& normal, double length) {
  const float stop =
      fields.row(x)[j] - static_cast<float>(std::min(length, 0.5 * fields.row(x)[j]));
  Id at = x;
  while (fields.row(at)[j] > stop) {
    Id next = at;
    float lowest = fields.row(at)[j];
    for (const auto *arc = mesh.arcs_begin(at), *end = mesh.arcs_end(at); arc != end; ++arc) {
      if (fields.row(arc->to)[j] < lowest) lowest = fields.row(arc->to)[j], next = arc->to;
    }
    if (next == at) break;
    at = next;
  }
  const Vec3 from = frame_point(mesh, x), to = frame_point(mesh, at);
  Vec3 d{to[0] - from[0], to[1] - from[1], to[2] - from[2]};
  const double along = d[0] * normal[0] + d[1] * normal[1] + d[2] * normal[2];
  for (std::size_t axis = 0; axis < 3; ++axis) d[axis] -= along * normal[axis];
  const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (norm > 0) {
    for (double& c : d) c /= norm;
  }
  return d;
}

// Per landmark of `among`, the share of pairs of the others whose turn at it is the same on
// both surfaces (pairs at a clear angle on both: |sin| >= 0.25), or 0.5 with none.
template <class Scalar, class Index>
std::vector<double> turn_agreement(const Mesh<Scalar, Index>& mesh_a,
                                   const Mesh<Scalar, Index>& mesh_b, const Landmarks& marks,
                                   const std::vector<std::size_t>& among) {
  const std::size_t n = among.size();
  std::vector<double> share(n, 0.5);
  std::vector<Vec3> on_a(n), on_b(n);
  // The probe: 5% of the surface's scale, a third of the spacing of 40 landmarks spread over
  // it, and about 4 edges of a 5,000-vertex mesh.
  const double probe_a = 0.05 * std::sqrt(static_cast<double>(mesh_a.total_area())) / mesh_a.unit(),
               probe_b = 0.05 * std::sqrt(static_cast<double>(mesh_b.total_area())) / mesh_b.unit();
  for (std::size_t x = 0; x < n; ++x) {
    const std::size_t i = among[x];
    const Vec3 normal_a = unit_normal(mesh_a, marks.a[i]),
               normal_b = unit_normal(mesh_b, marks.b[i]);
    for (std::size_t y = 0; y < n; ++y) {
      on_a[y] = y == x ? Vec3{0, 0, 0}
                       : direction_to(mesh_a, marks.on_a, marks.a[i], among[y], normal_a, probe_a);
      on_b[y] = y == x ? Vec3{0, 0, 0}
                       : direction_to(mesh_b, marks.on_b, marks.b[i], among[y], normal_b, probe_b);
    }
    auto sine = [](const Vec3& p, const Vec3& q, const Vec3& normal) {
      const Vec3 c = cross(p, q);
      return c[0] * normal[0] + c[1] * normal[1] + c[2] * normal[2];
    };
    std::size_t same = 0, counted = 0;
    for (std::size_t y = 0; y < n; ++y) {
      for (std::size_t z = y + 1; z < n; ++z) {
        const double sa = sine(on_a[y], on_a[z], normal_a), sb = sine(on_b[y], on_b[z], normal_b);
        if (std::abs(sa) < 0.25 || std::abs(sb) < 0.25) continue;
        ++counted;
        same += static_cast<std::size_t>((sa > 0) == (sb > 0));
      }
    }
    if (counted > 0) share[x] = static_cast<double>(same) / static_cast<double>(counted);
  }
  return share;
}

// Of the landmarks `among`, those that keep the orientation of the majority (with `mirror`) or
// of the surfaces (without): twice, the landmarks whose pairs mostly turn the other way are
// dropped, the second time judged by the landmarks left. A mirror image is followed when
// allowed, never mixed in.
template <class Scalar, class Index>
std::vector<std::size_t> one_orientation(const Mesh<Scalar, Index>& mesh_a,
                                         const Mesh<Scalar, Index>& mesh_b, const Landmarks& marks,
                                         std::vector<std::size_t> among, bool mirror) {
  bool mirrored = false;
  for (int pass = 0; pass < 2 && among.size() >= 4; ++pass) {
    const std::vector<double> share = turn_agreement(mesh_a, mesh_b, marks, among);
    if (pass == 0 && mirror) {
      const auto kept_turn =
          std::count_if(share.begin(), share.end(), [](double v) { return v >= 0.5; });
      mirrored = 2 * static_cast<std::size_t>(kept_turn) < share.size();
    }
    std::vector<std::size_t> kept;
    for (std::size_t x = 0; x < among.size(); ++x) {
      if (mirrored ? share[x] <= 0.5 : share[x] >= 0.5) kept.push_back(among[x]);
    }
    among = std::move(kept);
  }
  return among;
}

// A map of A's vertices (internal ids) onto B's: per vertex its best vertex of B (no_id where
// none: another component) and the residual there, L1 over the sum of its own distances.
struct VertexMap {
  std::vector<Id> image;
  std::vector<double> residual;
  // Per vertex, its surface point on B (locate_on_faces): a face (no_id: no image) and the
  // weights of its corners.
  std::vector<Id> face;
  std::vector<std::array<double, 3>> weights;
};

// The cost of vertex w of B for a vertex of A: L1 between the vertex's scaled distances to
// its nearest landmarks (`x`, at columns `columns`) and w's distances to their images.
inline double landmark_cost(const LandmarkFields& on_b, std::size_t w,
                            const std::vector<std::size_t>& columns, const std::vector<double>& x) {
  const float* row = on_b.row(w);
  double sum = 0;
  for (std::size_t k = 0; k < columns.size(); ++k) sum += std::abs(x[k] - double(row[columns[k]]));
  return sum;
}

// The vertex's description: its `nearest` landmarks on A (all, with 0) and its distances to
// them times the scale; false when it reaches none.
inline bool describe_vertex(const LandmarkFields& on_a, std::size_t v, std::size_t nearest,
                            double scale, std::vector<std::size_t>& columns, std::vector<double>& x,
                            double& mass) {
  const float* row = on_a.row(v);
  columns.clear();
  for (std::size_t i = 0; i < on_a.landmarks; ++i) {
    if (std::isfinite(row[i])) columns.push_back(i);
  }
  if (columns.empty()) return false;
  const std::size_t k = nearest == 0 ? columns.size() : std::min(nearest, columns.size());
  std::partial_sort(
      columns.begin(), columns.begin() + static_cast<std::ptrdiff_t>(k), columns.end(),
      [row](std::size_t i, std::size_t j) { return row[i] != row[j] ? row[i] < row[j] : i < j; });
  columns.resize(k);
  x.resize(k);
  mass = 0;
  for (std::size_t j = 0; j < k; ++j) mass += x[j] = scale * double(row[columns[j]]);
  return mass > 0;
}

// Downhill on B's graph from `start`: to the neighbour of least cost while one is lower
// (ties: the first arc), to a local minimum. Returns it and fills its cost.
template <class Scalar, class Index, class Cost>
Id descend(const Mesh<Scalar, Index>& mesh_b, Id start, Cost&& cost, double& best) {
  Id at = start;
  best = cost(at);
  for (;;) {
    Id next = at;
    double lowest = best;
    for (const auto *arc = mesh_b.arcs_begin(at), *end = mesh_b.arcs_end(at); arc != end; ++arc) {
      const double c = cost(arc->to);
      if (c < lowest) lowest = c, next = arc->to;
    }
    if (next == at) {
      // A local minimum of the 1-ring: the 2-ring, once, before giving up.
      for (const auto *arc = mesh_b.arcs_begin(at), *end = mesh_b.arcs_end(at); arc != end; ++arc) {
        for (const auto *arc2 = mesh_b.arcs_begin(arc->to), *end2 = mesh_b.arcs_end(arc->to);
             arc2 != end2; ++arc2) {
          const double c = cost(arc2->to);
          if (c < lowest) lowest = c, next = arc2->to;
        }
      }
      if (next == at) return at;
    }
    at = next;
    best = lowest;
  }
}

// The point of triangle (y0, y1, y2) nearest to x (vectors of n values), as weights of the
// corners, and its squared distance: the unconstrained least-squares point if it lies inside,
// else the nearest point of the three sides.
inline std::pair<std::array<double, 3>, double> nearest_on_triangle(
    const double* x, const double* y0, const double* y1, const double* y2, std::size_t n) {
  double uu = 0, ut = 0, tt = 0, ur = 0, tr = 0;  // u = y1 - y0, t = y2 - y0, r = x - y0
  for (std::size_t i = 0; i < n; ++i) {
    const double u = y1[i] - y0[i], t = y2[i] - y0[i], r = x[i] - y0[i];
    uu += u * u, ut += u * t, tt += t * t, ur += u * r, tr += t * r;
  }
  // Candidates as the weights of (y0, y1, y2): the three sides, then the inside point.
  auto clamp01 = [](double v) { return std::min(1.0, std::max(0.0, v)); };
  const double a = clamp01(uu > 0 ? ur / uu : 0), b = clamp01(tt > 0 ? tr / tt : 0);
  const double side = uu - 2 * ut + tt;  // side y1-y2: y1 + c (y2 - y1)
  const double c = clamp01(side > 0 ? (tr - ur - ut + uu) / side : 0);
  std::array<std::array<double, 3>, 4> candidates = {
      {{1 - a, a, 0}, {1 - b, 0, b}, {0, 1 - c, c}, {1 - a, a, 0}}};
  const double det = uu * tt - ut * ut;
  if (det > 0) {
    const double ia = (tt * ur - ut * tr) / det, ib = (uu * tr - ut * ur) / det;
    if (ia >= 0 && ib >= 0 && ia + ib <= 1) candidates[3] = {std::max(0.0, 1 - ia - ib), ia, ib};
  }
  std::pair<std::array<double, 3>, double> best{{1, 0, 0}, infinity<double>()};
  for (const auto& w : candidates) {
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = x[i] - (w[0] * y0[i] + w[1] * y1[i] + w[2] * y2[i]);
      sum += d * d;
    }
    if (sum < best.second) best = {w, sum};
  }
  return best;
}

// Surface points: of the faces of B around vertex w, the point whose interpolated distances to
// the vertex's nearest landmarks are nearest (least squares) to the vertex's.
template <class Scalar, class Index>
void locate_on_faces(const Mesh<Scalar, Index>& mesh_b, const Landmarks& marks,
                     const std::vector<std::size_t>& columns, const std::vector<double>& x, Id w,
                     std::vector<double>& y, Id& face, std::array<double, 3>& weights) {
  const std::size_t n = columns.size();
  y.resize(3 * n);
  double best = infinity<double>();
  for (const Id* f = mesh_b.faces_begin(w); f != mesh_b.faces_end(w); ++f) {
    bool finite = true;
    for (int k = 0; k < 3; ++k) {
      const float* row = marks.on_b.row(mesh_b.corner(*f, k));
      for (std::size_t i = 0; i < n; ++i) {
        y[static_cast<std::size_t>(k) * n + i] = row[columns[i]];
        finite = finite && std::isfinite(row[columns[i]]);
      }
    }
    if (!finite) continue;
    const auto [b, d] = nearest_on_triangle(x.data(), y.data(), y.data() + n, y.data() + 2 * n, n);
    if (d < best) {
      best = d, face = *f, weights = b;
    }
  }
}

// Places vertices of A on B, one at a time, into `out`: each at the vertex w of B of least
// landmark cost (a vertex of B that a landmark does not reach, on another component, costs
// +inf), and a matched one also on a face of B. Each worker has its own scratch.
template <class Scalar, class Index>
class VertexPlacer {
 public:
  struct Scratch {
    std::vector<std::size_t> columns;
    std::vector<double> x, y;
  };
  VertexPlacer(const Mesh<Scalar, Index>& mesh_b, const Landmarks& marks, double scale,
               const DenseOptions& options, VertexMap& out)
      : mesh_b_(mesh_b), marks_(marks), scale_(scale), options_(options), out_(out) {}

  // Search::exact: every vertex of B.
  void place_exact(std::size_t v, Scratch& s) const {
    double mass = 0;
    if (!describe_vertex(marks_.on_a, v, options_.nearest, scale_, s.columns, s.x, mass)) return;
    double best = infinity<double>();
    Id at = no_id;
    for (std::size_t w = 0; w < mesh_b_.vertex_count(); ++w) {
      const double c = landmark_cost(marks_.on_b, w, s.columns, s.x);
      if (c < best) best = c, at = static_cast<Id>(w);
    }
    finish(v, at, best, mass, s);
  }
  // Search::local: walks of B's graph from `seeds`, the images of placed neighbours, if any,
  // then the cell landmark's. The first walk starts from the cheapest of the neighbours'
  // images (from the landmark's when none is placed), a second from the landmark's only when
  // the first leaves the vertex unsure of its place.
  void place_local(std::size_t v, const std::vector<Id>& seeds, Scratch& s) const {
    double mass = 0;
    if (!describe_vertex(marks_.on_a, v, options_.nearest, scale_, s.columns, s.x, mass)) return;
    auto cost = [&](std::size_t w) { return landmark_cost(marks_.on_b, w, s.columns, s.x); };
    const Id landmark = seeds.back();
    Id first = seeds.front();
    double first_cost = cost(first);
    for (std::size_t k = 1; k + 1 < seeds.size(); ++k) {
      const double c = cost(seeds[k]);
      if (c < first_cost) first_cost = c, first = seeds[k];
    }
    double best = infinity<double>();
    Id at = no_id;
    for (const Id seed : {first, landmark}) {
      double c = 0;
      const Id found = descend(mesh_b_, seed, cost, c);
      if (c < best) best = c, at = found;
      if (first == landmark || best / mass <= 0.5 * options_.unmatched) break;
    }
    finish(v, at, best, mass, s);
  }

 private:
  void finish(std::size_t v, Id at, double best, double mass, Scratch& s) const {
    out_.image[v] = at;
    out_.residual[v] = at == no_id ? infinity<double>() : best / mass;
    // A vertex above `unmatched` needs its surface point only if fill_part may keep it.
    if (at != no_id && (options_.fill_part || out_.residual[v] <= options_.unmatched))
      locate_on_faces(mesh_b_, marks_, s.columns, s.x, at, s.y, out_.face[v], out_.weights[v]);
  }
  const Mesh<Scalar, Index>& mesh_b_;
  const Landmarks& marks_;
  double scale_;
  const DenseOptions& options_;
  VertexMap& out_;
};

// Search::local's order: one search from every landmark of A, in whose tree each vertex's
// parent is nearer to the landmarks; per landmark, its cell (the vertices whose root it is), in
// the order the search settled them, so a vertex comes after its parent. `cell` gets each
// vertex's landmark (npos: unreached).
template <class Scalar, class Index>
std::vector<std::vector<Id>> landmark_cells(const Mesh<Scalar, Index>& mesh_a,
                                            const Landmarks& marks,
                                            std::vector<std::size_t>& cell) {
  GeodesicSolver<Scalar, Index> solver(mesh_a);
  solver.run_ids(marks.a.data(), marks.size(), infinity<Scalar>());
  cell.assign(mesh_a.vertex_count(), npos);
  std::vector<std::vector<Id>> cells(marks.size());
  for (std::size_t i = 0; i < marks.size(); ++i) {
    if (cell[marks.a[i]] == npos) cell[marks.a[i]] = i;
  }
  for (const Id v : solver.settled()) {
    const Id parent = solver.predecessor_id(v);
    if (parent != no_id) cell[v] = cell[parent];
    cells[cell[v]].push_back(v);
  }
  return cells;
}

// Every vertex of A, by Search::exact (each against all of B, in blocks over the threads) or
// Search::local (walks, outward from the landmarks; the cells of the landmarks in parallel).
template <class Scalar, class Index>
Result<VertexMap> map_vertices(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                               const Landmarks& marks, double scale, const DenseOptions& options,
                               const Execution& execution) {
  const std::size_t na = mesh_a.vertex_count();
  VertexMap out;
  out.image.assign(na, no_id);
  out.residual.assign(na, infinity<double>());
  out.face.assign(na, no_id);
  out.weights.assign(na, {1, 0, 0});
  const VertexPlacer<Scalar, Index> placer(mesh_b, marks, scale, options, out);
  using Scratch = typename VertexPlacer<Scalar, Index>::Scratch;
  Status status;
  if (options.search == Search::exact) {
    status = parallel_for((na + 255) / 256, execution, [&](unsigned, std::size_t block) {
      Scratch scratch;
      for (std::size_t v = 256 * block; v < std::min(na, 256 * block + 256); ++v)
        placer.place_exact(v, scratch);
    });
  } else {
    std::vector<std::size_t> cell;
    const std::vector<std::vector<Id>> cells = landmark_cells(mesh_a, marks, cell);
    status = parallel_for(marks.size(), execution, [&](unsigned, std::size_t i) {
      Scratch scratch;
      std::vector<Id> seeds;
      for (const Id v : cells[i]) {
        // The images of its neighbours placed already in this cell (its parent's among them),
        // then the cell's landmark's.
        seeds.clear();
        for (const auto *arc = mesh_a.arcs_begin(v), *end = mesh_a.arcs_end(v); arc != end; ++arc) {
          if (cell[arc->to] == i && out.image[arc->to] != no_id)
            seeds.push_back(out.image[arc->to]);
        }
        seeds.push_back(marks.b[i]);
        placer.place_local(v, seeds, scratch);
      }
    });
  }
  if (!status) return status;
  copy_to_welded(mesh_a, out.image.data());
  copy_to_welded(mesh_a, out.residual.data());
  copy_to_welded(mesh_a, out.face.data());
  copy_to_welded(mesh_a, out.weights.data());
  return out;
}

// Per landmark cell (the faces of A whose first corner is nearest to it) and over all of A, the
// share of area whose image turns over on B: the triangle of a face's three surface points,
// against B's normals at its corners' images. Surface points, not vertices: a vertex rounded
// to a neighbour of its true image turns a small face over without anything being mirrored.
// Faces with a corner whose residual is above `unmatched` count in neither, nor do faces whose
// image is degenerate (smaller than a tenth of the face's area times the scale squared).
struct Turned {
  double share = 0;
  std::vector<double> cell_share, cell_area;
};

template <class Scalar, class Index>
Vec3 surface_point(const Mesh<Scalar, Index>& mesh_b, const VertexMap& map, Id v) {
  Vec3 p{0, 0, 0};
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec3 corner = frame_point(mesh_b, mesh_b.corner(map.face[v], static_cast<int>(k)));
    for (std::size_t axis = 0; axis < 3; ++axis) p[axis] += map.weights[v][k] * corner[axis];
  }
  return p;
}

// A face's image on B, the triangle p (points of B, in its frame) whose corners lie on or near
// B's vertices `images`: its normal (the cross product of its edges, twice its area long) and
// that normal against the sum of B's vertex normals there, negative where the image turns over.
struct ImageFacing {
  Vec3 normal;
  double det = 0;
};

template <class Scalar, class Index>
ImageFacing image_facing(const Mesh<Scalar, Index>& mesh_b, const Vec3 (&p)[3],
                         const Id (&images)[3]) {
  Vec3 normal{0, 0, 0};
  for (const Id v : images) {
    const auto n = mesh_b.vertex_normal(static_cast<Index>(v));
    for (std::size_t axis = 0; axis < 3; ++axis) normal[axis] += double(n[axis]);
  }
  ImageFacing out;
  out.normal = cross({p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]},
                     {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]});
  const Vec3& e = out.normal;
  out.det = e[0] * normal[0] + e[1] * normal[1] + e[2] * normal[2];
  return out;
}

template <class Scalar, class Index>
Turned turned_over(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                   const Landmarks& marks, const VertexMap& map, double scale, double unmatched) {
  Turned out;
  auto placed = [&](Id v) { return map.face[v] != no_id && map.residual[v] <= unmatched; };
  out.cell_share.assign(marks.size(), 0);
  out.cell_area.assign(marks.size(), 0);
  double turned = 0, total = 0;
  for (std::size_t f = 0; f < mesh_a.face_count(); ++f) {
    const Id c[3] = {mesh_a.corner(f, 0), mesh_a.corner(f, 1), mesh_a.corner(f, 2)};
    if (!placed(c[0]) || !placed(c[1]) || !placed(c[2])) continue;
    const Vec3 p[3] = {surface_point(mesh_b, map, c[0]), surface_point(mesh_b, map, c[1]),
                       surface_point(mesh_b, map, c[2])};
    const Id images[3] = {map.image[c[0]], map.image[c[1]], map.image[c[2]]};
    const ImageFacing facing = image_facing(mesh_b, p, images);
    const Vec3& e = facing.normal;
    // In the frames, as the landmark fields' scale is: A's area over its unit squared.
    const double area = static_cast<double>(mesh_a.face_area(f)) / (mesh_a.unit() * mesh_a.unit());
    if (0.5 * std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) < 0.1 * scale * scale * area)
      continue;
    const double det = facing.det;
    const float* row = marks.on_a.row(c[0]);
    const std::size_t cell =
        static_cast<std::size_t>(std::min_element(row, row + marks.size()) - row);
    total += area;
    out.cell_area[cell] += area;
    if (det < 0) {
      turned += area;
      out.cell_share[cell] += area;
    }
  }
  for (std::size_t i = 0; i < marks.size(); ++i) {
    if (out.cell_area[i] > 0) out.cell_share[i] /= out.cell_area[i];
  }
  out.share = total > 0 ? turned / total : 0;
  return out;
}

inline Status check_dense_options(const DenseOptions& o) {
  if (!(o.top > 0 && o.top <= 1))
    return failure(Error::invalid_argument, "top must be in (0, 1], got ", o.top);
  if (Status status = check_positive("tolerance", o.tolerance); !status) return status;
  if (!(o.agreement > 0 && o.agreement <= 1))
    return failure(Error::invalid_argument, "agreement must be in (0, 1], got ", o.agreement);
  if (!(o.unmatched > 0) || std::isnan(o.unmatched))
    return failure(Error::invalid_argument, "unmatched must be > 0, got ", o.unmatched);
  if (o.nearest > 1024)
    return failure(Error::invalid_argument, "nearest must be at most 1024, got ", o.nearest);
  if (o.rounds > 100)
    return failure(Error::invalid_argument, "rounds must be at most 100, got ", o.rounds);
  if (static_cast<unsigned>(o.search) > 1) {
    return failure(Error::invalid_argument, "search is ", static_cast<unsigned>(o.search),
                   ", which is neither local nor exact");
  }
  return {};
}

// The landmarks offered by the matches, best first: the first `top` share, each vertex of A
// and of B once (a later match of either is skipped), in range.
template <class Scalar, class Index>
Status offered_landmarks(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                         const std::vector<Match<Scalar, Index>>& matches, double top,
                         std::vector<Id>& a, std::vector<Id>& b) {
  if (matches.empty())
    return failure(Error::invalid_argument,
                   "dense correspondence needs matches: the match list is empty");
  const std::size_t taken = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(top * static_cast<double>(matches.size()) - 1e-9)));
  std::vector<char> used_a(mesh_a.vertex_count(), 0), used_b(mesh_b.vertex_count(), 0);
  for (std::size_t k = 0; k < std::min(taken, matches.size()); ++k) {
    Id va = 0, vb = 0;
    Status status =
        checked_vertex(mesh_a, matches[k].a, ("match " + std::to_string(k) + ": A").c_str(), va);
    if (status) {
      status =
          checked_vertex(mesh_b, matches[k].b, ("match " + std::to_string(k) + ": B").c_str(), vb);
    }
    if (!status) return status;
    if (used_a[va] || used_b[vb]) continue;
    used_a[va] = used_b[vb] = 1;
    a.push_back(va);
    b.push_back(vb);
  }
  return {};
}

// The landmarks kept of `marks`: those that agree on distances and orientation; when fewer than
// 3 do, all of them, and `enough` is false (the map is then flagged). The scale goes to
// `scale`.
template <class Scalar, class Index>
std::vector<std::size_t> kept_landmarks(const Mesh<Scalar, Index>& mesh_a,
                                        const Mesh<Scalar, Index>& mesh_b, const Landmarks& marks,
                                        const DenseOptions& options, double& scale, bool& enough) {
  std::vector<std::size_t> kept =
      one_orientation(mesh_a, mesh_b, marks, agreeing(marks, options), options.mirror);
  enough = kept.size() >= 3;
  if (!enough) {
    kept.resize(marks.size());
    std::iota(kept.begin(), kept.end(), std::size_t{0});
  }
  scale = landmark_scale(marks, kept);
  if (!(scale > 0) || !std::isfinite(scale)) scale = 1;
  return kept;
}

// The mean residual of `map` measured with the landmarks `marks` (residuals capped at 1, so a
// few vertices far off do not outweigh the rest).
inline double residual_against(const Landmarks& marks, const VertexMap& map, double scale,
                               const DenseOptions& options) {
  std::vector<std::size_t> columns;
  std::vector<double> x;
  double total = 0;
  std::size_t counted = 0;
  for (std::size_t v = 0; v < map.image.size(); ++v) {
    double mass = 0;
    if (map.image[v] == no_id ||
        !describe_vertex(marks.on_a, v, options.nearest, scale, columns, x, mass))
      continue;
    const double r = landmark_cost(marks.on_b, map.image[v], columns, x) / mass;
    if (std::isfinite(r)) total += std::min(r, 1.0), ++counted;
  }
  return counted ? total / static_cast<double>(counted) : infinity<double>();
}

// The map of `marks`: vertices, their surface points, the share turned over.
template <class Scalar, class Index>
Result<VertexMap> placed_map(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                             const Landmarks& marks, double scale, const DenseOptions& options,
                             const Execution& execution, Turned& turned) {
  auto map = map_vertices(mesh_a, mesh_b, marks, scale, options, execution);
  if (!map) return map.status();
  turned = turned_over(mesh_a, mesh_b, marks, *map, scale, options.unmatched);
  return map;
}

// The map of `marks` (all kept already), with its orientation test: without `mirror`, the
// landmarks whose cells turn over are dropped and the map made once more. Progress: each map
// half of the scale.
template <class Scalar, class Index>
Result<VertexMap> oriented_map(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                               Landmarks& marks, double scale, const DenseOptions& options,
                               const Execution& execution, Turned& turned) {
  auto map =
      placed_map(mesh_a, mesh_b, marks, scale, options, phase_of(execution, 0, 500, 1000), turned);
  if (!map || options.mirror) return map;
  std::vector<std::size_t> upright;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    if (!(turned.cell_share[i] > 0.5)) upright.push_back(i);
  }
  if (upright.size() == marks.size() || upright.size() < 3) return map;
  marks = select_landmarks(std::move(marks), upright);
  return placed_map(mesh_a, mesh_b, marks, scale, options, phase_of(execution, 500, 1000, 1000),
                    turned);
}

// Matches are of these meshes, A -> B (Matches::mesh_a, mesh_b): the first thing a function
// that takes matches with meshes checks.
template <class Scalar, class Index>
Status check_matches_of(const Matches<Scalar, Index>& matches, const Mesh<Scalar, Index>& mesh_a,
                        const Mesh<Scalar, Index>& mesh_b) {
  if (matches.mesh_a == mesh_a.id() && matches.mesh_b == mesh_b.id()) return {};
  if (matches.mesh_a == mesh_b.id() && matches.mesh_b == mesh_a.id()) {
    return failure(Error::invalid_argument, "the matches are of B -> A (mesh ", hex(matches.mesh_a),
                   " -> mesh ", hex(matches.mesh_b),
                   "): pass the meshes the other way, or match A -> B");
  }
  return failure(Error::invalid_argument, "the matches are of other meshes (mesh ",
                 hex(matches.mesh_a), " -> mesh ", hex(matches.mesh_b), ") than the ones given (",
                 mesh_name(mesh_a), " -> ", mesh_name(mesh_b),
                 "); matches made on proxies go through lift_matches first");
}

// A proxy's mesh is built and names a full vertex for each of its vertices.
template <class Scalar, class Index>
Status check_proxy(const Proxy<Scalar, Index>& proxy, const char* shape) {
  const std::string what = std::string("the proxy of ") + shape;
  if (Status status = check_mesh(proxy.mesh, what.c_str()); !status) return status;
  if (proxy.full_vertex.size() != proxy.mesh.vertex_count()) {
    return failure(Error::invalid_argument, what, " has ", proxy.mesh.vertex_count(),
                   " vertices and ", proxy.full_vertex.size(), " entries of full_vertex; one each");
  }
  return {};
}

// One pass of the dense map: of the landmarks offered, those that agree on distances and
// orientation (all of them when fewer than 3 do: `enough` is then false), and the map they
// make, with its orientation test.
struct DensePass {
  Landmarks marks;
  VertexMap map;
  Turned turned;
  double scale = 1;
  std::size_t agreed = 0;  // landmarks that agreed, before the orientation test of the map
  bool enough = false;
};

template <class Scalar, class Index>
Result<DensePass> dense_pass(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                             Landmarks offered, const DenseOptions& options,
                             const Execution& execution) {
  DensePass pass;
  const std::vector<std::size_t> kept =
      kept_landmarks(mesh_a, mesh_b, offered, options, pass.scale, pass.enough);
  pass.agreed = kept.size();
  pass.marks = select_landmarks(std::move(offered), kept);
  auto map = oriented_map(mesh_a, mesh_b, pass.marks, pass.scale, options, execution, pass.turned);
  if (!map) return map.status();
  pass.map = std::move(*map);
  return pass;
}

// The next round's landmarks: of A's farthest points samples[begin, end), those whose images
// are confident and that are not landmarks already, with their images.
inline void confident_points(const DensePass& pass, const std::vector<Id>& samples,
                             std::size_t begin, std::size_t end, const DenseOptions& options,
                             std::vector<Id>& add_a, std::vector<Id>& add_b) {
  const VertexMap& map = pass.map;
  for (std::size_t k = begin; k < end; ++k) {
    const Id v = samples[k];
    if (map.image[v] == no_id || !(map.residual[v] <= 0.5 * options.unmatched)) continue;
    if (std::find(pass.marks.a.begin(), pass.marks.a.end(), v) != pass.marks.a.end()) continue;
    add_a.push_back(v);
    add_b.push_back(map.image[v]);
  }
}

// Refinement: round r adds the next refine_points farthest points of A (the samples of a
// farthest-point sampling come in rounds of refine_points) whose images are confident, and is
// kept while the residual falls. A round is judged against the first landmarks (the
// matches'), not its own: more landmarks nearer to each vertex change what its own residual
// measures. They are set aside only once a round replaces them, and the kept map's residual is
// carried from round to round. Returns the rounds kept; `pass` becomes the last kept one's.
// Progress: each round one step of `execution`'s scale of `options.rounds` steps.
template <class Scalar, class Index>
Result<std::size_t> landmark_rounds(const Mesh<Scalar, Index>& mesh_a,
                                    const Mesh<Scalar, Index>& mesh_b, const DenseOptions& options,
                                    const Execution& execution, DensePass& pass) {
  std::vector<Id> samples;
  const std::size_t count = std::min(options.refine_points * options.rounds, mesh_a.vertex_count());
  Id seed = 0;
  if (count > 0 && first_sample(mesh_a, -1, seed)) {
    const std::vector<Id> candidates =
        sampled_vertices(mesh_a, seed, SamplingOptions{}.min_component);
    auto found = farthest_points(mesh_a, seed, count, SamplingOptions{}, candidates, Execution{});
    if (found) {  // fewer distinct vertices: no refinement
      for (const Index v : *found) samples.push_back(static_cast<Id>(v));
    }
  }
  Landmarks first;
  bool replaced = false;
  double residual = infinity<double>();
  std::size_t rounds = 0;
  for (std::size_t round = 0; round < options.rounds; ++round) {
    const std::size_t begin = round * options.refine_points;
    const std::size_t end = std::min(samples.size(), begin + options.refine_points);
    std::vector<Id> add_a, add_b;
    confident_points(pass, samples, begin, end, options, add_a, add_b);
    if (add_a.empty()) break;
    if (round == 0) residual = residual_against(pass.marks, pass.map, pass.scale, options);
    const Execution step = phase_of(execution, round, round + 1, options.rounds);
    auto grown =
        add_landmarks(mesh_a, mesh_b, pass.marks, add_a, add_b, phase_of(step, 0, 500, 1000));
    if (!grown) return grown.status();
    auto next =
        dense_pass(mesh_a, mesh_b, std::move(*grown), options, phase_of(step, 500, 1000, 1000));
    if (!next) return next.status();
    const double next_residual =
        residual_against(replaced ? first : pass.marks, next->map, next->scale, options);
    if (!(next_residual < residual)) break;  // no better: keep the previous map
    if (!replaced) first = std::move(pass.marks), replaced = true;
    residual = next_residual;
    const std::size_t agreed = pass.agreed;
    const bool enough = pass.enough;
    pass = std::move(*next);
    pass.agreed = agreed, pass.enough = enough;  // the matches' agreement is what is reported
    rounds = round + 1;
  }
  return rounds;
}

// A and B cover about as much surface when A's share of B's area is within [whole_share,
// 1 / whole_share].
inline constexpr double whole_share = 0.85;

// s^2 area(A) / area(B), s the map's scale, d_B / d_A (1 when unknown): the share of B's area
// that A's image covers when A is a part of B (above 1 when B is a part of A).
template <class Scalar, class Index>
double scaled_share(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b, double scale) {
  const double s = scale > 0 ? scale : 1.0;
  return s * s * static_cast<double>(a.total_area()) / static_cast<double>(b.total_area());
}

// A's share of B's area: scaled_share only where the shapes are at different scales (s outside
// [0.8, 1.25]), area(A) / area(B) otherwise: on a part, the landmarks' paths run around its cuts
// and holes, and s comes out 0.87-1.19 on every 4th TOSCA pair (complete, cut or holed), whose
// shapes are at one scale.
template <class Scalar, class Index>
double share_of_b(const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b, double scale) {
  const bool one_scale = !(scale > 0) || (scale >= 0.8 && scale <= 1.25);
  return one_scale ? static_cast<double>(a.total_area() / b.total_area())
                   : scaled_share(a, b, scale);
}

// The caller's view of a pass: vertices of A with a confidence >= 0 mapped, and with
// DenseOptions::fill_part on a part of B the others that have an image too (confidence 0);
// the rest unmatched; the surface points when asked for; how far to trust the map.
template <class Scalar, class Index>
DenseCorrespondence<Scalar, Index> dense_result(const Mesh<Scalar, Index>& mesh_a,
                                                const Mesh<Scalar, Index>& mesh_b,
                                                const DensePass& pass, std::size_t offered,
                                                std::size_t rounds, const DenseOptions& options) {
  using Out = DenseCorrespondence<Scalar, Index>;
  Out out;
  const VertexMap& map = pass.map;
  const std::size_t na = mesh_a.vertex_count();
  out.image.assign(na, Out::unmatched);
  out.confidence.assign(na, Scalar(0));
  out.face.assign(options.surface_points ? na : 0, Out::no_face);
  out.barycentric.assign(options.surface_points ? na : 0, {0, 0, 0});
  out.scale = static_cast<Scalar>(pass.scale * mesh_b.unit() / mesh_a.unit());  // the frames'
                                                                                // ratio out
  const bool fill = options.fill_part &&
                    share_of_b(mesh_a, mesh_b, static_cast<double>(out.scale)) <= 1 / whole_share;
  for (std::size_t v = 0; v < na; ++v) {
    const double share = 1 - map.residual[v] / options.unmatched;
    if (map.image[v] == no_id || !(share >= 0 || fill)) continue;
    out.image[v] = static_cast<Index>(map.image[v]);
    out.confidence[v] = static_cast<Scalar>(std::max(share, 0.0));
    if (options.surface_points && map.face[v] != no_id) {
      // The caller's triangle, its corners in the caller's order: a face the build turned
      // over has its corners 1 and 2 swapped.
      const Id f = map.face[v];
      const bool turned = mesh_b.face_turned(f);
      out.face[v] = mesh_b.input_face(f);
      out.barycentric[v] = {static_cast<Scalar>(map.weights[v][0]),
                            static_cast<Scalar>(map.weights[v][turned ? 2 : 1]),
                            static_cast<Scalar>(map.weights[v][turned ? 1 : 2])};
    }
  }
  for (std::size_t i = 0; i < pass.marks.size(); ++i)
    out.landmarks.push_back(
        {static_cast<Index>(pass.marks.a[i]), static_cast<Index>(pass.marks.b[i])});
  out.rounds = rounds;
  out.offered = offered;
  out.agreed = pass.enough ? pass.agreed : 0;
  out.turned_over = static_cast<Scalar>(pass.turned.share);
  out.low_confidence = !pass.enough || (!options.mirror && pass.turned.share > 0.5);
  return out;
}

}  // namespace detail

template <class Scalar, class Index>
Result<DenseCorrespondence<Scalar, Index>> dense_correspondence(
    const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
    const Matches<Scalar, Index>& matches, const DenseOptions& options,
    const Execution& execution) {
  Status status = detail::check_mesh(mesh_a, "mesh A");
  if (status) status = detail::check_mesh(mesh_b, "mesh B");
  if (status) status = detail::check_dense_options(options);
  if (status) status = detail::check_matches_of(matches, mesh_a, mesh_b);
  std::vector<Id> on_a, on_b;
  if (status) status = detail::offered_landmarks(mesh_a, mesh_b, matches, options.top, on_a, on_b);
  if (!status) return status;
  // Progress, in steps of 1000: the first landmarks' fields, their map, then each round.
  const std::size_t total = 1000 * (2 + options.rounds);
  auto all = detail::add_landmarks(mesh_a, mesh_b, detail::Landmarks{}, on_a, on_b,
                                   detail::phase_of(execution, 0, 1000, total));
  if (!all) return all.status();
  auto pass = detail::dense_pass(mesh_a, mesh_b, std::move(*all), options,
                                 detail::phase_of(execution, 1000, 2000, total));
  if (!pass) return pass.status();
  auto rounds = detail::landmark_rounds(mesh_a, mesh_b, options,
                                        detail::phase_of(execution, 2000, total, total), *pass);
  if (!rounds) return rounds.status();
  if (execution.progress && !execution.progress(total, total)) return detail::cancelled();
  return detail::dense_result(mesh_a, mesh_b, *pass, on_a.size(), *rounds, options);
}

template <class Scalar, class Index>
Result<Matches<Scalar, Index>> lift_matches(const Matches<Scalar, Index>& matches,
                                            const Proxy<Scalar, Index>& proxy_a,
                                            const Mesh<Scalar, Index>& full_a,
                                            const Proxy<Scalar, Index>& proxy_b,
                                            const Mesh<Scalar, Index>& full_b) {
  Status status = detail::check_mesh(full_a, "full mesh A");
  if (status) status = detail::check_mesh(full_b, "full mesh B");
  if (status) status = detail::check_proxy(proxy_a, "A");
  if (status) status = detail::check_proxy(proxy_b, "B");
  if (status) status = detail::check_matches_of(matches, proxy_a.mesh, proxy_b.mesh);
  if (!status) return status;
  Matches<Scalar, Index> out(matches, full_a.id(), full_b.id());
  for (std::size_t k = 0; k < out.size(); ++k) {
    for (int side = 0; side < 2; ++side) {
      const std::vector<Index>& full_vertex = (side == 0 ? proxy_a : proxy_b).full_vertex;
      const Mesh<Scalar, Index>& full = side == 0 ? full_a : full_b;
      Index& vertex = side == 0 ? out[k].a : out[k].b;
      const char* name = side == 0 ? "A" : "B";
      if (!(side == 0 ? proxy_a : proxy_b).mesh.contains(vertex)) {
        return detail::failure(Error::index_out_of_range, "match ", k, ": vertex ", vertex, " of ",
                               name, " is not a vertex of its proxy (", full_vertex.size(),
                               " vertices)");
      }
      if (!full.contains(full_vertex[static_cast<std::size_t>(vertex)])) {
        return detail::failure(
            Error::index_out_of_range, "match ", k, ": proxy vertex ", vertex, " of ", name,
            " stands for vertex ", full_vertex[static_cast<std::size_t>(vertex)],
            ", which is out of range: the full mesh has ", full.vertex_count(), " vertices");
      }
      vertex = full_vertex[static_cast<std::size_t>(vertex)];
    }
  }
  return out;
}

template <class Scalar, class Index>
Result<DenseCorrespondence<Scalar, Index>> dense_correspondence(
    const Mesh<Scalar, Index>& a, const Mesh<Scalar, Index>& b, const Proxy<Scalar, Index>& proxy_a,
    const Proxy<Scalar, Index>& proxy_b, const Matches<Scalar, Index>& proxy_matches,
    const DenseOptions& options, const Execution& execution) {
  auto lifted = lift_matches(proxy_matches, proxy_a, a, proxy_b, b);
  if (!lifted) return lifted.status();
  DenseOptions full = options;
  if (full.rounds > 0) {
    DenseOptions trial = full;
    trial.surface_points = false;
    auto on_proxies = dense_correspondence(proxy_a.mesh, proxy_b.mesh, proxy_matches, trial,
                                           detail::phase_of(execution, 0, 1000, 5000));
    if (!on_proxies) return on_proxies.status();
    full.rounds = on_proxies->rounds;
  }
  return dense_correspondence(a, b, *lifted, full, detail::phase_of(execution, 1000, 5000, 5000));
}
