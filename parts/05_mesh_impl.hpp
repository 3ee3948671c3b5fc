// --------------------------------------------------------------------------------------------
// 5. Mesh, definitions
// --------------------------------------------------------------------------------------------
// parts/05_mesh_impl.hpp; the declarations: parts/05_mesh.hpp

namespace detail {

inline const char* axis_name(int axis) { return axis == 0 ? "x" : axis == 1 ? "y" : "z"; }

}  // namespace detail

template <class Scalar, class Index>
struct Mesh<Scalar, Index>::Builder {
  Mesh mesh;
  const BuildOptions& options;
  std::vector<double> xyz;               // caller's positions, as read, then in the frame
  std::vector<std::array<Id, 3>> faces;  // kept faces, canonical vertex ids
  std::vector<std::size_t> sources;      // caller face of each kept face

  explicit Builder(const BuildOptions& build_options) : options(build_options) {}

  template <class PositionFn>
  Status read_positions(std::size_t vertex_count, PositionFn& position);
  Status read_faces(const Index* indices, std::size_t index_count);
  void to_frame();
  Status weld();
  void drop_degenerate_and_duplicate_faces();
  template <class Keep>
  std::size_t keep_faces_if(Keep&& keep);
  Status resolve_non_manifold_edges();
  Status orient();
  void turn_outward();
  void link();
  Status compute_geometry();
  Status vertex_stars();
  void compute_id();
  struct Segment {
    Id a, b;
    double length;
  };
  double distance(Id a, Id b) const;  // straight, between two vertices (xyz's units)
  std::vector<Segment> strip_segments() const;
  std::vector<Segment> unfolded_segments() const;
  std::vector<std::vector<Id>> boundary_loops() const;
  std::vector<Segment> hole_bridges();

  std::vector<Id> face_component;       // set by orient()
  std::vector<std::uint8_t> turned;     // set by orient(), turn_outward(): corners 1, 2 swapped
  std::vector<Id> edge_low, edge_high;  // set by compute_geometry(): each edge's ends
  std::vector<Id> boundary;             // set by link(): the half-edges on the boundary
  std::size_t component_count = 0;
};

template <class Scalar, class Index>
template <class PositionFn>
Status Mesh<Scalar, Index>::Builder::read_positions(std::size_t vertex_count,
                                                    PositionFn& position) {
  xyz.resize(3 * vertex_count);
  for (std::size_t v = 0; v < vertex_count; ++v) {
    const auto& p = position(v);
    for (int axis = 0; axis < 3; ++axis) {
      const double c = coordinate(p, axis);
      if (!std::isfinite(c)) {
        return detail::failure(Error::non_finite_coordinate, "vertex ", v, " has ",
                               std::isnan(c) ? "a NaN" : "an infinite", " ",
                               detail::axis_name(axis), " coordinate");
      }
      // Coordinates must also fit the mesh's scalar type.
      if (std::fabs(c) > static_cast<double>(std::numeric_limits<Scalar>::max()) / 4) {
        return detail::failure(Error::non_finite_coordinate, "vertex ", v, " coordinate ",
                               detail::axis_name(axis), " = ", c, " overflows the scalar type");
      }
      xyz[3 * v + static_cast<std::size_t>(axis)] = c;
    }
  }
  return {};
}

// The frame (see Mesh::unit()): unit the power of two at or above the largest extent of the
// bounding box, the origin a multiple of it at its centre, 0 on an axis whose centre lies
// within one unit of 0; then every position in the frame. x - origin is exact (both are
// multiples of x's last bit, and the difference is within a few units), and so is the
// division by a power of two.
template <class Scalar, class Index>
void Mesh<Scalar, Index>::Builder::to_frame() {
  const std::size_t n = xyz.size() / 3;
  double extent = 0;
  std::array<double, 3> centre = {0, 0, 0};
  for (std::size_t k = 0; k < 3; ++k) {
    double low = xyz[k], high = xyz[k];
    for (std::size_t v = 1; v < n; ++v) {
      low = std::min(low, xyz[3 * v + k]);
      high = std::max(high, xyz[3 * v + k]);
    }
    extent = std::max(extent, high - low);
    centre[k] = low / 2 + high / 2;
  }
  int exponent = 0;
  std::frexp(extent, &exponent);  // extent = m 2^exponent, m in [0.5, 1)
  const double unit = extent > 0 ? std::ldexp(1.0, exponent) : 1.0;
  for (std::size_t k = 0; k < 3; ++k) {
    const double o = std::fabs(centre[k]) <= unit ? 0.0 : std::round(centre[k] / unit) * unit;
    mesh.origin_[k] = o;
    for (std::size_t v = 0; v < n; ++v) xyz[3 * v + k] = (xyz[3 * v + k] - o) / unit;
  }
  mesh.unit_ = unit;
}

template <class Scalar, class Index>
Status Mesh<Scalar, Index>::Builder::read_faces(const Index* indices, std::size_t index_count) {
  const std::size_t vertex_count = xyz.size() / 3;
  const std::size_t face_count = index_count / 3;
  faces.resize(face_count);
  sources.resize(face_count);
  for (std::size_t f = 0; f < face_count; ++f) {
    for (std::size_t k = 0; k < 3; ++k) {
      const Index raw = indices[3 * f + k];
      bool in_range;
      if constexpr (std::is_signed<Index>::value) {
        in_range = raw >= 0 && static_cast<unsigned long long>(raw) < vertex_count;
      } else {
        in_range = static_cast<unsigned long long>(raw) < vertex_count;
      }
      if (!in_range) {
        return detail::failure(Error::index_out_of_range, "face ", f, " corner ", k,
                               " refers to vertex ", raw, ", but the mesh has ", vertex_count,
                               " vertices");
      }
      faces[f][k] = static_cast<Id>(raw);
    }
    sources[f] = f;
  }
  return {};
}

namespace detail {

// Disjoint sets of vertex ids. Each set is represented by its lowest id, whatever the order
// of the unions, so welding keeps results in the caller's numbering.
class UnionFind {
 public:
  explicit UnionFind(std::size_t count) : parent_(count) {
    std::iota(parent_.begin(), parent_.end(), Id{0});
  }
  Id find(Id v) {
    while (parent_[v] != v) v = parent_[v] = parent_[parent_[v]];
    return v;
  }
  void unite(Id a, Id b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<Id> parent_;
};

// Exact welding: vertices sorted by position, equal neighbours united.
inline void unite_coincident(const std::vector<double>& xyz, UnionFind& sets) {
  const std::size_t n = xyz.size() / 3;
  std::vector<Id> order(n);
  std::iota(order.begin(), order.end(), Id{0});
  auto less = [&](Id a, Id b) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (xyz[3 * a + k] != xyz[3 * b + k]) return xyz[3 * a + k] < xyz[3 * b + k];
    }
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  for (std::size_t i = 1; i < n; ++i) {
    const Id a = order[i - 1], b = order[i];
    if (xyz[3 * a] == xyz[3 * b] && xyz[3 * a + 1] == xyz[3 * b + 1] &&
        xyz[3 * a + 2] == xyz[3 * b + 2]) {
      sets.unite(a, b);
    }
  }
}

// Radius welding: vertices within `radius` (> 0) of each other united, found through a grid
// of that cell size: a vertex is compared with the vertices of its 27 neighbouring cells.
// Positions and radius are in the frame, whose unit turns the radius back for a message.
// Fails when the radius is so small that a coordinate's cell number would overflow.
inline Status unite_within(const std::vector<double>& xyz, double radius, double unit,
                           UnionFind& sets) {
  const std::size_t n = xyz.size() / 3;
  for (std::size_t v = 0; v < n; ++v) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (std::fabs(xyz[3 * v + k] / radius) > 4e18) {
        return failure(Error::invalid_argument, "weld_distance ", radius * unit,
                       " is too small for vertex ", v, "'s coordinates");
      }
    }
  }
  using Cell = std::array<long long, 3>;
  std::vector<Cell> cells(n);
  for (std::size_t v = 0; v < n; ++v) {
    for (std::size_t k = 0; k < 3; ++k)
      cells[v][k] = static_cast<long long>(std::floor(xyz[3 * v + k] / radius));
  }
  std::vector<Id> order(n);
  std::iota(order.begin(), order.end(), Id{0});
  std::sort(order.begin(), order.end(),
            [&](Id a, Id b) { return cells[a] != cells[b] ? cells[a] < cells[b] : a < b; });
  auto cell_less = [&](Id a, const Cell& c) { return cells[a] < c; };
  const double radius2 = radius * radius;
  for (std::size_t v = 0; v < n; ++v) {
    const Cell c = cells[v];
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          const Cell neighbour{c[0] + dx, c[1] + dy, c[2] + dz};
          auto it = std::lower_bound(order.begin(), order.end(), neighbour, cell_less);
          for (; it != order.end() && cells[*it] == neighbour; ++it) {
            const std::size_t u = *it;
            double d2 = 0;
            for (std::size_t k = 0; k < 3; ++k) {
              const double d = xyz[3 * u + k] - xyz[3 * v + k];
              d2 += d * d;
            }
            if (u != v && d2 <= radius2) sets.unite(static_cast<Id>(u), static_cast<Id>(v));
          }
        }
  }
  return {};
}

}  // namespace detail

// Merges vertices closer than weld_distance (exactly coincident ones for 0): each group goes
// to its lowest id, and the faces are renumbered to the canonical vertices.
template <class Scalar, class Index>
Status Mesh<Scalar, Index>::Builder::weld() {
  const std::size_t n = xyz.size() / 3;
  const double radius = options.weld_distance / mesh.unit_;  // >= 0: check_build_options
  detail::UnionFind sets(n);
  if (radius == 0) {
    detail::unite_coincident(xyz, sets);
  } else if (Status status = detail::unite_within(xyz, radius, mesh.unit_, sets); !status) {
    return status;
  }
  mesh.canonical_.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    mesh.canonical_[v] = sets.find(static_cast<Id>(v));
    if (mesh.canonical_[v] != v) mesh.welded_.push_back({static_cast<Id>(v), mesh.canonical_[v]});
  }
  mesh.report_.vertices_welded = mesh.welded_.size();
  if (mesh.welded_.empty()) {
    mesh.canonical_.clear();
    return {};
  }
  for (auto& face : faces) {
    for (auto& v : face) v = mesh.canonical_[v];
  }
  return {};
}

// Keeps the faces (and their sources) for which keep(f) holds, in order, and returns how many
// it dropped. keep sees every face once, first to last, before any face is moved.
template <class Scalar, class Index>
template <class Keep>
std::size_t Mesh<Scalar, Index>::Builder::keep_faces_if(Keep&& keep) {
  const std::size_t count = faces.size();
  std::size_t kept = 0;
  for (std::size_t f = 0; f < count; ++f) {
    if (!keep(f)) continue;
    faces[kept] = faces[f];
    sources[kept] = sources[f];
    ++kept;
  }
  faces.resize(kept);
  sources.resize(kept);
  return count - kept;
}

template <class Scalar, class Index>
void Mesh<Scalar, Index>::Builder::drop_degenerate_and_duplicate_faces() {
  mesh.report_.degenerate_faces_dropped += keep_faces_if([&](std::size_t f) {
    const auto& t = faces[f];
    return t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
  });
  // A duplicate (same vertex set, any order) would count its area twice.
  std::vector<std::pair<std::array<Id, 3>, std::size_t>> keyed(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    auto key = faces[f];
    std::sort(key.begin(), key.end());
    keyed[f] = {key, f};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<char> drop(faces.size(), 0);
  for (std::size_t i = 1; i < keyed.size(); ++i) {
    if (keyed[i].first == keyed[i - 1].first) drop[keyed[i].second] = 1;
  }
  mesh.report_.duplicate_faces_dropped += keep_faces_if([&](std::size_t f) { return !drop[f]; });
}

namespace detail {

inline std::uint64_t edge_key(Id a, Id b) {
  return a < b ? (std::uint64_t{a} << 32 | b) : (std::uint64_t{b} << 32 | a);
}

// Half-edges 3f+k of the faces, sorted by undirected edge (key, then half-edge): each run of
// equal keys is one edge. A counting sort by the edge's smaller vertex, then each vertex's
// few half-edges sorted: the order of one sort of them all, in linear time (that sort was 13%
// of matching a pair of 1.28M-vertex meshes on proxies, which reads, builds and simplifies
// them).
inline std::vector<std::pair<std::uint64_t, Id>> half_edges_by_edge(
    const std::vector<std::array<Id, 3>>& faces) {
  std::size_t vertices = 0;
  for (const auto& face : faces)
    for (const Id v : face) vertices = std::max<std::size_t>(vertices, std::size_t{v} + 1);
  std::vector<std::size_t> start(vertices + 1, 0);
  for (const auto& face : faces)
    for (std::size_t k = 0; k < 3; ++k) ++start[std::min(face[k], face[(k + 1) % 3]) + 1];
  for (std::size_t v = 0; v < vertices; ++v) start[v + 1] += start[v];
  std::vector<std::pair<std::uint64_t, Id>> keyed(3 * faces.size());
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t k = 0; k < 3; ++k) {
      const Id a = faces[f][k], b = faces[f][(k + 1) % 3];
      keyed[next[std::min(a, b)]++] = {edge_key(a, b), static_cast<Id>(3 * f + k)};
    }
  }
  for (std::size_t v = 0; v < vertices; ++v) {
    std::sort(keyed.begin() + static_cast<std::ptrdiff_t>(start[v]),
              keyed.begin() + static_cast<std::ptrdiff_t>(start[v + 1]));
  }
  return keyed;
}

}  // namespace detail

template <class Scalar, class Index>
Status Mesh<Scalar, Index>::Builder::resolve_non_manifold_edges() {
  const auto keyed = detail::half_edges_by_edge(faces);
  std::vector<Id> edge_of(keyed.size());
  std::size_t edge_count = 0;
  bool any_non_manifold = false;
  for (std::size_t i = 0; i < keyed.size();) {
    std::size_t j = i;
    while (j < keyed.size() && keyed[j].first == keyed[i].first)
      edge_of[keyed[j++].second] = static_cast<Id>(edge_count);
    if (j - i > 2) {
      any_non_manifold = true;
      if (options.non_manifold == NonManifoldPolicy::reject) {
        std::string list;
        for (std::size_t k = i; k < j; ++k) {
          list += (k == i ? "" : ", ") + std::to_string(sources[keyed[k].second / 3]);
        }
        return detail::failure(Error::non_manifold_edge, "edge (", keyed[i].first >> 32, ", ",
                               keyed[i].first & 0xffffffffu, ") is shared by ", j - i, " faces (",
                               list, "); at most two are allowed");
      }
    }
    ++edge_count;
    i = j;
  }
  if (!any_non_manifold) return {};
  // Greedy in input order: a face is kept when none of its edges already has two faces.
  std::vector<std::uint8_t> faces_on_edge(edge_count, 0);
  mesh.report_.non_manifold_faces_dropped += keep_faces_if([&](std::size_t f) {
    const Id e0 = edge_of[3 * f], e1 = edge_of[3 * f + 1], e2 = edge_of[3 * f + 2];
    if (faces_on_edge[e0] >= 2 || faces_on_edge[e1] >= 2 || faces_on_edge[e2] >= 2) return false;
    ++faces_on_edge[e0];
    ++faces_on_edge[e1];
    ++faces_on_edge[e2];
    return true;
  });
  return {};
}

namespace detail {

// Pairs the half-edges of every interior edge: runs of two equal keys in half_edges_by_edge.
// Calls pair(h, t) for each interior edge and single(h) for each boundary edge, edge by edge.
template <class Pair, class Single>
void for_each_edge(const std::vector<std::pair<std::uint64_t, Id>>& keyed, Pair&& pair,
                   Single&& single) {
  for (std::size_t i = 0; i < keyed.size();) {
    if (i + 1 < keyed.size() && keyed[i + 1].first == keyed[i].first) {
      pair(keyed[i].second, keyed[i + 1].second);
      i += 2;
    } else {
      single(keyed[i].second);
      i += 1;
    }
  }
}

}  // namespace detail

// Every edge now has one or two faces. Two faces must traverse their shared edge in opposite
// directions; a breadth-first walk over each component flips the faces that disagree with
// the first face of the component, and fails if a face would need both orientations (with
// NonOrientablePolicy::seam the walk's tree decides, and link() makes the rest seams).
template <class Scalar, class Index>
Status Mesh<Scalar, Index>::Builder::orient() {
  const std::size_t face_count = faces.size();
  std::vector<Id> twin(3 * face_count, no_id);
  detail::for_each_edge(
      detail::half_edges_by_edge(faces),
      [&](Id h, Id t) {
        twin[h] = t;
        twin[t] = h;
      },
      [](Id) {});
  std::vector<std::int8_t> flip(face_count, -1);
  turned.assign(face_count, 0);
  face_component.assign(face_count, no_id);
  std::vector<Id> queue;
  component_count = 0;
  for (std::size_t start = 0; start < face_count; ++start) {
    if (flip[start] >= 0) continue;
    flip[start] = 0;
    face_component[start] = static_cast<Id>(component_count);
    queue.assign(1, static_cast<Id>(start));
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Id f = queue[head];
      for (Id k = 0; k < 3; ++k) {
        const Id h = 3 * f + k, t = twin[h];
        if (t == no_id) continue;
        const Id g = t / 3;
        // Same direction in the input means the two faces need opposite flips.
        const bool same_direction = faces[f][k] == faces[g][t % 3];
        const std::int8_t wanted = static_cast<std::int8_t>(flip[f] ^ (same_direction ? 1 : 0));
        if (flip[g] < 0) {
          flip[g] = wanted;
          face_component[g] = static_cast<Id>(component_count);
          queue.push_back(g);
        } else if (flip[g] != wanted && options.non_orientable == NonOrientablePolicy::reject) {
          const Id a = faces[f][k], b = faces[f][(k + 1) % 3];
          return detail::failure(Error::non_orientable, "the surface is not orientable: faces ",
                                 sources[f], " and ", sources[g], " disagree across edge (",
                                 std::min(a, b), ", ", std::max(a, b),
                                 ") whichever way they are turned");
        }
      }
    }
    ++component_count;
  }
  for (std::size_t f = 0; f < face_count; ++f) {
    if (flip[f] == 1) {
      std::swap(faces[f][1], faces[f][2]);
      turned[f] ^= 1;
      ++mesh.report_.faces_reoriented;
    }
  }
  return {};
}

// Orientation::outward: each component's signed volume about its own (area-weighted)
// centroid, sum of det(a - o, b - o, c - o) / 6 over its faces, is positive when its faces
// turn their fronts away from the inside; a component with a negative one (below -1e-6 of
// its area^1.5) is turned over.
template <class Scalar, class Index>
void Mesh<Scalar, Index>::Builder::turn_outward() {
  if (options.orientation != Orientation::outward) return;
  auto at = [&](Id v, std::size_t k) { return xyz[3 * std::size_t{v} + k]; };
  std::vector<std::array<double, 4>> centroid(component_count,
                                              {0, 0, 0, 0});  // area-weighted sum, area
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& t = faces[f];
    double u[3], w[3];
    for (std::size_t k = 0; k < 3; ++k) {
      u[k] = at(t[1], k) - at(t[0], k);
      w[k] = at(t[2], k) - at(t[0], k);
    }
    const double cx = u[1] * w[2] - u[2] * w[1], cy = u[2] * w[0] - u[0] * w[2],
                 cz = u[0] * w[1] - u[1] * w[0];
    const double area = 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
    auto& c = centroid[face_component[f]];
    for (std::size_t k = 0; k < 3; ++k)
      c[k] += area * (at(t[0], k) + at(t[1], k) + at(t[2], k)) / 3;
    c[3] += area;
  }
  std::vector<double> volume(component_count, 0.0);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& c = centroid[face_component[f]];
    double r[3][3];
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t k = 0; k < 3; ++k)
        r[j][k] = at(faces[f][j], k) - (c[3] > 0 ? c[k] / c[3] : 0.0);
    volume[face_component[f]] += (r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) -
                                  r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
                                  r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0])) /
                                 6;
  }
  // A component whose volume is a rounding error of its size (a flat sheet, a strip) has no
  // inside: it stays as given rather than turning by the sign of noise.
  std::vector<char> turn(component_count, 0);
  for (std::size_t c = 0; c < component_count; ++c) {
    turn[c] = volume[c] < -1e-6 * std::pow(centroid[c][3], 1.5);
    mesh.report_.components_turned_outward += static_cast<std::size_t>(turn[c]);
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (turn[face_component[f]]) {
      std::swap(faces[f][1], faces[f][2]);
      turned[f] ^= 1;
    }
  }
}

// The half-edge arrays of the oriented faces: origins, twins and edge ids.
template <class Scalar, class Index>
void Mesh<Scalar, Index>::Builder::link() {
  const std::size_t face_count = faces.size();
  Mesh& m = mesh;
  m.half_edge_origin_.resize(3 * face_count);
  m.half_edge_twin_.assign(3 * face_count, no_id);
  m.half_edge_edge_.resize(3 * face_count);
  for (std::size_t f = 0; f < face_count; ++f) {
    for (std::size_t k = 0; k < 3; ++k) m.half_edge_origin_[3 * f + k] = faces[f][k];
  }
  Id edge = 0;
  detail::for_each_edge(
      detail::half_edges_by_edge(faces),
      [&](Id h, Id t) {
        m.half_edge_edge_[h] = m.half_edge_edge_[t] = edge++;
        if (m.half_edge_origin_[h] == m.half_edge_origin_[t]) {  // same direction: a seam
          ++m.report_.orientation_seams;
          return;
        }
        m.half_edge_twin_[h] = t;
        m.half_edge_twin_[t] = h;
      },
      [&](Id h) {
        m.half_edge_edge_[h] = edge++;
        ++m.report_.boundary_edges;
        boundary.push_back(h);
      });
  m.edge_length_.resize(edge);
  m.report_.components = component_count;
  m.vertex_component_.assign(xyz.size() / 3, static_cast<Id>(component_count));
  for (std::size_t f = 0; f < face_count; ++f) {
    for (Id v : faces[f])
      m.vertex_component_[v] = std::min(m.vertex_component_[v], face_component[f]);
  }
  m.face_component_ = face_component;
  m.face_source_ = sources;
  m.face_turned_ = turned;
}

// Lengths, areas, centroids and vertex normals, computed in the frame (double), then stored:
// lengths and areas in the caller's units (times the unit, exactly), positions, centroids and
// normals in the frame. Centroids and normals are of the stored (Scalar) positions. Each
// edge's ends go to edge_low and edge_high for vertex_stars().
template <class Scalar, class Index>
Status Mesh<Scalar, Index>::Builder::compute_geometry() {
  Mesh& m = mesh;
  const std::size_t vertex_count = xyz.size() / 3;
  const std::size_t face_count = faces.size();
  const double unit = m.unit_;
  m.position_.resize(xyz.size());
  for (std::size_t i = 0; i < xyz.size(); ++i) m.position_[i] = static_cast<Scalar>(xyz[i]);
  auto delta = [&](Id a, Id b, std::size_t k) {
    return xyz[3 * std::size_t{b} + k] - xyz[3 * std::size_t{a} + k];
  };
  edge_low.resize(m.edge_length_.size());
  edge_high.resize(m.edge_length_.size());
  for (std::size_t h = 0; h < 3 * face_count; ++h) {
    const Id a = m.half_edge_origin_[h], b = m.half_edge_origin_[next(static_cast<Id>(h))];
    const Id e = m.half_edge_edge_[h];
    const double dx = delta(a, b, 0), dy = delta(a, b, 1), dz = delta(a, b, 2);
    m.edge_length_[e] = static_cast<Scalar>(std::sqrt(dx * dx + dy * dy + dz * dz) * unit);
    edge_low[e] = std::min(a, b);
    edge_high[e] = std::max(a, b);
  }
  m.longest_edge_ = m.edge_length_.empty()
                        ? Scalar(0)
                        : *std::max_element(m.edge_length_.begin(), m.edge_length_.end());
  m.face_area_.resize(face_count);
  m.face_centroid_.resize(3 * face_count);
  std::vector<double> normal(3 * vertex_count, 0.0);
  double total = 0;
  for (std::size_t f = 0; f < face_count; ++f) {
    const Id a = faces[f][0], b = faces[f][1], c = faces[f][2];
    const double ux = delta(a, b, 0), uy = delta(a, b, 1), uz = delta(a, b, 2);
    const double vx = delta(a, c, 0), vy = delta(a, c, 1), vz = delta(a, c, 2);
    const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    const double area = 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz) * unit * unit;
    m.face_area_[f] = static_cast<Scalar>(area);
    double x[3][3];
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t k = 0; k < 3; ++k)
        x[j][k] = static_cast<double>(m.position_[3 * std::size_t{faces[f][j]} + k]);
    for (std::size_t k = 0; k < 3; ++k)
      m.face_centroid_[3 * f + k] = static_cast<Scalar>((x[0][k] + x[1][k] + x[2][k]) / 3);
    const double u[3] = {x[1][0] - x[0][0], x[1][1] - x[0][1], x[1][2] - x[0][2]};
    const double w[3] = {x[2][0] - x[0][0], x[2][1] - x[0][1], x[2][2] - x[0][2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                         u[0] * w[1] - u[1] * w[0]};
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t k = 0; k < 3; ++k) normal[3 * std::size_t{faces[f][j]} + k] += n[k];
    total += area;
  }
  // Lengths fit the scalar (the coordinates do); areas are squares and may not.
  if (!(total <= static_cast<double>(std::numeric_limits<Scalar>::max()))) {
    return detail::failure(Error::too_large, "the mesh's total area ", total,
                           " overflows the scalar type (largest ",
                           static_cast<double>(std::numeric_limits<Scalar>::max()),
                           "): scale the coordinates down, or build with double");
  }
  m.total_area_ = static_cast<Scalar>(total);
  if (!(m.total_area_ > 0)) {
    return detail::failure(Error::empty_mesh, "the mesh's total area is 0",
                           sizeof(Scalar) == 4 ? " in float: its faces are too small or flat "
                                                 "for the scalar type (build with double)"
                                               : ": every face is flat (its corners on a line)");
  }
  m.vertex_normal_.resize(normal.size());
  for (std::size_t i = 0; i < normal.size(); ++i)
    m.vertex_normal_[i] = static_cast<Scalar>(normal[i]);
  return {};
}

template <class Scalar, class Index>
double Mesh<Scalar, Index>::Builder::distance(Id a, Id b) const {
  double sum = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const double d = xyz[3 * std::size_t{b} + k] - xyz[3 * std::size_t{a} + k];
    sum += d * d;
  }
  return std::sqrt(sum);
}

// The boundary as loops of vertices, each in the order its half-edges run. Where loops touch
// at a vertex the walk goes on along any unused half-edge from it: a loop is then two holes
// as one, which only matters if it is small enough to bridge.
template <class Scalar, class Index>
std::vector<std::vector<Id>> Mesh<Scalar, Index>::Builder::boundary_loops() const {
  const Mesh& m = mesh;
  auto head = [&](Id h) { return m.half_edge_origin_[next(h)]; };
  std::vector<Id> order = boundary;  // by origin, so the half-edges from a vertex are adjacent
  std::sort(order.begin(), order.end(), [&](Id x, Id y) {
    return m.half_edge_origin_[x] < m.half_edge_origin_[y] ||
           (m.half_edge_origin_[x] == m.half_edge_origin_[y] && x < y);
  });
  auto first_from = [&](Id v) {
    return std::lower_bound(order.begin(), order.end(), v,
                            [&](Id h, Id value) { return m.half_edge_origin_[h] < value; });
  };
  std::vector<char> used(order.size(), 0);
  std::vector<std::vector<Id>> loops;
  for (std::size_t start = 0; start < order.size(); ++start) {
    if (used[start]) continue;
    std::vector<Id> loop;
    std::size_t at = start;
    while (at != npos) {
      used[at] = 1;
      loop.push_back(m.half_edge_origin_[order[at]]);
      const Id next = head(order[at]);
      at = npos;
      for (auto it = first_from(next); it != order.end() && m.half_edge_origin_[*it] == next;
           ++it) {
        const auto k = static_cast<std::size_t>(it - order.begin());
        if (!used[k]) {
          at = k;
          break;
        }
      }
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

// BuildOptions::bridge_holes: straight arcs across each small loop that lies across the
// surface. A loop of n vertices gets all its chords when n <= 64; a longer one those between
// vertices a multiple of ceil(n / 64) apart along it, about 64 per vertex (a path then reaches
// any rim vertex by a chord and a few rim edges).
template <class Scalar, class Index>
std::vector<typename Mesh<Scalar, Index>::Builder::Segment>
Mesh<Scalar, Index>::Builder::hole_bridges() {
  Mesh& m = mesh;
  const double most =
      options.bridge_holes * std::sqrt(static_cast<double>(m.total_area_)) / m.unit_;
  auto at = [&](Id v, std::size_t k) { return xyz[3 * std::size_t{v} + k]; };
  std::vector<Segment> out;
  for (const std::vector<Id>& loop : boundary_loops()) {
    const std::size_t n = loop.size();
    if (n < 4) continue;                        // a triangle's gap: its chords are its edges
    double perimeter = 0, axis[3] = {0, 0, 0};  // axis: twice the vector area
    for (std::size_t i = 0; i < n; ++i) {
      const Id a = loop[i], b = loop[(i + 1) % n];
      perimeter += distance(a, b);
      for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        axis[k] += at(a, k1) * at(b, k2) - at(a, k2) * at(b, k1);
      }
    }
    if (!(perimeter < most)) continue;
    const double axis_length = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    double facing = 0;  // the sum of |cos| of the angles between rim normals and the axis
    for (const Id v : loop) {
      double dot = 0, norm = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        const double normal = static_cast<double>(m.vertex_normal_[3 * std::size_t{v} + k]);
        dot += normal * axis[k];
        norm += normal * normal;
      }
      if (norm > 0 && axis_length > 0) facing += std::fabs(dot) / (std::sqrt(norm) * axis_length);
    }
    if (!(facing >= 0.5 * static_cast<double>(n))) continue;  // a rim around a tube
    const std::size_t step = (n + 63) / 64;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + std::max<std::size_t>(step, 2); j < n; j += step) {
        const bool neighbours = i == 0 && j == n - 1;  // the loop's closing edge
        if (!neighbours && loop[i] != loop[j])
          out.push_back(Segment{loop[i], loop[j], distance(loop[i], loop[j])});
      }
    }
    ++m.report_.holes_bridged;
  }
  m.report_.bridge_arcs = out.size();
  return out;
}

// Vertex stars as compressed rows: arcs (both directions of every edge, then of every
// unfolded segment and bridge), then faces; and the count of vertices in no face.
template <class Scalar, class Index>
Status Mesh<Scalar, Index>::Builder::vertex_stars() {
  Mesh& m = mesh;
  const std::size_t vertex_count = xyz.size() / 3;
  const std::size_t face_count = faces.size();
  std::vector<Segment> extra =
      options.graph == Graph::edges ? std::vector<Segment>{} : unfolded_segments();
  m.report_.unfolded_arcs = extra.size();
  if (options.bridge_holes > 0) {
    const std::vector<Segment> bridges = hole_bridges();
    extra.insert(extra.end(), bridges.begin(), bridges.end());
  }
  // Arc offsets are 32-bit: every arc must have an id below no_id.
  if (2 * (edge_low.size() + extra.size()) >= no_id) {
    return detail::failure(Error::too_large, "the graph has ", 2 * (edge_low.size() + extra.size()),
                           " arcs (", extra.size(),
                           " unfolded segments); at most 2^32-2 are supported");
  }
  m.arc_offset_.assign(vertex_count + 1, 0);
  for (std::size_t e = 0; e < edge_low.size(); ++e) {
    ++m.arc_offset_[edge_low[e] + 1];
    ++m.arc_offset_[edge_high[e] + 1];
  }
  for (const Segment& s : extra) {
    ++m.arc_offset_[s.a + 1];
    ++m.arc_offset_[s.b + 1];
  }
  for (std::size_t v = 0; v < vertex_count; ++v) m.arc_offset_[v + 1] += m.arc_offset_[v];
  m.arcs_.resize(2 * (edge_low.size() + extra.size()));
  std::vector<Id> fill(m.arc_offset_.begin(), m.arc_offset_.end() - 1);
  for (std::size_t e = 0; e < edge_low.size(); ++e) {
    m.arcs_[fill[edge_low[e]]++] = Arc{edge_high[e], m.edge_length_[e]};
    m.arcs_[fill[edge_high[e]]++] = Arc{edge_low[e], m.edge_length_[e]};
  }
  for (const Segment& s : extra) {
    m.arcs_[fill[s.a]++] = Arc{s.b, static_cast<Scalar>(s.length * m.unit_)};
    m.arcs_[fill[s.b]++] = Arc{s.a, static_cast<Scalar>(s.length * m.unit_)};
  }
  m.face_offset_.assign(vertex_count + 1, 0);
  for (const auto& t : faces) {
    for (Id v : t) ++m.face_offset_[v + 1];
  }
  for (std::size_t v = 0; v < vertex_count; ++v) m.face_offset_[v + 1] += m.face_offset_[v];
  m.vertex_faces_.resize(3 * face_count);
  fill.assign(m.face_offset_.begin(), m.face_offset_.end() - 1);
  for (std::size_t f = 0; f < face_count; ++f) {
    for (Id v : faces[f]) m.vertex_faces_[fill[v]++] = static_cast<Id>(f);
  }
  std::size_t isolated = 0;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (m.face_offset_[v] == m.face_offset_[v + 1]) ++isolated;
  }
  m.report_.isolated_vertices = isolated;
  return {};
}

namespace detail {

// A 64-bit hash of a sequence of words (not cryptographic: it tells meshes apart, it does not
// resist an adversary). Each word is mixed in with a multiply and a shift, then finalised as
// splitmix64 does.
class WordHash {
 public:
  void add(std::uint64_t word) {
    state_ = (state_ ^ word) * 0x9E3779B97F4A7C15ull;
    state_ ^= state_ >> 29;
  }
  template <class Scalar>
  void add_scalar(Scalar value) {
    if constexpr (sizeof(Scalar) == 4) {
      std::uint32_t bits;
      std::memcpy(&bits, &value, 4);
      add(bits);
    } else {
      std::uint64_t bits;
      std::memcpy(&bits, &value, 8);
      add(bits);
    }
  }
  std::uint64_t value() const {
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_ = 0x243F6A8885A308D3ull;
};

}  // namespace detail

// The identity: positions as stored, faces as oriented, the graph (its arcs are a function of
// these and of the graph option), the scalar and index widths.
template <class Scalar, class Index>
void Mesh<Scalar, Index>::Builder::compute_id() {
  const Mesh& m = mesh;
  detail::WordHash hash;
  hash.add(sizeof(Scalar) << 8 | sizeof(Index));
  hash.add(m.vertex_count());
  hash.add(static_cast<std::uint64_t>(options.graph) << 8 |
           (options.graph == Graph::strips ? options.strip_depth : 0));
  if (options.bridge_holes > 0) hash.add_scalar(options.bridge_holes);  // ids without it stay
  for (const Scalar x : m.position_) hash.add_scalar(x);
  for (const double o : m.origin_) hash.add_scalar(o);
  hash.add_scalar(m.unit_);
  for (std::size_t h = 0; h + 2 < m.half_edge_origin_.size(); h += 3) {
    hash.add(std::uint64_t{m.half_edge_origin_[h]} << 32 | m.half_edge_origin_[h + 1]);
    hash.add(m.half_edge_origin_[h + 2]);
  }
  mesh.id_ = hash.value();
}

namespace detail {

struct Planar {
  double x, y;
};
inline Planar minus(Planar a, Planar b) { return {a.x - b.x, a.y - b.y}; }
inline double cross2(Planar a, Planar b) { return a.x * b.y - a.y * b.x; }

// The point at distances rp from p and rq from q, to the right of the directed line p -> q
// (the side the next triangle of a strip unfolds to).
inline Planar unfold_right(Planar p, Planar q, double rp, double rq) {
  const double length = std::hypot(q.x - p.x, q.y - p.y);
  const Planar e = {(q.x - p.x) / length, (q.y - p.y) / length};
  const double x = (rp * rp - rq * rq + length * length) / (2 * length);
  const double y = std::sqrt(std::max(0.0, rp * rp - x * x));
  return {p.x + x * e.x + y * e.y, p.y + x * e.y - y * e.x};
}

}  // namespace detail

// Every unfolded segment of Graph::unfolded and Graph::strips (see Graph), as found: a vertex
// pair may come several times, and may be a mesh edge. A strip is followed from the apex c of the
// first triangle: the wedge of directions from c' that pass through every edge crossed so far
// narrows at each edge, and a far vertex z' strictly inside it is joined to c by the straight
// segment c'z', which lies on the unfolded strip.
template <class Scalar, class Index>
std::vector<typename Mesh<Scalar, Index>::Builder::Segment>
Mesh<Scalar, Index>::Builder::strip_segments() const {
  using detail::Planar;
  const Mesh& m = mesh;
  const std::size_t depth = options.graph == Graph::unfolded ? 1 : options.strip_depth;
  auto third = [&](Id h) { return m.half_edge_origin_[next(next(h))]; };
  std::vector<Segment> found;
  struct Window {
    Id half_edge;        // crossed next; its face is unfolded, on its left
    Planar from, to;     // its ends in the plane
    Planar right, left;  // the wedge from the apex, as directions
    std::size_t crossed;
  };
  std::vector<Window> stack;
  for (std::size_t h = 0; h < m.half_edge_origin_.size(); ++h) {
    const Id t = m.half_edge_twin_[h];
    if (t == no_id) continue;
    // The first crossing, in the edge's own frame: a = origin, b on +x, c above, d below.
    const Id a = m.half_edge_origin_[h], b = m.half_edge_origin_[t], c = third(static_cast<Id>(h)),
             d = third(t);
    const double ab = distance(a, b);
    const Planar pa = {0, 0}, pb = {ab, 0};
    const Planar pd = detail::unfold_right(pa, pb, distance(a, d), distance(b, d));
    const double cx =
        (distance(a, c) * distance(a, c) - distance(b, c) * distance(b, c) + ab * ab) / (2 * ab);
    const Planar pc = {cx, std::sqrt(std::max(0.0, distance(a, c) * distance(a, c) - cx * cx))};
    if (h < t && pc.y - pd.y > 0) {  // each edge once for its own diagonal
      const double cross_x = pc.x + (pd.x - pc.x) * pc.y / (pc.y - pd.y);
      if (cross_x > 0 && cross_x < ab)
        found.push_back({c, d, std::hypot(pc.x - pd.x, pc.y - pd.y)});
    }
    if (depth < 2) continue;
    // Deeper, from apex c (each direction of the edge gives one apex): through a -> d and d -> b.
    const Planar right = detail::minus(pa, pc), left = detail::minus(pb, pc);
    stack.push_back({next(t), pa, pd, right, left, 1});
    stack.push_back({next(next(t)), pd, pb, right, left, 1});
    while (!stack.empty()) {
      const Window w = stack.back();
      stack.pop_back();
      // Narrow the wedge to the window's ends.
      const Planar x = detail::minus(w.from, pc), y = detail::minus(w.to, pc);
      const Planar r = detail::cross2(w.right, x) > 0 ? x : w.right;
      const Planar l = detail::cross2(y, w.left) > 0 ? y : w.left;
      if (!(detail::cross2(r, l) > 0)) continue;
      const Id across = m.half_edge_twin_[w.half_edge];
      if (across == no_id) continue;
      const Id from = m.half_edge_origin_[w.half_edge], to = m.half_edge_origin_[across],
               z = third(across);
      const Planar pz = detail::unfold_right(w.from, w.to, distance(from, z), distance(to, z));
      const Planar v = detail::minus(pz, pc);
      if (z != c && detail::cross2(r, v) > 0 && detail::cross2(v, l) > 0)
        found.push_back({c, z, std::hypot(v.x, v.y)});
      if (w.crossed + 1 < depth) {
        stack.push_back({next(across), w.from, pz, r, l, w.crossed + 1});
        stack.push_back({next(next(across)), pz, w.to, r, l, w.crossed + 1});
      }
    }
  }
  return found;
}

// The unfolded segments, each vertex pair once with its shortest length; pairs that are mesh
// edges are left to the edge.
template <class Scalar, class Index>
std::vector<typename Mesh<Scalar, Index>::Builder::Segment>
Mesh<Scalar, Index>::Builder::unfolded_segments() const {
  const Mesh& m = mesh;
  std::vector<Segment> found = strip_segments();
  // One segment per vertex pair, the shortest; none where the pair is a mesh edge.
  for (Segment& s : found) {
    if (s.a > s.b) std::swap(s.a, s.b);
  }
  std::sort(found.begin(), found.end(), [](const Segment& x, const Segment& y) {
    return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.length < y.length;
  });
  std::vector<std::uint64_t> edges;
  edges.reserve(m.half_edge_origin_.size());
  for (std::size_t h = 0; h < m.half_edge_origin_.size(); ++h) {
    edges.push_back(
        detail::edge_key(m.half_edge_origin_[h], m.half_edge_origin_[next(static_cast<Id>(h))]));
  }
  std::sort(edges.begin(), edges.end());
  std::vector<Segment> out;
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (i > 0 && found[i].a == found[i - 1].a && found[i].b == found[i - 1].b) continue;
    if (std::binary_search(edges.begin(), edges.end(), detail::edge_key(found[i].a, found[i].b)))
      continue;
    out.push_back(found[i]);
  }
  return out;
}

namespace detail {

// Every function that takes a mesh refuses an empty one first (a build never makes one).
template <class Scalar, class Index>
Status check_mesh(const Mesh<Scalar, Index>& mesh, const char* what) {
  if (mesh.face_count() > 0) return {};
  return failure(Error::empty_mesh, what,
                 " is empty (a Mesh default-constructed or moved from): make it with Mesh::build");
}

// The options name a policy of each kind, a strip depth the strips graph can use and a weld
// distance >= 0; an option cast from outside its enum (a file, a binding) names itself.
inline Status check_build_options(const BuildOptions& options) {
  if (options.graph == Graph::strips && (options.strip_depth < 2 || options.strip_depth > 8)) {
    return failure(Error::invalid_argument, "strip_depth must be between 2 and 8, got ",
                   options.strip_depth);
  }
  const unsigned policies[4] = {
      static_cast<unsigned>(options.non_manifold), static_cast<unsigned>(options.non_orientable),
      static_cast<unsigned>(options.orientation), static_cast<unsigned>(options.graph)};
  const char* const names[4] = {"non_manifold", "non_orientable", "orientation", "graph"};
  for (int k = 0; k < 4; ++k) {
    if (policies[k] > (k == 3 ? 2u : 1u)) {
      return failure(Error::invalid_argument, "BuildOptions::", names[k], " is ", policies[k],
                     ", which is none of its values");
    }
  }
  if (Status status = check_non_negative("bridge_holes", options.bridge_holes); !status)
    return status;
  if (options.weld) return check_non_negative("weld_distance", options.weld_distance);
  return {};
}

}  // namespace detail

template <class Scalar, class Index>
template <class PositionFn>
Result<Mesh<Scalar, Index>> Mesh<Scalar, Index>::build_from_accessor(std::size_t vertex_count,
                                                                     PositionFn&& position,
                                                                     const Index* triangle_indices,
                                                                     std::size_t index_count,
                                                                     const BuildOptions& options) {
  if (vertex_count == 0) return detail::failure(Error::empty_mesh, "the mesh has no vertices");
  if (index_count == 0) return detail::failure(Error::empty_mesh, "the mesh has no triangles");
  if (triangle_indices == nullptr) {
    return detail::failure(Error::invalid_argument, "the triangle index pointer is null");
  }
  if (index_count % 3 != 0) {
    return detail::failure(Error::bad_index_count, "the index count ", index_count,
                           " is not a multiple of 3 (", index_count % 3, " left over)");
  }
  // The index type's largest value is no_vertex<Index>, which never names a vertex.
  if (vertex_count > detail::index_capacity<Index>()) {
    return detail::failure(Error::too_large, "the mesh has ", vertex_count,
                           " vertices, more than its index type can number (largest vertex ",
                           detail::index_capacity<Index>() - 1, "; ",
                           detail::index_capacity<Index>(), " means no vertex)");
  }
  if (vertex_count >= no_id || index_count >= no_id) {
    return detail::failure(Error::too_large, "the mesh has ", vertex_count, " vertices and ",
                           index_count / 3,
                           " faces; at most 2^32-2 vertices and half-edges are supported");
  }
  if (Status status = detail::check_build_options(options); !status) return status;
  Builder builder(options);
  builder.mesh.graph_ = options.graph;
  builder.mesh.strip_depth_ = options.strip_depth;
  builder.mesh.report_.input_vertices = vertex_count;
  builder.mesh.report_.input_faces = index_count / 3;
  Status status = builder.read_positions(vertex_count, position);
  if (status) builder.to_frame();
  if (status) status = builder.read_faces(triangle_indices, index_count);
  if (status && options.weld) status = builder.weld();
  if (status) builder.drop_degenerate_and_duplicate_faces();
  if (status) status = builder.resolve_non_manifold_edges();
  if (status && builder.faces.empty()) {
    status = detail::failure(Error::empty_mesh, "no triangle is left: all ", index_count / 3,
                             " faces were degenerate, duplicate or dropped");
  }
  if (status) status = builder.orient();
  if (!status) return status;
  builder.turn_outward();
  builder.link();
  status = builder.compute_geometry();
  if (status) status = builder.vertex_stars();
  if (!status) return status;
  builder.compute_id();
  return std::move(builder.mesh);
}

template <class Scalar, class Index>
template <class Vertex>
Result<Mesh<Scalar, Index>> Mesh<Scalar, Index>::build(const Vertex* vertices,
                                                       std::size_t vertex_count,
                                                       const Index* triangle_indices,
                                                       std::size_t index_count,
                                                       const BuildOptions& options) {
  if (vertices == nullptr && vertex_count != 0) {
    return detail::failure(Error::invalid_argument, "the vertex pointer is null");
  }
  auto position = [vertices](std::size_t i) -> const Vertex& { return vertices[i]; };
  return build_from_accessor(vertex_count, position, triangle_indices, index_count, options);
}

template <class Scalar, class Index>
template <class CoordinateScalar>
Result<Mesh<Scalar, Index>> Mesh<Scalar, Index>::build_strided(
    const CoordinateScalar* coordinates, std::size_t vertex_count, std::size_t stride_bytes,
    const Index* triangle_indices, std::size_t index_count, const BuildOptions& options) {
  static_assert(std::is_floating_point<CoordinateScalar>::value,
                "strided coordinates are float or double");
  if (coordinates == nullptr && vertex_count != 0) {
    return detail::failure(Error::invalid_argument, "the coordinate pointer is null");
  }
  if (stride_bytes < 3 * sizeof(CoordinateScalar)) {
    return detail::failure(Error::invalid_argument, "stride_bytes ", stride_bytes,
                           " is smaller than three coordinates (", 3 * sizeof(CoordinateScalar),
                           ")");
  }
  const auto* base = reinterpret_cast<const unsigned char*>(coordinates);
  auto position = [base, stride_bytes](std::size_t i) {
    std::array<CoordinateScalar, 3> p{};
    std::memcpy(p.data(), base + i * stride_bytes, sizeof p);  // no alignment assumed
    return p;
  };
  return build_from_accessor(vertex_count, position, triangle_indices, index_count, options);
}

template <class Scalar, class Index>
std::array<Scalar, 3> Mesh<Scalar, Index>::position(Index vertex) const {
  BILATERAL_MAP_ASSERT(contains(vertex));
  return from_frame(position_.data() + 3 * static_cast<std::size_t>(vertex));
}

template <class Scalar, class Index>
std::array<Scalar, 3> Mesh<Scalar, Index>::frame_position(Index vertex) const {
  BILATERAL_MAP_ASSERT(contains(vertex));
  const std::size_t v = static_cast<std::size_t>(vertex);
  return {position_[3 * v], position_[3 * v + 1], position_[3 * v + 2]};
}

template <class Scalar, class Index>
std::array<Index, 3> Mesh<Scalar, Index>::face_vertices(std::size_t face) const {
  BILATERAL_MAP_ASSERT(face < face_count());
  return {static_cast<Index>(corner(face, 0)), static_cast<Index>(corner(face, 1)),
          static_cast<Index>(corner(face, 2))};
}

template <class Scalar, class Index>
bool Mesh<Scalar, Index>::contains(Index vertex) const noexcept {
  if constexpr (std::is_signed<Index>::value) {
    if (vertex < 0) return false;
  }
  return static_cast<unsigned long long>(vertex) < vertex_count();
}

template <class Scalar, class Index>
Index Mesh<Scalar, Index>::canonical_vertex(Index vertex) const {
  BILATERAL_MAP_ASSERT(contains(vertex));
  return canonical_.empty() ? vertex
                            : static_cast<Index>(canonical_[static_cast<std::size_t>(vertex)]);
}

template <class Scalar, class Index>
std::size_t Mesh<Scalar, Index>::component_of(Index vertex) const {
  return vertex_component_[static_cast<std::size_t>(canonical_vertex(vertex))];
}
