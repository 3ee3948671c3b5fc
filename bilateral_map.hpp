// bilateral_map.hpp - bilateral maps for partial shape matching, in one header.
//
// Implements the descriptor of O. van Kaick, H. Zhang, G. Hamarneh, "Bilateral Maps for
// Partial Matching", Computer Graphics Forum 2013: a histogram of face areas over the region
// of interest (ROI) that lies between two surface points p and q, binned by geodesic
// distance from p. Also the paper's applications: correspondence by voting (Section 4.1)
// and shape retrieval (Section 4.2), and its single-point baseline (the geodesic map).
//
// MIT License. Copyright (c) 2026 the bilateral_map developers. See LICENSE.
//
// Usage: #include "bilateral_map.hpp" (C++17, standard library only, no exceptions needed).
//
//   auto mesh = bilateral_map::Mesh<double, std::uint32_t>::build(vertices, nv, indices, ni);
//   if (!mesh) { std::puts(mesh.status().message().c_str()); return 1; }
//   auto fields = bilateral_map::farthest_point_fields(*mesh, 50);
//   if (!fields) { std::puts(fields.status().message().c_str()); return 1; }
//   auto maps = bilateral_map::bilateral_maps(*mesh, *fields);  // check it before use, too
//
// Macros the user may define before including:
//   BILATERAL_MAP_ASSERT(condition)  checks programmer errors (a Result read while it holds
//                                    an error, ...). Default: assert(condition).
//   BILATERAL_MAP_NO_THREADS         for platforms without std::thread: <thread> is not
//                                    included and every batch runs on the caller's thread,
//                                    whatever BatchOptions::threads says (the results are
//                                    the same for every thread count anyway).
//
// Contents, in the order data flows:
//   1. configuration and version        5. geodesics (indexed binary heap, Dijkstra)
//   2. errors as values                 6. sampling (farthest points, distance fields)
//   3. vertex and index adaptation      7. descriptor (bilateral map, geodesic map)
//   4. mesh (validation, half-edges)    8. batch (all pairs, threads)
//   9. matching (voting)               10. retrieval (set distance, ranking, collections)
//                                      11. signature files
//                                      12. dense correspondence

#ifndef BILATERAL_MAP_HPP_INCLUDED
#define BILATERAL_MAP_HPP_INCLUDED

// ============================================================================================
// 1. Configuration and version
// ============================================================================================

#define BILATERAL_MAP_VERSION_MAJOR 0
#define BILATERAL_MAP_VERSION_MINOR 2
#define BILATERAL_MAP_VERSION_PATCH 0
#define BILATERAL_MAP_VERSION                                                \
  (BILATERAL_MAP_VERSION_MAJOR * 10000 + BILATERAL_MAP_VERSION_MINOR * 100 + \
   BILATERAL_MAP_VERSION_PATCH)

#ifndef BILATERAL_MAP_ASSERT
#include <cassert>
#define BILATERAL_MAP_ASSERT(condition) assert(condition)
#endif

// Whether this build has exceptions: without them there is nothing for the thread pool to
// carry back to the caller (undefined again at the end of the header).
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS) || defined(_CPPUNWIND)
#define BILATERAL_MAP_EXCEPTIONS 1
#include <exception>
#else
#define BILATERAL_MAP_EXCEPTIONS 0
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#ifndef BILATERAL_MAP_NO_THREADS
#include <thread>
#endif
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace bilateral_map {
inline namespace v0_2 {

// ============================================================================================
// 2. Errors as values
// ============================================================================================
// No function in this header throws on bad input: every function that can fail on the
// caller's data returns a Status or a Result<T> whose message names the offending element
// (vertex, face, edge, option) in the caller's own numbering. The header itself has no
// throw. What it cannot turn into a value is the standard library's: running out of memory
// (std::bad_alloc, or termination under -fno-exceptions), and whatever the caller's own code
// throws from inside a call (a vertex accessor, a progress callback) passes through.

enum class Error : std::uint8_t {
  none = 0,
  empty_mesh,             // no vertices or no triangles left
  bad_index_count,        // the index count is not a multiple of 3
  index_out_of_range,     // a face or a query names a vertex that does not exist
  non_finite_coordinate,  // a vertex coordinate is NaN or infinite
  too_large,              // more elements than the index type (or 32-bit internal ids) can hold
  non_manifold_edge,      // an edge shared by more than two faces (NonManifoldPolicy::reject)
  non_orientable,         // no consistent orientation exists (a Moebius strip, ...)
  invalid_argument,       // an option or a value outside its domain
  cancelled,              // a progress callback asked to stop
};

inline const char* error_name(Error code) noexcept {
  switch (code) {
    case Error::none: return "none";
    case Error::empty_mesh: return "empty_mesh";
    case Error::bad_index_count: return "bad_index_count";
    case Error::index_out_of_range: return "index_out_of_range";
    case Error::non_finite_coordinate: return "non_finite_coordinate";
    case Error::too_large: return "too_large";
    case Error::non_manifold_edge: return "non_manifold_edge";
    case Error::non_orientable: return "non_orientable";
    case Error::invalid_argument: return "invalid_argument";
    case Error::cancelled: return "cancelled";
  }
  return "unknown";
}

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error code, std::string message) : code_(code), message_(std::move(message)) {}
  bool ok() const noexcept { return code_ == Error::none; }
  explicit operator bool() const noexcept { return ok(); }
  Error code() const noexcept { return code_; }
  const std::string& message() const noexcept { return message_; }

 private:
  Error code_ = Error::none;
  std::string message_;
};

// A value or the Status that says why there is none. Read it only after checking: value() on
// an error is a programmer error (BILATERAL_MAP_ASSERT). On a temporary Result, value() and *
// move the value out and return it by value, so `Mesh m = *Mesh::build(...)` moves and
// `const Mesh& m = *Mesh::build(...)` binds to a value that lives as long as m.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}         // NOLINT: implicit on purpose
  Result(Status status) : status_(std::move(status)) {  // NOLINT
    BILATERAL_MAP_ASSERT(!status_.ok() && "a Result is built from a failed Status only");
  }
  bool ok() const noexcept { return status_.ok(); }
  explicit operator bool() const noexcept { return ok(); }
  const Status& status() const noexcept { return status_; }
  const T& value() const& {
    BILATERAL_MAP_ASSERT(ok());
    return value_;
  }
  T& value() & {
    BILATERAL_MAP_ASSERT(ok());
    return value_;
  }
  T value() && {
    BILATERAL_MAP_ASSERT(ok());
    return std::move(value_);
  }
  // The value, or `fallback` when there is none.
  T value_or(T fallback) const& { return ok() ? value_ : std::move(fallback); }
  T value_or(T fallback) && { return ok() ? std::move(value_) : std::move(fallback); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  T operator*() && { return std::move(*this).value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  T value_{};
  Status status_;
};

namespace detail {

inline void append_part(std::string& out, const char* part) { out += part; }
inline void append_part(std::string& out, const std::string& part) { out += part; }
inline void append_part(std::string& out, char part) { out += part; }
template <class T>
void append_part(std::string& out, const T& part) {
  static_assert(std::is_arithmetic<T>::value, "message parts are strings or numbers");
  if constexpr (std::is_floating_point<T>::value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", static_cast<double>(part));
    out += buffer;
  } else if constexpr (std::is_signed<T>::value) {
    out += std::to_string(static_cast<long long>(part));
  } else {
    out += std::to_string(static_cast<unsigned long long>(part));
  }
}

template <class... Parts>
Status failure(Error code, const Parts&... parts) {
  std::string message;
  (append_part(message, parts), ...);
  return Status(code, std::move(message));
}

// The checks every numeric option goes through, so that each message reads the same.
inline Status check_positive(const char* name, double value) {
  if (value > 0 && std::isfinite(value)) return {};
  return failure(Error::invalid_argument, name, " must be finite and > 0, got ", value);
}
inline Status check_non_negative(const char* name, double value) {
  if (value >= 0 && std::isfinite(value)) return {};
  return failure(Error::invalid_argument, name, " must be finite and >= 0, got ", value);
}

inline Status cancelled() {
  return failure(Error::cancelled, "cancelled by the progress callback");
}

}  // namespace detail

// ============================================================================================
// 3. Vertex and index adaptation
// ============================================================================================
// The caller's vertex type is read once, at build time, through coordinate(): a struct with
// x, y, z members (glm, most engines), or anything with operator[] (float[3], std::array,
// Eigen vectors). Interleaved buffers go through Mesh::build_strided. After the build the
// library works on its own structure-of-arrays storage, so the hot loops never see user types.

namespace detail {

template <class V, class = void>
struct has_xyz_members : std::false_type {};
template <class V>
struct has_xyz_members<
    V, std::void_t<decltype(std::declval<const V&>().x), decltype(std::declval<const V&>().y),
                   decltype(std::declval<const V&>().z)>> : std::true_type {};

// The argument type of operator[]: size_type for standard containers, int otherwise (raw
// arrays, Eigen's signed Index), so that no sign conversion warns in the caller's build.
template <class V, class = void>
struct subscript_argument {
  using type = int;
};
template <class V>
struct subscript_argument<V, std::void_t<typename V::size_type>> {
  using type = typename V::size_type;
};

template <class V, class = void>
struct has_subscript : std::false_type {};
template <class V>
struct has_subscript<V, std::void_t<decltype(std::declval<const V&>()[0])>> : std::true_type {};

template <class T>
constexpr T infinity() noexcept {
  return std::numeric_limits<T>::infinity();
}

// The largest vertex index a caller's index type can express.
template <class Index>
constexpr unsigned long long index_capacity() noexcept {
  return static_cast<unsigned long long>(std::numeric_limits<Index>::max());
}

}  // namespace detail

// The mesh's own ids of vertices, edges, half-edges and faces, as the half-edge accessors,
// the solver's unchecked interface and RegionOfInterest::faces hand them out. A vertex's id
// is the caller's vertex number; a face's maps back through Mesh::input_face(). 32 bits hold
// 1.4 billion triangles; the build refuses anything larger instead of wrapping.
using Id = std::uint32_t;
constexpr Id no_id = std::numeric_limits<Id>::max();
// "None" has one name per type: no_id for the mesh's own ids (faces, half-edges, internal
// vertices), npos for a position in a list (a feature, a map, a shape), and no_vertex<Index>
// for a caller's vertex. The build refuses a mesh whose vertex count reaches no_vertex, so it
// never names a vertex.
constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
template <class Index>
constexpr Index no_vertex = std::numeric_limits<Index>::max();

// One coordinate (axis 0, 1, 2) of a caller's vertex, as double.
template <class Vertex>
double coordinate(const Vertex& vertex, int axis) {
  if constexpr (detail::has_xyz_members<Vertex>::value) {
    return static_cast<double>(axis == 0 ? vertex.x : axis == 1 ? vertex.y : vertex.z);
  } else {
    static_assert(detail::has_subscript<Vertex>::value,
                  "a vertex type needs x, y, z members or operator[] (or use build_strided)");
    return static_cast<double>(
        vertex[static_cast<typename detail::subscript_argument<Vertex>::type>(axis)]);
  }
}

// ============================================================================================
// 4. Mesh: validation, repair, half-edge graph
// ============================================================================================
// Mesh<Scalar, Index> is built once from the caller's buffers and then shared, read-only, by
// every query (it is safe to use from several threads at once). Scalar (float or double) is
// the type of all lengths, areas and distances; Index is the caller's index type, in which
// every result speaks. Internally faces are numbered 0..face_count()-1 in the caller's order,
// minus the faces the build dropped (input_face() maps back).
//
// Vertex ids are the caller's. With welding, a vertex merged into another keeps its id but
// leaves the graph: every query on it is answered for its canonical_vertex() instead.

enum class NonManifoldPolicy : std::uint8_t {
  reject,      // an edge with more than two faces is an error naming the edge and its faces
  drop_faces,  // keep the first two faces (in input order) on such an edge, drop the rest
};

// How each connected component is oriented. Faces are always made to agree across their
// shared edges (the input's first face of a component sets the way); `outward` then turns a
// whole component over when its signed volume about its own centroid is negative. For a
// closed surface that is exact; for an open one (a scan, a cut shape) it is a heuristic that
// holds while the surface still wraps around its centroid; a flat one (volume below 1e-6 of
// area^1.5) stays as given. Only oriented maps
// (MapOptions::sides = 2) depend on it: every distance and area is the same either way.
// What to do when no orientation agrees across every edge (a Moebius strip, a scan whose
// repair left a twisted band). Distances, areas and the paper's maps need no orientation.
enum class NonOrientablePolicy : std::uint8_t {
  reject,  // default: an error naming two faces that disagree and their edge
  seam,    // orient along a breadth-first spanning tree of faces; an edge whose two faces
           // still disagree becomes a seam: it stays in the graph (distances cross it), but
           // its half-edges get no twin, and oriented maps (sides = 2) are refused on the mesh
};

enum class Orientation : std::uint8_t {
  outward,     // default: components face outward, so oriented maps of two shapes compare
  consistent,  // each component as its first face in the input says
};

// The graph every distance is measured on. Edge paths zig-zag: they overestimate geodesic
// distance by several percent, and by how much depends on the triangulation. Unfolded arcs
// are straight segments across strips of triangles laid flat, so every arc is a path on the
// surface (distances never fall below the exact geodesic) and most of the zig-zag goes.
enum class Graph : std::uint8_t {
  edges,     // the mesh's edges, with Euclidean lengths: the paper's convention, the default
  unfolded,  // plus, across every interior edge (a, b) with faces (a, b, c) and (b, a, d),
             // the arc c-d of the two triangles unfolded into one plane, where that straight
             // segment crosses the edge (a at the origin, b on +x, c above, d below; c'd'
             // must cross the open segment (0, |ab|)); an existing edge c-d stays
  strips,    // plus the straight segments across strips of up to `strip_depth` edges, where
             // the unfolded segment stays inside the strip (docs/conventions.md, Distances)
};

struct BuildOptions {
  NonManifoldPolicy non_manifold = NonManifoldPolicy::reject;
  NonOrientablePolicy non_orientable = NonOrientablePolicy::reject;
  // Merge vertices closer than weld_distance (0: exactly coincident), as game meshes split
  // along UV seams; without it a seam cuts the surface and the geodesics around it.
  bool weld = false;
  double weld_distance = 0.0;
  Orientation orientation = Orientation::outward;
  Graph graph = Graph::edges;
  std::size_t strip_depth = 3;  // Graph::strips: edges a segment may cross (2 to 8)
};

// What the build changed or found; every count is of the caller's elements.
struct BuildReport {
  std::size_t input_vertices = 0;
  std::size_t input_faces = 0;
  std::size_t degenerate_faces_dropped = 0;  // a face listing a vertex twice
  std::size_t duplicate_faces_dropped = 0;   // same three vertices as an earlier face
  std::size_t non_manifold_faces_dropped = 0;
  std::size_t faces_reoriented = 0;           // flipped to agree with their neighbours
  std::size_t components_turned_outward = 0;  // turned over whole (Orientation::outward)
  std::size_t vertices_welded = 0;            // merged into another vertex
  std::size_t isolated_vertices = 0;          // in no face (after welding)
  std::size_t unfolded_arcs = 0;              // arcs beyond the edges (Graph::unfolded, ::strips)
  std::size_t boundary_edges = 0;
  std::size_t orientation_seams = 0;  // edges whose faces disagree (NonOrientablePolicy::seam)
  std::size_t components = 0;         // connected components of the faces
};

template <class Scalar = double, class Index = std::uint32_t>
class Mesh {
  static_assert(std::is_same<Scalar, float>::value || std::is_same<Scalar, double>::value,
                "Scalar must be float or double");
  static_assert(std::is_integral<Index>::value && !std::is_same<Index, bool>::value,
                "Index must be an integer type");

 public:
  using scalar_type = Scalar;
  using index_type = Index;

  // An array of the caller's vertices (see coordinate()) and of 3 indices per triangle.
  template <class Vertex>
  static Result<Mesh> build(const Vertex* vertices, std::size_t vertex_count,
                            const Index* triangle_indices, std::size_t index_count,
                            const BuildOptions& options = {});
  // Coordinates x, y, z at `coordinates + i * stride_bytes` (interleaved vertex buffers).
  template <class CoordinateScalar>
  static Result<Mesh> build_strided(const CoordinateScalar* coordinates, std::size_t vertex_count,
                                    std::size_t stride_bytes, const Index* triangle_indices,
                                    std::size_t index_count, const BuildOptions& options = {});
  // position(i) returns anything coordinate() reads. The other two builds call this one.
  template <class PositionFn>
  static Result<Mesh> build_from_accessor(std::size_t vertex_count, PositionFn&& position,
                                          const Index* triangle_indices, std::size_t index_count,
                                          const BuildOptions& options = {});

  // Sizes and the build report.
  std::size_t vertex_count() const noexcept { return vertex_count_; }
  std::size_t face_count() const noexcept { return face_source_.size(); }
  std::size_t edge_count() const noexcept { return edge_length_.size(); }
  std::size_t half_edge_count() const noexcept { return half_edge_origin_.size(); }
  std::size_t component_count() const noexcept { return report_.components; }
  const BuildReport& report() const noexcept { return report_; }

  // The mesh's identity: a hash of its positions, its faces as oriented and its graph. Fields,
  // map sets and signatures record the id of the mesh they were made on, and every function
  // that takes them with a mesh refuses another mesh's (a re-posed copy has another id).
  std::uint64_t id() const noexcept { return id_; }
  // The graph distances are measured on (BuildOptions::graph, ::strip_depth for strips).
  Graph graph() const noexcept { return graph_; }
  std::size_t strip_depth() const noexcept { return graph_ == Graph::strips ? strip_depth_ : 0; }

  // Geometry, in the caller's vertex ids and the mesh's face ids (Id). Like operator[], these
  // accessors do not check their argument (BILATERAL_MAP_ASSERT does, in debug builds): a
  // vertex must satisfy contains(), a face id be below face_count(), a half-edge id below
  // half_edge_count(). They take std::size_t, so loop counters and Ids both pass.
  std::array<Scalar, 3> position(Index vertex) const;
  std::array<Index, 3> face_vertices(std::size_t face) const;
  std::size_t input_face(std::size_t face) const {
    BILATERAL_MAP_ASSERT(face < face_count());
    return face_source_[face];
  }
  Scalar face_area(std::size_t face) const {
    BILATERAL_MAP_ASSERT(face < face_count());
    return face_area_[face];
  }
  const std::vector<Scalar>& face_areas() const noexcept { return face_area_; }
  // The mean of the face's three corners.
  std::array<Scalar, 3> face_centroid(std::size_t face) const {
    BILATERAL_MAP_ASSERT(face < face_count());
    return {face_centroid_[3 * face], face_centroid_[3 * face + 1], face_centroid_[3 * face + 2]};
  }
  // The sum over the faces (a, b, c) around the vertex of (x_b - x_a) x (x_c - x_a): twice
  // the area-weighted normal, facing the way the faces are oriented (zero in no face).
  std::array<Scalar, 3> vertex_normal(Index vertex) const {
    const std::size_t v = static_cast<std::size_t>(canonical_vertex(vertex));  // asserts the id
    return {vertex_normal_[3 * v], vertex_normal_[3 * v + 1], vertex_normal_[3 * v + 2]};
  }
  Scalar total_area() const noexcept { return total_area_; }
  Scalar longest_edge() const noexcept { return longest_edge_; }
  bool contains(Index vertex) const noexcept;
  Index canonical_vertex(Index vertex) const;
  // Connected components of the faces through shared edges. A vertex where several of them
  // meet (a bow-tie) belongs to the lowest; a vertex in no face to component_count().
  std::size_t component_of(Index vertex) const;
  std::size_t face_component(std::size_t face) const {
    BILATERAL_MAP_ASSERT(face < face_count());
    return face_component_[face];
  }

  // The half-edge graph. Half-edge 3f+k runs from corner k of face f to corner k+1.
  Id origin(Id half_edge) const { return half_edge_origin_[half_edge]; }
  Id twin(Id half_edge) const { return half_edge_twin_[half_edge]; }  // no_id on a boundary or seam
  static Id next(Id half_edge) { return half_edge - half_edge % 3 + (half_edge + 1) % 3; }
  static Id face_of(Id half_edge) { return half_edge / 3; }
  Id edge_of(Id half_edge) const { return half_edge_edge_[half_edge]; }
  Scalar edge_length(Id edge) const { return edge_length_[edge]; }

  // The vertex star, derived from the half-edges and laid out for Dijkstra: each arc is a
  // neighbour and the Euclidean length of the edge to it.
  struct Arc {
    Id to;
    Scalar length;
  };
  const Arc* arcs_begin(Id vertex) const { return arcs_.data() + arc_offset_[vertex]; }
  const Arc* arcs_end(Id vertex) const { return arcs_.data() + arc_offset_[vertex + 1]; }
  const Id* faces_begin(Id vertex) const { return vertex_faces_.data() + face_offset_[vertex]; }
  const Id* faces_end(Id vertex) const { return vertex_faces_.data() + face_offset_[vertex + 1]; }
  Id corner(std::size_t face, int k) const {
    return half_edge_origin_[3 * face + static_cast<std::size_t>(k)];
  }
  // Vertices merged away by welding, with the vertex that stands for each.
  const std::vector<std::pair<Id, Id>>& welded() const noexcept { return welded_; }

 private:
  struct Builder;

  std::size_t vertex_count_ = 0;
  std::vector<Scalar> position_;  // 3 per caller vertex
  std::vector<Id> canonical_;     // per caller vertex; empty when nothing was welded
  std::vector<std::pair<Id, Id>> welded_;
  std::vector<std::size_t> face_source_;  // caller's face index of each kept face
  std::vector<Id> half_edge_origin_;
  std::vector<Id> half_edge_twin_;
  std::vector<Id> half_edge_edge_;
  std::vector<Scalar> edge_length_;
  std::vector<Scalar> face_area_;
  std::vector<Scalar>
      face_centroid_;  // 3 per face: the sides of oriented maps read it in face order
  std::vector<Scalar> vertex_normal_;  // 3 per vertex
  std::vector<Id> arc_offset_;
  std::vector<Arc> arcs_;
  std::vector<Id> face_offset_;
  std::vector<Id> vertex_faces_;
  std::vector<Id> vertex_component_;
  std::vector<Id> face_component_;
  std::uint64_t id_ = 0;
  Graph graph_ = Graph::edges;
  std::size_t strip_depth_ = 0;
  Scalar total_area_ = 0;
  Scalar longest_edge_ = 0;
  BuildReport report_;
};

// ============================================================================================
// 5. Geodesics: indexed binary heap and Dijkstra
// ============================================================================================
// Geodesic distance here is the shortest-path distance on the vertex-edge graph with
// Euclidean edge lengths, as the paper computes it (Section 3, "Complexity"). Unreachable
// vertices (another component, or beyond a search bound) are at +infinity.

namespace detail {

// A binary min-heap of (distance, vertex) with decrease-key: every vertex sits in the heap
// at most once, so the heap never holds more than the frontier.
template <class Scalar>
class IndexedHeap {
 public:
  struct Entry {
    Scalar key;
    Id vertex;
  };
  void resize(std::size_t vertex_count) {
    slot_.assign(vertex_count, no_id);
    entries_.clear();
  }
  bool empty() const noexcept { return entries_.empty(); }
  Scalar top_key() const noexcept { return entries_.front().key; }
  // Inserts the vertex, or lowers its key if it is already in.
  void push_or_decrease(Id vertex, Scalar key);
  Entry pop();
  // Empties the heap, touching only what is still in it.
  void clear();

 private:
  void sift_up(std::size_t slot);
  void place(std::size_t slot, const Entry& entry) {
    entries_[slot] = entry;
    slot_[entry.vertex] = static_cast<Id>(slot);
  }
  std::vector<Entry> entries_;
  std::vector<Id> slot_;  // per vertex: position in entries_, or no_id
};

}  // namespace detail

// A reusable Dijkstra solver over one mesh: warm runs allocate nothing, and resetting costs
// nothing: each run stamps the vertices it reaches. One per thread; the mesh is shared. The
// solver keeps a pointer to the mesh: the mesh must outlive it (and must not be moved).
template <class Scalar, class Index>
class GeodesicSolver {
 public:
  explicit GeodesicSolver(const Mesh<Scalar, Index>& mesh);

  // Distances from the nearest of the sources. With a bound, the search stops once the
  // frontier passes it: vertices farther than `bound` read as +infinity.
  Status run(const Index* sources, std::size_t source_count,
             Scalar bound = std::numeric_limits<Scalar>::infinity());
  Status run(Index source, Scalar bound = std::numeric_limits<Scalar>::infinity()) {
    return run(&source, 1, bound);
  }

  // The last run's distance to a vertex (+inf: unreachable, or beyond the bound).
  Result<Scalar> distance(Index vertex) const;
  // The shortest path from the nearest source to `target`, source first; empty if unreachable.
  Result<std::vector<Index>> path_to(Index target) const;

  // Unchecked interface on internal ids, for the library's own loops. A bounded run keeps
  // its frontier, so extend() can settle further without starting again. With
  // source_labels, every settled vertex carries, instead of its predecessor, the label of the
  // source whose search set its final distance (equal distances: the smaller label), read by
  // label_id(); path_to() and predecessor_id() then have nothing to say.
  void run_ids(const Id* sources, std::size_t source_count, Scalar bound,
               const Id* source_labels = nullptr);
  void extend(Scalar bound);
  // A search from one source that reaches only the vertices it finds nearer than cap[v] (the
  // cell of a new farthest-point sample, say): their distances are exact, and settled() lists
  // them; every other vertex reads as unreached.
  void run_capped(Id source, const Scalar* cap);
  Id label_id(Id vertex) const {
    BILATERAL_MAP_ASSERT(labelled_);
    return nodes_[vertex].link;
  }
  bool is_settled(Id vertex) const { return nodes_[vertex].stamp == settled_mark(); }
  Scalar distance_id(Id vertex) const {
    return is_settled(vertex) ? nodes_[vertex].distance : std::numeric_limits<Scalar>::infinity();
  }
  Id predecessor_id(Id vertex) const {
    BILATERAL_MAP_ASSERT(!labelled_);
    return is_settled(vertex) ? nodes_[vertex].link : no_id;
  }
  // Vertices whose distance is final, in the order Dijkstra settled them (non-decreasing).
  const std::vector<Id>& settled() const noexcept { return settled_; }
  const Mesh<Scalar, Index>& mesh() const noexcept { return *mesh_; }

 private:
  void next_run();

  const Mesh<Scalar, Index>* mesh_;
  // Per vertex, together so that a relaxation touches one cache line (16 bytes for double).
  // `link` is the predecessor, or in a labelled run the label. `stamp` says whether the
  // current run reached (run_) or settled (run_ + 1) the vertex; anything older reads as
  // unreached, so a new run needs no clearing.
  struct Node {
    Scalar distance;
    Id link;
    std::uint32_t stamp;
  };
  bool reached(const Node& node) const { return node.stamp >= run_; }
  std::uint32_t settled_mark() const { return run_ + 1; }
  std::vector<Node> nodes_;
  std::uint32_t run_ = 0;  // even; advances by 2 per run
  detail::IndexedHeap<Scalar> heap_;
  std::vector<Id> settled_;
  bool labelled_ = false;
  template <bool Labelled, bool Capped = false>
  void settle(Scalar bound, const Scalar* cap = nullptr);
};

// One-shot distances from the nearest of the sources to every vertex (+inf: unreachable).
template <class Scalar, class Index>
Result<std::vector<Scalar>> geodesic_distances(
    const Mesh<Scalar, Index>& mesh, const std::vector<Index>& sources,
    Scalar bound = std::numeric_limits<Scalar>::infinity());
// The shortest path from source to target (both included); empty if unreachable.
template <class Scalar, class Index>
Result<std::vector<Index>> shortest_path(const Mesh<Scalar, Index>& mesh, Index source,
                                         Index target);
// A face's value of a vertex field: the mean of its three vertex values (+inf if any is).
template <class Scalar, class Index>
Result<std::vector<Scalar>> face_values(const Mesh<Scalar, Index>& mesh,
                                        const std::vector<Scalar>& vertex_values);

// ============================================================================================
// 6. Sampling: feature points and their distance fields
// ============================================================================================
// Every descriptor of a point set needs each point's full distance field, its shortest-path
// tree (to recover paths) and its face distances. GeodesicFields holds them, n x V, once.

struct BatchOptions {
  // Worker threads for the batch functions (0: one per hardware thread). Results are
  // bit-identical for every count: work is split by source or by row, never by reduction.
  unsigned threads = 1;
  // Called from the calling thread with (done, total); returning false cancels the work,
  // which then returns Error::cancelled. What it throws (or the work throws in a worker,
  // std::bad_alloc say) stops every worker, and once they have joined, the call rethrows it.
  std::function<bool(std::size_t done, std::size_t total)> progress;
};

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
  // The path from source i to target in source i's shortest-path tree, source first; empty
  // if unreachable.
  Result<std::vector<Index>> path(std::size_t i, Index target) const;
};

struct SamplingOptions {
  // The first sample. Default (-1): the lowest-numbered vertex of the component with the
  // largest area. Samples are taken on the first sample's connected component.
  long long seed = -1;
  BatchOptions batch;
};

// Deterministic geodesic farthest-point sampling: each next sample is the vertex farthest
// from those chosen (ties: lowest id). The samples are chosen on the caller's thread, each
// by a search that stops where an earlier sample is nearer; then their full fields are
// computed on batch.threads, as geodesic_fields() does (the same bits for every count).
template <class Scalar, class Index>
Result<GeodesicFields<Scalar, Index>> farthest_point_fields(const Mesh<Scalar, Index>& mesh,
                                                            std::size_t count,
                                                            const SamplingOptions& options = {});
// The fields of the caller's own points (validated; welded duplicates map to their canonical
// vertex). One Dijkstra per point, spread over options.threads.
template <class Scalar, class Index>
Result<GeodesicFields<Scalar, Index>> geodesic_fields(const Mesh<Scalar, Index>& mesh,
                                                      const std::vector<Index>& points,
                                                      const BatchOptions& options = {});

// ============================================================================================
// 7. Descriptor: the bilateral map (paper Section 3) and the geodesic map (Section 4.1)
// ============================================================================================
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

// The ROI of one ordered pair: its faces (mesh face ids) with the bin of each, and the path.
// A face's bin is ((along * sides) + side) * across + across_bin, as in the maps.
template <class Scalar, class Index>
struct RegionOfInterest {
  MapState state = MapState::empty_region;
  Scalar delta = 0;
  std::vector<Index> path;  // p ... q
  std::vector<Id> faces;    // in the order the region was collected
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
Result<Map<Scalar>> pair_map(const Mesh<Scalar, Index>& mesh, Index p, Index q,
                             const MapOptions& options = {},
                             const std::vector<Scalar>* face_property = nullptr);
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

// ============================================================================================
// 8. Batch: all pairs from shared fields
// ============================================================================================

// The n(n-1) maps of the fields' sources: n Dijkstra runs for the fields, then per unordered
// pair one sweep of the face arrays, plus (path region) one search bounded to the region's
// reach around the path; (p, q) and (q, p) share both.
template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> bilateral_maps(const Mesh<Scalar, Index>& mesh,
                                             const GeodesicFields<Scalar, Index>& fields,
                                             const MapOptions& options = {},
                                             const BatchOptions& batch = {},
                                             const std::vector<Scalar>* face_property = nullptr);

template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> geodesic_maps(const Mesh<Scalar, Index>& mesh,
                                            const GeodesicFields<Scalar, Index>& fields,
                                            const GeodesicMapOptions& options = {},
                                            const std::vector<Scalar>* face_property = nullptr);

// ============================================================================================
// 9. Matching: voting (paper Section 4.1) and consistent correspondence (eq. 2-3)
// ============================================================================================
// Voting: each bilateral map (p, q) of shape A votes for the point matches p->r and q->s
// implied by its nearest map (r, s) of shape B under the L1 norm. Each feature of A takes the
// feature of B with most votes; then each feature of B keeps only the A feature with most votes
// for it (one-to-one). Matches are ranked by votes; ties go to the lower A feature index.

template <class Scalar, class Index>
struct Match {
  Index a = 0;                // vertex of shape A
  Index b = 0;                // vertex of shape B
  std::size_t votes = 0;      // voting (and consistent): the votes for this match; nearest: 0
  Scalar distance = 0;        // nearest matching: L1 distance of the two descriptors; else 0
  std::size_t feature_a = 0;  // index of a in A's feature points
  std::size_t feature_b = 0;  // the feature of B it was matched to (consistent: b lies near it)
  Scalar score = 0;           // consistent matching: the match's confidence in [0, 1]; else 0
};

// The nearest descriptor of a set to a query under L1, exactly as a brute-force scan finds it
// (smallest distance, then lowest index), but pruned by three lower bounds on the L1 distance
// |x - y|_1: candidates are visited in order of a one-dimensional key whose gap bounds it; a
// candidate whose block sums (8 runs of bins) differ by more than the best so far is skipped;
// and each remaining distance stops accumulating once it passes the best.
template <class Scalar>
class NearestMap {
 public:
  NearestMap() = default;
  template <class Index>
  explicit NearestMap(const MapSet<Scalar, Index>& set);
  // (map index in the set, L1 distance); (npos, +inf) if the set has no defined map.
  // A hint (a map index of the set: say the answer to a similar query) changes nothing
  // but the speed: the search starts with the hint's distance as the best so far.
  std::pair<std::size_t, Scalar> nearest(const Scalar* query, std::size_t hint = npos) const;
  std::size_t size() const noexcept { return ids_.size(); }

 private:
  static constexpr std::size_t blocks = 8;
  Scalar key_of(const Scalar* descriptor) const;
  std::array<Scalar, blocks> block_sums(const Scalar* descriptor) const;
  std::size_t bins_ = 0;
  std::vector<Scalar> values_;  // defined descriptors, sorted by key, contiguous
  std::vector<Scalar> keys_;
  std::vector<std::array<Scalar, blocks>> block_sums_;
  std::vector<std::size_t> ids_;
  std::vector<std::size_t> row_of_id_;  // per map index of the set: its row, or npos
  Scalar largest_mass_ = 0;             // the largest sum of |values| of a stored descriptor
};

template <class Scalar, class Index>
Result<std::vector<Match<Scalar, Index>>> vote_correspondence(const MapSet<Scalar, Index>& a,
                                                              const MapSet<Scalar, Index>& b,
                                                              const BatchOptions& batch = {});
// The paper's single-point baseline: each feature of A takes the feature of B with the
// nearest descriptor (geodesic maps); ranked by distance, ties by A feature index.
template <class Scalar, class Index>
Result<std::vector<Match<Scalar, Index>>> nearest_correspondence(const MapSet<Scalar, Index>& a,
                                                                 const MapSet<Scalar, Index>& b);

// Consistent correspondence: matches that fit together, by the paper's objective (Section
// 3, eq. 2 with the bilateral term of eq. 3), which its authors propose and do not evaluate.
// Over the pairs of matches p -> pi(p), q -> pi(q) of a correspondence pi, its two terms are
//   delta(p, q) = (|D(p,q) - D(pi(p),pi(q))|_1 + |D(q,p) - D(pi(q),pi(p))|_1) / 2   (eq. 3: the
//                 bilateral maps of both directions; 2 where a map is undefined), and
//   gamma(p, q) = |s d_A(p, q) - d_B(pi(p), pi(q))|                               (eq. 2),
// s the scale from A to B. With oriented maps delta also tells left from right: a mirrored pair
// of matches costs what a wrong one does. Minimising the sum is NP-hard; the heuristic is
// spectral matching (Leordeanu and Hebert 2005, the paper's [LH05]) on candidates from the
// votes, a refinement over all of B's features, then a location of each match on B's mesh:
//   1. candidates: each feature of A with the `candidates` features of B that got most of its
//      votes (the votes of vote_correspondence);
//   2. the affinity of two candidate matches (p, r), (q, t), p != q, r != t:
//      exp(-(delta / sigma_delta)^2 - alpha (gamma / sigma_gamma)^2), each term over its
//      median on a matching that is mostly right (sigma_delta: the most-voted one; s and
//      sigma_gamma: step 3's), so the weights mean the same on any data; with alpha = 0 (the
//      default) the geodesic term enters at step 5 only;
//   3. the principal eigenvector of the affinity matrix by power iteration, then a greedy
//      one-to-one discretisation: the largest entry first, down to `discretise` of the largest;
//   4. refinement rounds: every feature of A takes the feature of B (among all of them) with
//      the largest support, its summed affinity with the other matches; then one-to-one by
//      support, keeping matches with at least `keep` of the best. The rounds stop when nothing
//      changes. A feature of A with no counterpart on B (a part B lacks) finds no support and is
//      left out;
//   5. location: each match p -> r moves from the feature r to the vertex of B, within the
//      spacing of B's features from r, whose distances to the images of p's `neighbours`
//      nearest other matches best agree with p's (L1, times s): eq. (2)'s geodesic term for p,
//      minimised over B's vertices. A match is then as fine as B's mesh, not B's sampling.
// Match::b is the located vertex and feature_b the feature of B it was found through; matches
// come best first by Match::score, the margin of a match's support over the next best feature
// of B, relative to its own (1: nothing else fits; 0: another feature fits as well), ties by
// feature of A. The defaults are the best of a study over TOSCA's 284 test pairs, complete and
// partial, and SCAPE's 71 (docs/evaluation.md): on feature pairs the geodesic term is mostly
// the features' sampling offset, which the maps' term, relative to the distance, is not.
struct ConsistentOptions {
  std::size_t candidates = 2;   // features of B per feature of A, the most voted (1 to 64)
  double alpha = 0;             // weight of the geodesic term in the affinity (>= 0)
  double discretise = 0.2;      // greedy discretisation down to this share of the largest entry
  std::size_t rounds = 5;       // refinement rounds at most (0: spectral matching alone)
  double keep = 0.3;            // a match stays while its support is this share of the best
  std::size_t neighbours = 20;  // matches that locate each match on B (0: stay on B's features)
  BatchOptions batch;
};

// maps_a and fields_a (and the B pair) must be of the same features on the same mesh: the
// bilateral maps of fields_a's sources, as bilateral_maps() makes them.
template <class Scalar, class Index>
Result<std::vector<Match<Scalar, Index>>> consistent_correspondence(
    const MapSet<Scalar, Index>& maps_a, const GeodesicFields<Scalar, Index>& fields_a,
    const MapSet<Scalar, Index>& maps_b, const GeodesicFields<Scalar, Index>& fields_b,
    const ConsistentOptions& options = {});

// ============================================================================================
// 10. Retrieval: set-to-set distance (paper Section 4.2, eq. 5)
// ============================================================================================

// The signature of a shape: the bilateral maps of its `points` farthest-point samples.
template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> retrieval_signature(const Mesh<Scalar, Index>& mesh,
                                                  std::size_t points = 20,
                                                  const MapOptions& options = {},
                                                  const BatchOptions& batch = {});
// Eq. (5): sum over F1 of the distance to the nearest map of F2, plus the same from F2 to F1.
// Undefined maps take no part; +inf when either set has no defined map.
template <class Scalar, class Index>
Result<Scalar> set_distance(const MapSet<Scalar, Index>& f1, const MapSet<Scalar, Index>& f2);
// The directed half of eq. (5), for partial queries: the mean over the query's defined maps of
// the distance to the nearest defined map of the shape. A part of a shape finds its maps in the
// whole, while the whole's maps that the part lacks, which the other half of eq. (5) adds,
// count for nothing; the mean (not the sum) lets queries of different sizes compare. +inf when
// either set has no defined map.
template <class Scalar, class Index>
Result<Scalar> partial_distance(const MapSet<Scalar, Index>& query,
                                const MapSet<Scalar, Index>& shape);

// Hubness: under eq. (5) a few shapes lie near everything, so on a collection of unlike
// shapes they come up for every query (Radovanovic, Nanopoulos, Ivanovic 2010). Rescaling
// each distance by how far the two shapes usually are from their own neighbours removes most
// of it: r_k(x) is the mean eq. (5) distance from x to its k nearest other shapes.
enum class Ranking : std::uint8_t {
  set_distance,   // eq. (5) as it is: the paper's Table 1, the default
  local_scaling,  // D(q, x) / sqrt(r_k(q) r_k(x))  (Zelnik-Manor and Perona 2004)
  csls,           // D(q, x) - (r_k(q) + r_k(x)) / 2  (Conneau et al. 2018)
  // For queries that are parts of shapes: partial_distance(q, x), plus a quarter of the mean
  // distance from the better half of x's maps to their nearest in q (the part of x that q
  // has). Radii of the directed distance (the k nearest members, towards or from a shape)
  // made it worse on every collection tried (docs/evaluation.md), so it has none: adding a
  // shape costs nothing.
  partial,
};

struct RankingOptions {
  Ranking ranking = Ranking::set_distance;
  std::size_t neighbours = 10;  // k of r_k (1 to 1024)
  // 0: every shape's eq. (5) distance is computed. n > 0: only the n shapes whose summaries
  // are nearest get one (eq. (5) between the maps of the first 6 points of each signature:
  // a coarser farthest-point sampling); the others are left out of the ranking, and r_k is
  // taken over the n. In a collection of more than 8n shapes, the summaries are compared only
  // among the 8n nearest by a vector of 80 values per shape (the histograms of where its maps'
  // quantiles lie), so that a query or an addition scans the collection in milliseconds.
  std::size_t shortlist = 0;
  static RankingOptions paper() { return {}; }
  // The recommended ranking for collections (docs/evaluation.md): local scaling, k = 10.
  static RankingOptions hub_aware() {
    RankingOptions options;
    options.ranking = Ranking::local_scaling;
    return options;
  }
};

// One result of a ranking: the shape, the score it was ordered by (increasing; ties: lower
// shape), and its distance to the query (eq. (5); with Ranking::partial, partial_distance,
// which the score adds the shape's side to).
template <class Scalar>
struct Ranked {
  std::size_t shape = 0;
  Scalar score = 0;
  Scalar distance = 0;
};

// r_k of a shape from its eq. (5) distances to the other shapes: the mean of the k smallest
// finite ones (of all, if fewer); +inf when none is finite.
template <class Scalar>
Scalar neighbourhood_radius(std::vector<Scalar> distances, std::size_t k);
// The score of distance d between shapes of radii r_query and r_shape. A pair with a radius
// that is zero or infinite (a shape with k exact copies, a collection of one) keeps d.
template <class Scalar>
Scalar ranking_score(Scalar d, Scalar r_query, Scalar r_shape, Ranking ranking);

// The collection ordered by the ranking's score against the query. For local scaling and
// CSLS it first computes every pairwise distance of the collection (n(n-1)/2 eq. (5)
// distances): for repeated queries build a Collection once.
template <class Scalar, class Index>
Result<std::vector<Ranked<Scalar>>> rank_collection(
    const MapSet<Scalar, Index>& query, const std::vector<MapSet<Scalar, Index>>& collection,
    const RankingOptions& ranking = {}, const BatchOptions& batch = {});

// How a collection's signatures are made, so that a query is made the same way.
struct SignatureRecipe {
  std::size_t points = 20;
  MapOptions maps;              // the layout of every signature's maps
  Graph graph = Graph::edges;   // the graph the meshes are built with (BuildOptions::graph)
  std::size_t strip_depth = 3;  // BuildOptions::strip_depth, for Graph::strips
  // The points of the queries' signatures (0: `points`). Members may be denser than queries:
  // a part's maps then find nearer ones in the whole (with 30-point members, 20-point queries
  // cut by 40% rank 0.855 top-3 on watertight10 against 0.800 with 20-point members,
  // docs/evaluation.md). Only the tools read it (a query can have any points).
  std::size_t query_points = 0;
};

// The recipe a signature was made with (its points and its maps' layout and graph): a
// collection of signatures read from files takes its first one's.
template <class Scalar, class Index>
SignatureRecipe signature_recipe(const MapSet<Scalar, Index>& set);

// One eq. (5) distance of a collection's build: between the member whose addition computed
// it and an earlier one.
template <class Scalar>
struct MemberDistance {
  std::size_t added = 0;
  std::size_t member = 0;
  Scalar distance = 0;
};

// Signatures held once, with each shape's k smallest distances to the others (its r_k), to
// be ranked against new shapes. Adding a shape computes its distances to the others (to the
// shortlist, with RankingOptions::shortlist; not at all for eq. (5), which needs no r_k).
// For a shape that already has k others it can only lower r_k: the new shape replaces the
// farthest of its k nearest when it is nearer; before that, r_k is the mean over all others.
template <class Scalar, class Index>
class Collection {
 public:
  Collection() = default;
  Collection(const SignatureRecipe& recipe, const RankingOptions& ranking);

  // Adds a signature made with the recipe (same points and layout), under a name of the
  // caller's (a file path, say). Fails, adding nothing, on another layout or a cancel.
  Status add(MapSet<Scalar, Index> signature, std::string name, const BatchOptions& batch = {});
  // The shapes ranked against the query; `exclude` (a member's index) leaves that member out
  // of the ranking and of the query's r_k, to rank a member against the others.
  Result<std::vector<Ranked<Scalar>>> rank(const MapSet<Scalar, Index>& query,
                                           const BatchOptions& batch = {},
                                           std::size_t exclude = npos) const;

  std::size_t size() const noexcept { return signatures_.size(); }
  const MapSet<Scalar, Index>& signature(std::size_t i) const { return signatures_[i]; }
  const std::string& name(std::size_t i) const { return names_[i]; }
  Scalar radius(std::size_t i) const;  // r_k of member i
  const SignatureRecipe& recipe() const noexcept { return recipe_; }
  const RankingOptions& ranking() const noexcept { return ranking_; }
  // The shortlist of the queries (and adds) from now on; the radii stay as they were made.
  void set_shortlist(std::size_t shortlist) noexcept { ranking_.shortlist = shortlist; }

  // Building in blocks, for batch engines (docs/tools.md). insert() adds a signature as add()
  // does but computes no distance; distances(first, last) computes the ones add() computes for
  // members first..last-1, each against the members before it (so blocks of members can be
  // computed apart, on other machines); offer() gives each distance to the r_k of both its
  // members. Inserting every member, then offering every block's distances, in any order,
  // makes the collection add() makes, to the bit.
  Status insert(MapSet<Scalar, Index> signature, std::string name);
  Result<std::vector<MemberDistance<Scalar>>> distances(std::size_t first, std::size_t last,
                                                        const BatchOptions& batch = {}) const;
  Status offer(const std::vector<MemberDistance<Scalar>>& distances);

 private:
  template <class S, class I>
  friend Result<std::vector<unsigned char>> save_collection(const Collection<S, I>& collection);
  template <class S, class I>
  friend Result<Collection<S, I>> load_collection(const unsigned char* bytes, std::size_t size);
  Result<std::vector<std::size_t>> candidates(const MapSet<Scalar, Index>& summary,
                                              const Scalar* vector, std::size_t exclude,
                                              std::size_t until, const BatchOptions& batch) const;

  SignatureRecipe recipe_;
  RankingOptions ranking_;
  std::vector<MapSet<Scalar, Index>> signatures_;
  std::vector<std::string> names_;
  std::vector<std::vector<Scalar>> nearest_;      // per member: its k smallest distances, ascending
  std::vector<MapSet<Scalar, Index>> summaries_;  // per member: the shortlist's summary
  std::vector<Scalar> vectors_;  // per member, vector_length values: its summary vector
};

// ============================================================================================
// 11. Signature files: binary, versioned, checked
// ============================================================================================
// A signature (MapSet) or a Collection as bytes, for the caller to write and read as files.
// Layout, all integers little-endian whatever the machine, scalars as their IEEE-754 bits:
//   magic (8 bytes: "BMAPSIG" or "BMAPCOL", then a newline), format version (u32),
//   byte-order mark 0x01020304 (u32), library version BILATERAL_MAP_VERSION (u32), scalar
//   bytes (u8: 4 or 8), index bytes (u8), two zero bytes, payload length (u64), FNV-1a
//   64-bit hash of the payload (u64), then the payload (docs/matching.md).
// Loading checks every field and count against the bytes there are: a truncated, corrupted
// or mismatched file (another scalar type, layout or version) is an error that says which.
// A signature file also holds the name of its shape (a mesh's path, say: the name it takes
// in a collection assembled from such files); load_signature gives it back through `name`.
template <class Scalar, class Index>
Result<std::vector<unsigned char>> save_signature(const MapSet<Scalar, Index>& signature,
                                                  const std::string& name = {});
template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> load_signature(const unsigned char* bytes, std::size_t size,
                                             std::string* name = nullptr);
template <class Scalar, class Index>
Result<std::vector<unsigned char>> save_collection(const Collection<Scalar, Index>& collection);
template <class Scalar, class Index>
Result<Collection<Scalar, Index>> load_collection(const unsigned char* bytes, std::size_t size);

// ============================================================================================
// 12. Dense correspondence: every vertex of A mapped onto B, from the matches of section 9
// ============================================================================================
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
  // Allow a map that turns the surface over (a left shoe onto a right one). Off, a landmark
  // whose neighbourhood maps mirrored is dropped.
  bool mirror = false;
  Search search = Search::local;
  // Also place each vertex of A at a point of a face of B: of the faces around its image, the
  // point whose interpolated landmark distances are nearest (least squares) to the vertex's.
  bool surface_points = false;
  BatchOptions batch;
};

template <class Scalar, class Index>
struct DenseCorrespondence {
  static constexpr Index unmatched = no_vertex<Index>;  // the build keeps it from every vertex
  static constexpr Id no_face = no_id;
  std::vector<Index> image;  // per vertex of A: its vertex of B, or `unmatched`
  std::vector<Scalar>
      confidence;  // per vertex of A: 1 - residual / DenseOptions::unmatched, in [0, 1]
  // With DenseOptions::surface_points (else empty), per vertex of A: a face of B (a mesh face
  // id: mesh_b.input_face(face) is the caller's; no_face when unmatched) and the weights of
  // its corners mesh_b.face_vertices(face), in that order, summing to 1.
  std::vector<Id> face;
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

// The matches' a and b are vertices of mesh_a and mesh_b (consistent_correspondence and
// vote_correspondence give them so, best first); their distance fields are computed here, on
// these meshes, so the matches may come from other meshes of the same shapes (coarse proxies).
template <class Scalar, class Index>
Result<DenseCorrespondence<Scalar, Index>> dense_correspondence(
    const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
    const std::vector<Match<Scalar, Index>>& matches, const DenseOptions& options = {});

// Coarse proxies (beyond the paper). What the sparse stage measures (areas of regions between
// feature points, in 20 bins) needs no 10^6 triangles, and its cost grows with them: the
// paper's results come from 20K faces. So compute sampling, maps and matching on a simplified
// copy of each mesh (its proxy), and the dense map on the full meshes. lift_matches takes the
// proxies' matches to the full meshes: `full_vertex_a[v]` is the vertex of full_a that proxy
// vertex v stands for (a simplifier that keeps a subset of the vertices, as meshoptimizer's
// meshopt_simplify does, gives it directly; docs/matching.md shows how), and the same for B.
// Features, votes and scores are kept.
template <class Scalar, class Index>
Result<std::vector<Match<Scalar, Index>>> lift_matches(
    const std::vector<Match<Scalar, Index>>& matches, const std::vector<Index>& full_vertex_a,
    const Mesh<Scalar, Index>& full_a, const std::vector<Index>& full_vertex_b,
    const Mesh<Scalar, Index>& full_b);

// ============================================================================================
// Definitions
// ============================================================================================

// ---------------------------------------------------------------------------- mesh build ---

template <class Scalar, class Index>
struct Mesh<Scalar, Index>::Builder {
  Mesh mesh;
  const BuildOptions& options;
  std::vector<double> xyz;               // caller's positions, as read
  std::vector<std::array<Id, 3>> faces;  // kept faces, canonical vertex ids
  std::vector<std::size_t> sources;      // caller face of each kept face

  explicit Builder(const BuildOptions& build_options) : options(build_options) {}

  template <class PositionFn>
  Status read_positions(std::size_t vertex_count, PositionFn& position);
  Status read_faces(const Index* indices, std::size_t index_count);
  Status weld();
  void drop_degenerate_and_duplicate_faces();
  template <class Keep>
  std::size_t keep_faces_if(Keep&& keep);
  Status resolve_non_manifold_edges();
  Status orient();
  void turn_outward();
  void link();
  Status compute_geometry_and_stars();
  void compute_id();
  struct Segment {
    Id a, b;
    double length;
  };
  std::vector<Segment> unfolded_segments() const;

  std::vector<Id> face_component;  // set by orient()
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
                               std::isnan(c) ? "a NaN" : "an infinite", " ", "xyz"[axis],
                               " coordinate");
      }
      // Coordinates must also fit the mesh's scalar type.
      if (std::fabs(c) > static_cast<double>(std::numeric_limits<Scalar>::max()) / 4) {
        return detail::failure(Error::non_finite_coordinate, "vertex ", v, " coordinate ",
                               "xyz"[axis], " = ", c, " overflows the scalar type");
      }
      xyz[3 * v + static_cast<std::size_t>(axis)] = c;
    }
  }
  return {};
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
// Fails when the radius is so small that a coordinate's cell number would overflow.
inline Status unite_within(const std::vector<double>& xyz, double radius, UnionFind& sets) {
  const std::size_t n = xyz.size() / 3;
  for (std::size_t v = 0; v < n; ++v) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (std::fabs(xyz[3 * v + k] / radius) > 4e18) {
        return failure(Error::invalid_argument, "weld_distance ", radius,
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
  const double radius = options.weld_distance;
  Status status = detail::check_non_negative("weld_distance", radius);
  if (!status) return status;
  detail::UnionFind sets(n);
  if (radius == 0) {
    detail::unite_coincident(xyz, sets);
  } else {
    status = detail::unite_within(xyz, radius, sets);
    if (!status) return status;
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
    if (turn[face_component[f]]) std::swap(faces[f][1], faces[f][2]);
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
}

template <class Scalar, class Index>
Status Mesh<Scalar, Index>::Builder::compute_geometry_and_stars() {
  Mesh& m = mesh;
  const std::size_t vertex_count = xyz.size() / 3;
  const std::size_t face_count = faces.size();
  m.position_.resize(xyz.size());
  for (std::size_t i = 0; i < xyz.size(); ++i) m.position_[i] = static_cast<Scalar>(xyz[i]);
  auto delta = [&](Id a, Id b, std::size_t k) {
    return xyz[3 * std::size_t{b} + k] - xyz[3 * std::size_t{a} + k];
  };
  // Lengths and areas in double from the caller's coordinates, then stored as Scalar.
  std::vector<Id> edge_a(m.edge_length_.size()), edge_b(m.edge_length_.size());
  for (std::size_t h = 0; h < 3 * face_count; ++h) {
    const Id a = m.half_edge_origin_[h], b = m.half_edge_origin_[next(static_cast<Id>(h))];
    const Id e = m.half_edge_edge_[h];
    const double dx = delta(a, b, 0), dy = delta(a, b, 1), dz = delta(a, b, 2);
    m.edge_length_[e] = static_cast<Scalar>(std::sqrt(dx * dx + dy * dy + dz * dz));
    edge_a[e] = std::min(a, b);
    edge_b[e] = std::max(a, b);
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
    const double area = 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
    m.face_area_[f] = static_cast<Scalar>(area);
    // Centroids and normals from the stored (Scalar) positions, in double.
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
  m.vertex_normal_.resize(normal.size());
  for (std::size_t i = 0; i < normal.size(); ++i)
    m.vertex_normal_[i] = static_cast<Scalar>(normal[i]);
  // Vertex stars as compressed rows: arcs (both directions of every edge, then of every
  // unfolded segment), then faces.
  const std::vector<Segment> extra =
      options.graph == Graph::edges ? std::vector<Segment>{} : unfolded_segments();
  m.report_.unfolded_arcs = extra.size();
  // Arc offsets are 32-bit: every arc must have an id below no_id.
  if (2 * (edge_a.size() + extra.size()) >= no_id) {
    return detail::failure(Error::too_large, "the graph has ", 2 * (edge_a.size() + extra.size()),
                           " arcs (", extra.size(),
                           " unfolded segments); at most 2^32-2 are supported");
  }
  m.arc_offset_.assign(vertex_count + 1, 0);
  for (std::size_t e = 0; e < edge_a.size(); ++e) {
    ++m.arc_offset_[edge_a[e] + 1];
    ++m.arc_offset_[edge_b[e] + 1];
  }
  for (const Segment& s : extra) {
    ++m.arc_offset_[s.a + 1];
    ++m.arc_offset_[s.b + 1];
  }
  for (std::size_t v = 0; v < vertex_count; ++v) m.arc_offset_[v + 1] += m.arc_offset_[v];
  m.arcs_.resize(2 * (edge_a.size() + extra.size()));
  std::vector<Id> fill(m.arc_offset_.begin(), m.arc_offset_.end() - 1);
  for (std::size_t e = 0; e < edge_a.size(); ++e) {
    m.arcs_[fill[edge_a[e]]++] = Arc{edge_b[e], m.edge_length_[e]};
    m.arcs_[fill[edge_b[e]]++] = Arc{edge_a[e], m.edge_length_[e]};
  }
  for (const Segment& s : extra) {
    m.arcs_[fill[s.a]++] = Arc{s.b, static_cast<Scalar>(s.length)};
    m.arcs_[fill[s.b]++] = Arc{s.a, static_cast<Scalar>(s.length)};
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
  hash.add(m.vertex_count_);
  hash.add(static_cast<std::uint64_t>(options.graph) << 8 |
           (options.graph == Graph::strips ? options.strip_depth : 0));
  for (const Scalar x : m.position_) hash.add_scalar(x);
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

// The unfolded segments of Graph::unfolded and Graph::strips (see Graph), each vertex pair
// once with its shortest length; pairs that are mesh edges are left to the edge. A strip is
// followed from the apex c of the first triangle: the wedge of directions from c' that pass
// through every edge crossed so far narrows at each edge, and a far vertex z' strictly inside
// it is joined to c by the straight segment c'z', which lies on the unfolded strip.
template <class Scalar, class Index>
std::vector<typename Mesh<Scalar, Index>::Builder::Segment>
Mesh<Scalar, Index>::Builder::unfolded_segments() const {
  using detail::Planar;
  const Mesh& m = mesh;
  const std::size_t depth = options.graph == Graph::unfolded ? 1 : options.strip_depth;
  auto length = [&](Id a, Id b) {
    double s = 0;
    for (std::size_t k = 0; k < 3; ++k)
      s += (xyz[3 * std::size_t{b} + k] - xyz[3 * std::size_t{a} + k]) *
           (xyz[3 * std::size_t{b} + k] - xyz[3 * std::size_t{a} + k]);
    return std::sqrt(s);
  };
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
    const double ab = length(a, b);
    const Planar pa = {0, 0}, pb = {ab, 0};
    const Planar pd = detail::unfold_right(pa, pb, length(a, d), length(b, d));
    const double cx =
        (length(a, c) * length(a, c) - length(b, c) * length(b, c) + ab * ab) / (2 * ab);
    const Planar pc = {cx, std::sqrt(std::max(0.0, length(a, c) * length(a, c) - cx * cx))};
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
      const Planar pz = detail::unfold_right(w.from, w.to, length(from, z), length(to, z));
      const Planar v = detail::minus(pz, pc);
      if (z != c && detail::cross2(r, v) > 0 && detail::cross2(v, l) > 0)
        found.push_back({c, z, std::hypot(v.x, v.y)});
      if (w.crossed + 1 < depth) {
        stack.push_back({next(across), w.from, pz, r, l, w.crossed + 1});
        stack.push_back({next(next(across)), pz, w.to, r, l, w.crossed + 1});
      }
    }
  }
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
  if (options.graph == Graph::strips && (options.strip_depth < 2 || options.strip_depth > 8)) {
    return detail::failure(Error::invalid_argument, "strip_depth must be between 2 and 8, got ",
                           options.strip_depth);
  }
  // Options cast from outside their enums (a file, a binding) name themselves.
  const unsigned policies[4] = {
      static_cast<unsigned>(options.non_manifold), static_cast<unsigned>(options.non_orientable),
      static_cast<unsigned>(options.orientation), static_cast<unsigned>(options.graph)};
  const char* const names[4] = {"non_manifold", "non_orientable", "orientation", "graph"};
  for (int k = 0; k < 4; ++k) {
    if (policies[k] > (k == 3 ? 2u : 1u)) {
      return detail::failure(Error::invalid_argument, "BuildOptions::", names[k], " is ",
                             policies[k], ", which is none of its values");
    }
  }
  Builder builder(options);
  builder.mesh.vertex_count_ = vertex_count;
  builder.mesh.graph_ = options.graph;
  builder.mesh.strip_depth_ = options.strip_depth;
  builder.mesh.report_.input_vertices = vertex_count;
  builder.mesh.report_.input_faces = index_count / 3;
  Status status = builder.read_positions(vertex_count, position);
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
  status = builder.compute_geometry_and_stars();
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
  return static_cast<unsigned long long>(vertex) < vertex_count_;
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

// ---------------------------------------------------------------------------- geodesics ----

namespace detail {

// Appends v and its ancestors in a shortest-path tree, up to the root (whose predecessor is
// no_id): target first, source last. False, with the walk cut short, when a step leaves the
// vertex ids below `vertex_count` or the walk grows longer than that: the predecessors are
// not a tree (a caller-filled array with a cycle, say).
template <class T, class Predecessor>
bool walk_back(Id v, std::size_t vertex_count, Predecessor&& predecessor, std::vector<T>& out) {
  for (std::size_t steps = 0; v != no_id; v = predecessor(v), ++steps) {
    if (v >= vertex_count || steps >= vertex_count) return false;
    out.push_back(static_cast<T>(v));
  }
  return true;
}

// Ties on the key are broken by vertex id, so the settle order (and with it every path and
// every sum) is the same whatever happened before.
template <class Scalar>
inline bool heap_less(const typename IndexedHeap<Scalar>::Entry& a,
                      const typename IndexedHeap<Scalar>::Entry& b) {
  return a.key < b.key || (a.key == b.key && a.vertex < b.vertex);
}

template <class Scalar>
void IndexedHeap<Scalar>::push_or_decrease(Id vertex, Scalar key) {
  const Id slot = slot_[vertex];
  if (slot == no_id) {
    entries_.push_back(Entry{key, vertex});
    slot_[vertex] = static_cast<Id>(entries_.size() - 1);
    sift_up(entries_.size() - 1);
  } else if (key < entries_[slot].key) {
    entries_[slot].key = key;
    sift_up(slot);
  }
}

template <class Scalar>
typename IndexedHeap<Scalar>::Entry IndexedHeap<Scalar>::pop() {
  const Entry top = entries_.front();
  slot_[top.vertex] = no_id;
  const Entry last = entries_.back();
  entries_.pop_back();
  if (!entries_.empty()) {
    // Bottom-up: walk the hole down to a leaf along the smaller children (one comparison per
    // level), then let the last entry rise from there; it rarely rises far.
    std::size_t hole = 0;
    const std::size_t size = entries_.size();
    for (std::size_t child = 1; child < size; child = 2 * hole + 1) {
      if (child + 1 < size && heap_less<Scalar>(entries_[child + 1], entries_[child])) ++child;
      place(hole, entries_[child]);
      hole = child;
    }
    place(hole, last);
    sift_up(hole);
  }
  return top;
}

template <class Scalar>
void IndexedHeap<Scalar>::clear() {
  for (const Entry& entry : entries_) slot_[entry.vertex] = no_id;
  entries_.clear();
}

template <class Scalar>
void IndexedHeap<Scalar>::sift_up(std::size_t slot) {
  const Entry entry = entries_[slot];
  while (slot > 0) {
    const std::size_t parent = (slot - 1) / 2;
    if (!heap_less<Scalar>(entry, entries_[parent])) break;
    place(slot, entries_[parent]);
    slot = parent;
  }
  place(slot, entry);
}

template <class Scalar>
inline Scalar face_mean(Scalar a, Scalar b, Scalar c) {
  return (a + b + c) / Scalar(3);
}

// Validates a caller's vertex and returns its internal id (the canonical vertex).
template <class Scalar, class Index>
Status checked_vertex(const Mesh<Scalar, Index>& mesh, Index vertex, const char* role, Id& out) {
  if (!mesh.contains(vertex)) {
    return failure(Error::index_out_of_range, role, " vertex ", vertex,
                   " is out of range: the mesh has ", mesh.vertex_count(), " vertices");
  }
  out = static_cast<Id>(mesh.canonical_vertex(vertex));
  return {};
}

}  // namespace detail

template <class Scalar, class Index>
GeodesicSolver<Scalar, Index>::GeodesicSolver(const Mesh<Scalar, Index>& mesh)
    : mesh_(&mesh), nodes_(mesh.vertex_count(), Node{Scalar(0), no_id, 0u}) {
  heap_.resize(mesh.vertex_count());
  settled_.reserve(mesh.vertex_count());
}

template <class Scalar, class Index>
void GeodesicSolver<Scalar, Index>::next_run() {
  run_ += 2;
  if (run_ == 0) {  // the stamps wrapped: clear them once every 2^31 runs
    for (Node& node : nodes_) node.stamp = 0;
    run_ = 2;
  }
}

template <class Scalar, class Index>
void GeodesicSolver<Scalar, Index>::run_ids(const Id* sources, std::size_t source_count,
                                            Scalar bound, const Id* source_labels) {
  next_run();
  heap_.clear();
  settled_.clear();
  labelled_ = source_labels != nullptr;
  for (std::size_t i = 0; i < source_count; ++i) {
    const Id s = sources[i];
    if (reached(nodes_[s])) continue;
    nodes_[s] = Node{Scalar(0), labelled_ ? source_labels[i] : no_id, run_};
    heap_.push_or_decrease(s, 0);
  }
  extend(bound);
}

template <class Scalar, class Index>
void GeodesicSolver<Scalar, Index>::extend(Scalar bound) {
  if (labelled_) {
    settle<true>(bound);
  } else {
    settle<false>(bound);
  }
}

template <class Scalar, class Index>
void GeodesicSolver<Scalar, Index>::run_capped(Id source, const Scalar* cap) {
  next_run();
  heap_.clear();
  settled_.clear();
  labelled_ = false;
  if (!(Scalar(0) < cap[source])) return;
  nodes_[source] = Node{Scalar(0), no_id, run_};
  heap_.push_or_decrease(source, 0);
  settle<false, true>(detail::infinity<Scalar>(), cap);
}

// Settles every vertex within `bound`, in order of distance (ties: lower id). What is beyond
// stays in the heap with a tentative distance, which distance_id() does not show. Labels
// follow the relaxation that sets a distance; an equal one from a smaller label takes over.
// With a cap, a relaxation that does not bring its vertex below cap[u] is dropped: a shortest
// path to a vertex nearer than its cap runs through vertices nearer than theirs (when cap is
// a minimum of distances), so the distances reached are the uncapped ones, bit for bit.
template <class Scalar, class Index>
template <bool Labelled, bool Capped>
void GeodesicSolver<Scalar, Index>::settle(Scalar bound, const Scalar* cap) {
  const Mesh<Scalar, Index>& mesh = *mesh_;
  while (!heap_.empty() && !(heap_.top_key() > bound)) {
    const auto top = heap_.pop();
    Node& settled = nodes_[top.vertex];
    settled.stamp = settled_mark();
    settled_.push_back(top.vertex);
    // What each relaxation from here passes on: the label, or the predecessor.
    const Id link = Labelled ? settled.link : top.vertex;
    for (const auto *arc = mesh.arcs_begin(top.vertex), *end = mesh.arcs_end(top.vertex);
         arc != end; ++arc) {
      const Scalar candidate = top.key + arc->length;
      const Id u = arc->to;
      if constexpr (Capped) {
        if (!(candidate < cap[u])) continue;
      } else {
        (void)cap;
      }
      Node& node = nodes_[u];
      if (reached(node) && !(candidate < node.distance)) {  // settled ones never improve
        if constexpr (Labelled) {
          if (candidate == node.distance && node.stamp != settled_mark() && link < node.link)
            node.link = link;
        }
        continue;
      }
      node = Node{candidate, link, run_};
      heap_.push_or_decrease(u, candidate);
    }
  }
}

template <class Scalar, class Index>
Status GeodesicSolver<Scalar, Index>::run(const Index* sources, std::size_t source_count,
                                          Scalar bound) {
  if (source_count == 0 || sources == nullptr) {
    return detail::failure(Error::invalid_argument, "a geodesic search needs at least one source");
  }
  if (std::isnan(bound) || bound < 0) {
    return detail::failure(Error::invalid_argument, "the distance bound must be >= 0, got ", bound);
  }
  std::vector<Id> ids(source_count);
  for (std::size_t i = 0; i < source_count; ++i) {
    Status status = detail::checked_vertex(*mesh_, sources[i], "source", ids[i]);
    if (!status) return status;
  }
  run_ids(ids.data(), ids.size(), bound);
  return {};
}

template <class Scalar, class Index>
Result<Scalar> GeodesicSolver<Scalar, Index>::distance(Index vertex) const {
  Id v = 0;
  Status status = detail::checked_vertex(*mesh_, vertex, "the", v);
  if (!status) return status;
  return distance_id(v);
}

template <class Scalar, class Index>
Result<std::vector<Index>> GeodesicSolver<Scalar, Index>::path_to(Index target) const {
  Id v = 0;
  Status status = detail::checked_vertex(*mesh_, target, "target", v);
  if (!status) return status;
  if (labelled_) {
    return detail::failure(Error::invalid_argument,
                           "the last run was labelled (run_ids with labels): it kept no paths");
  }
  std::vector<Index> path;
  if (!(distance_id(v) < detail::infinity<Scalar>())) return path;
  detail::walk_back(
      v, mesh_->vertex_count(), [&](Id u) { return predecessor_id(u); }, path);
  std::reverse(path.begin(), path.end());
  return path;
}

namespace detail {

// Welded-away vertices are not in the graph; they take their canonical vertex's value.
template <class Scalar, class Index, class T>
void copy_to_welded(const Mesh<Scalar, Index>& mesh, T* per_vertex) {
  for (const auto& [vertex, canonical] : mesh.welded()) per_vertex[vertex] = per_vertex[canonical];
}

}  // namespace detail

template <class Scalar, class Index>
Result<std::vector<Scalar>> geodesic_distances(const Mesh<Scalar, Index>& mesh,
                                               const std::vector<Index>& sources, Scalar bound) {
  GeodesicSolver<Scalar, Index> solver(mesh);
  Status status = solver.run(sources.data(), sources.size(), bound);
  if (!status) return status;
  std::vector<Scalar> out(mesh.vertex_count());
  for (std::size_t v = 0; v < out.size(); ++v) out[v] = solver.distance_id(static_cast<Id>(v));
  detail::copy_to_welded(mesh, out.data());
  return out;
}

template <class Scalar, class Index>
Result<std::vector<Index>> shortest_path(const Mesh<Scalar, Index>& mesh, Index source,
                                         Index target) {
  Id t = 0;
  Status status = detail::checked_vertex(mesh, target, "target", t);
  if (!status) return status;
  GeodesicSolver<Scalar, Index> solver(mesh);
  status = solver.run(source);
  if (!status) return status;
  return solver.path_to(target);
}

template <class Scalar, class Index>
Result<std::vector<Scalar>> face_values(const Mesh<Scalar, Index>& mesh,
                                        const std::vector<Scalar>& vertex_values) {
  if (vertex_values.size() != mesh.vertex_count()) {
    return detail::failure(Error::invalid_argument, "the vertex field has ", vertex_values.size(),
                           " values, but the mesh has ", mesh.vertex_count(), " vertices");
  }
  std::vector<Scalar> out(mesh.face_count());
  for (std::size_t f = 0; f < out.size(); ++f) {
    out[f] = detail::face_mean(vertex_values[mesh.corner(f, 0)], vertex_values[mesh.corner(f, 1)],
                               vertex_values[mesh.corner(f, 2)]);
  }
  return out;
}

// ---------------------------------------------------------------------------- sampling -----

namespace detail {

// Runs `work(worker, item)` for items 0..count-1 on `threads` workers (the caller's thread
// is worker 0). Items are handed out one at a time; each item's result depends only on the
// item, so the split never changes a bit. Progress is reported from the caller's thread.
inline unsigned worker_count(const BatchOptions& options, std::size_t items) {
#ifdef BILATERAL_MAP_NO_THREADS
  (void)options;
  (void)items;
  return 1;
#else
  const unsigned threads =
      options.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : options.threads;
  return static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(items, 1)));
#endif
}

// The first exception any worker throws, kept until every worker has joined and then
// rethrown on the caller's thread; the others stop at their next item. Without exceptions
// there is nothing to catch.
class FirstException {
 public:
  template <class Body>
  void run(std::atomic<bool>& stop, Body&& body) {
#if BILATERAL_MAP_EXCEPTIONS
    try {
      body();
    } catch (...) {
      if (!claimed_.exchange(true)) error_ = std::current_exception();
      stop.store(true);
    }
#else
    (void)stop;
    body();
#endif
  }
  void rethrow() const {
#if BILATERAL_MAP_EXCEPTIONS
    if (error_) std::rethrow_exception(error_);
#endif
  }

 private:
#if BILATERAL_MAP_EXCEPTIONS
  std::atomic<bool> claimed_{false};
  std::exception_ptr error_;
#endif
};

template <class Work>
Status parallel_for(std::size_t count, const BatchOptions& options, Work&& work) {
  const unsigned threads = worker_count(options, count);
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false}, cancel{false};
  FirstException error;
  auto worker = [&](unsigned w) {
    error.run(stop, [&] {
      for (std::size_t item; !stop.load(std::memory_order_relaxed) &&
                             (item = next.fetch_add(1, std::memory_order_relaxed)) < count;) {
        work(w, item);
        done.fetch_add(1, std::memory_order_release);
        if (w == 0 && options.progress &&
            !options.progress(done.load(std::memory_order_acquire), count)) {
          cancel.store(true);
          stop.store(true);
        }
      }
    });
  };
#ifdef BILATERAL_MAP_NO_THREADS
  (void)threads;
  worker(0);
#else
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  // A thread that cannot start (std::system_error) stops the others like a throwing item.
  error.run(stop, [&] {
    for (unsigned w = 1; w < threads; ++w) pool.emplace_back(worker, w);
  });
  worker(0);
  for (auto& t : pool) t.join();
#endif
  error.rethrow();
  if (cancel.load()) return cancelled();
  if (options.progress && !options.progress(count, count)) return cancelled();
  return {};
}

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
                                                      const BatchOptions& options) {
  if (points.empty()) return detail::failure(Error::invalid_argument, "no points were given");
  Status status = detail::check_field_memory(mesh, points.size());
  if (!status) return status;
  auto fields = detail::empty_fields(mesh, points.size());
  std::vector<Id> ids(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    status = detail::checked_vertex(mesh, points[i], ("point " + std::to_string(i) + ":").c_str(),
                                    ids[i]);
    if (!status) return status;
    fields.sources[i] = static_cast<Index>(ids[i]);
  }
  std::vector<GeodesicSolver<Scalar, Index>> solvers(detail::worker_count(options, points.size()),
                                                     GeodesicSolver<Scalar, Index>(mesh));
  status = detail::parallel_for(points.size(), options, [&](unsigned w, std::size_t i) {
    solvers[w].run_ids(&ids[i], 1, detail::infinity<Scalar>());
    detail::store_field(solvers[w], fields, i);
  });
  if (!status) return status;
  return fields;
}

namespace detail {

// The farthest-point samples themselves. nearest[v] is v's distance to the nearest sample so
// far; each new sample's search is capped by it, so it visits only the vertices the sample
// brings nearer (its Voronoi cell), and those get the distances a full search gives, bit for
// bit. The next sample is the vertex of the first sample's component with the largest
// nearest[v] (ties: lowest id).
template <class Scalar, class Index>
Result<std::vector<Index>> farthest_points(const Mesh<Scalar, Index>& mesh, Id seed,
                                           std::size_t count, const BatchOptions& batch) {
  GeodesicSolver<Scalar, Index> solver(mesh);
  std::vector<Scalar> nearest(mesh.vertex_count(), infinity<Scalar>());
  solver.run_capped(seed, nearest.data());  // the whole component: nothing is nearer yet
  const std::vector<Id> component = solver.settled();
  std::vector<Index> samples;
  Id sample = seed;
  for (std::size_t i = 0; i < count; ++i) {
    if (batch.progress && !batch.progress(i, 2 * count)) return cancelled();
    samples.push_back(static_cast<Index>(sample));
    if (i > 0) solver.run_capped(sample, nearest.data());
    for (const Id v : solver.settled()) nearest[v] = solver.distance_id(v);
    Scalar farthest = -1;
    Id next = no_id;
    for (const Id v : component) {
      if (nearest[v] > farthest || (nearest[v] == farthest && v < next)) {
        farthest = nearest[v];
        next = v;
      }
    }
    if (i + 1 < count && !(farthest > 0)) {
      return failure(Error::invalid_argument, "asked for ", count,
                     " samples, but the sampled component has only ", i + 1, " distinct vertices");
    }
    sample = next;
  }
  return samples;
}

}  // namespace detail

template <class Scalar, class Index>
Result<GeodesicFields<Scalar, Index>> farthest_point_fields(const Mesh<Scalar, Index>& mesh,
                                                            std::size_t count,
                                                            const SamplingOptions& options) {
  if (count == 0) return detail::failure(Error::invalid_argument, "asked for 0 samples");
  Id seed = 0;
  Status status = detail::first_sample(mesh, options.seed, seed);
  if (status) status = detail::check_field_memory(mesh, count);
  if (!status) return status;
  auto samples = detail::farthest_points(mesh, seed, count, options.batch);
  if (!samples) return samples.status();
  // Progress runs on over the fields: the samples were the first half of the work.
  BatchOptions fields_batch = options.batch;
  if (options.batch.progress) {
    fields_batch.progress = [&options, count](std::size_t done, std::size_t) {
      return options.batch.progress(count + done, 2 * count);
    };
  }
  return geodesic_fields(mesh, *samples, fields_batch);
}

// ---------------------------------------------------------------------------- descriptor ---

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

template <class Scalar, class Index>
Vec3 point_of(const Mesh<Scalar, Index>& mesh, Id v) {
  const auto x = mesh.position(static_cast<Index>(v));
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
    for (std::size_t i = 0; i <= k; ++i) origin[i] = point_of(mesh, path[k - i]);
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
    const auto centroid = mesh.face_centroid(f);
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
                             const MapOptions& options, const std::vector<Scalar>* face_property) {
  Status status = detail::check_map_options(options);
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
  Status status = detail::check_map_options(options);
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
          roi.faces.push_back(f);
          roi.face_bins.push_back(
              static_cast<std::uint32_t>(test.bin(dp[f], dq[f], to_path, side)));
        });
  }
  if (roi.state == MapState::defined && roi.faces.empty()) roi.state = MapState::empty_region;
  if (roi.state != MapState::unreachable) roi.path = *fields->path(0, fields->sources[1]);
  return roi;
}

// ---------------------------------------------------------------------------- batch --------

namespace detail {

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

}  // namespace detail

template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> bilateral_maps(const Mesh<Scalar, Index>& mesh,
                                             const GeodesicFields<Scalar, Index>& fields,
                                             const MapOptions& options, const BatchOptions& batch,
                                             const std::vector<Scalar>* face_property) {
  Status status = detail::check_map_options(options);
  if (status) status = detail::check_orientable(mesh, options);
  if (status) status = detail::check_face_property(mesh, face_property);
  if (status) status = detail::check_fields(mesh, fields, "the fields");
  if (!status) return status;
  const std::size_t n = fields.size();
  if (n < 2)
    return detail::failure(Error::invalid_argument, "bilateral maps need at least 2 points, got ",
                           n);
  auto made = detail::empty_map_set<Scalar>(
      mesh.id(), fields.sources, n * (n - 1),
      detail::recipe_of(mesh, MapKind::bilateral, options, face_property != nullptr));
  if (!made) return made.status();
  MapSet<Scalar, Index>& maps = *made;
  const std::size_t size = maps.values_per_map();
  const std::vector<Scalar>& property = face_property ? *face_property : mesh.face_areas();
  // One unordered pair {i, j}, i < j, per work item: both directions share one ROI.
  const std::size_t pairs = n * (n - 1) / 2;
  std::vector<detail::PairWorkspace<Scalar, Index>> work(
      detail::worker_count(batch, pairs), detail::PairWorkspace<Scalar, Index>(mesh));
  std::vector<std::pair<std::size_t, std::size_t>> unordered;
  unordered.reserve(pairs);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) unordered.push_back({i, j});
  }
  status = detail::parallel_for(pairs, batch, [&](unsigned w, std::size_t item) {
    const auto [i, j] = unordered[item];
    const std::size_t ij = maps.pair_index(i, j), ji = maps.pair_index(j, i);
    detail::bilateral_histograms(mesh, fields, i, j, options, property, work[w],
                                 maps.values.data() + ij * size, maps.states[ij],
                                 maps.values.data() + ji * size, &maps.states[ji]);
  });
  if (!status) return status;
  for (const auto& w : work) {
    if (w.broken_tree != npos) {
      return detail::failure(Error::invalid_argument, "the fields: the predecessors of field ",
                             w.broken_tree, " are not a tree (a walk back does not reach source ",
                             w.broken_tree, ")");
    }
  }
  return std::move(*made);
}

template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> geodesic_maps(const Mesh<Scalar, Index>& mesh,
                                            const GeodesicFields<Scalar, Index>& fields,
                                            const GeodesicMapOptions& options,
                                            const std::vector<Scalar>* face_property) {
  const double scale = options.scale;
  const std::size_t bins = options.bins;
  Status status = detail::check_positive("scale", scale);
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
  for (std::size_t i = 0; i < fields.size(); ++i) {
    Scalar* out = maps.values.data() + i * bins;
    if (radius > 0) {
      const Scalar* dp = fields.face_distances(i);
      for (std::size_t f = 0; f < fields.face_count; ++f) {
        if (dp[f] <= radius) out[detail::bin_of(dp[f], radius, bins)] += property[f];
      }
    }
    maps.states[i] = detail::normalize(out, bins, MapState::defined);
  }
  return std::move(*made);
}

// ---------------------------------------------------------------------------- matching -----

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

// Two sets compare only when their recipes agree; `what` names them ("the map sets").
inline Status same_recipe(const MapRecipe& a, const MapRecipe& b, const std::string& what) {
  const std::string difference = recipe_difference(a, b);
  if (difference.empty()) return {};
  return failure(Error::invalid_argument, what, " were made differently: ", difference);
}

// A map set is whole: a recipe the library can make, one state per map (n(n-1) bilateral
// maps or n single-point ones), values_per_map() values each, finite and >= 0 (a caller may
// fill a set; the nearest-map search sorts by these values and must not see a NaN).
template <class Scalar, class Index>
Status check_map_set(const MapSet<Scalar, Index>& set, const char* what) {
  const MapRecipe& r = set.recipe;
  if (r.kind != MapKind::bilateral && r.kind != MapKind::single_point) {
    return failure(Error::invalid_argument, what, " have an unknown kind ",
                   static_cast<unsigned>(r.kind));
  }
  Status status = check_map_options(r.layout);
  if (!status) return failure(Error::invalid_argument, what, ": ", status.message());
  const std::size_t n = set.points.size();
  const std::size_t maps = set.pairwise() ? (n < 2 ? 0 : n * (n - 1)) : n;
  std::size_t values = 0;
  if (set.states.size() != maps || !multiply(maps, set.values_per_map(), values) ||
      set.values.size() != values) {
    return failure(Error::invalid_argument, what, " are not whole: ", n, " points need ", maps,
                   " maps of ", set.values_per_map(), " values; they have ", set.states.size(),
                   " states and ", set.values.size(), " values");
  }
  for (std::size_t k = 0; k < maps; ++k) {
    if (static_cast<unsigned>(set.states[k]) > static_cast<unsigned>(MapState::empty_region)) {
      return failure(Error::invalid_argument, what, ": map ", k, " has state ",
                     static_cast<unsigned>(set.states[k]), ", which is none of the four");
    }
  }
  for (std::size_t i = 0; i < values; ++i) {
    if (!(set.values[i] >= 0) || !std::isfinite(set.values[i])) {
      return failure(Error::invalid_argument, what, ": value ", i % set.values_per_map(),
                     " of map ", i / set.values_per_map(), " is ", set.values[i],
                     " (values are finite and >= 0)");
    }
  }
  return {};
}

// Two sets for matching: whole, of the kind the method needs, made the same way.
template <class Scalar, class Index>
Status check_comparable(const MapSet<Scalar, Index>& a, const MapSet<Scalar, Index>& b,
                        MapKind kind) {
  Status status = check_map_set(a, "the maps of A");
  if (status) status = check_map_set(b, "the maps of B");
  if (!status) return status;
  if (a.recipe.kind != kind || b.recipe.kind != kind) {
    return failure(Error::invalid_argument, kind == MapKind::bilateral
                                                ? "voting needs bilateral (pairwise) map sets"
                                                : "nearest matching needs single-point map sets");
  }
  return same_recipe(a.recipe, b.recipe, "the map sets");
}

}  // namespace detail

// The key is the mass of the first half of the bins: |key(x) - key(y)| <= |x - y|_1.
template <class Scalar>
Scalar NearestMap<Scalar>::key_of(const Scalar* descriptor) const {
  Scalar key = 0;
  for (std::size_t k = 0; k < bins_ / 2; ++k) key += descriptor[k];
  return key;
}

// The sums of 8 consecutive runs of bins: the sum of their gaps is <= |x - y|_1.
template <class Scalar>
std::array<Scalar, NearestMap<Scalar>::blocks> NearestMap<Scalar>::block_sums(
    const Scalar* descriptor) const {
  std::array<Scalar, blocks> sums{};
  for (std::size_t k = 0; k < bins_; ++k) sums[k * blocks / bins_] += descriptor[k];
  return sums;
}

template <class Scalar>
template <class Index>
NearestMap<Scalar>::NearestMap(const MapSet<Scalar, Index>& set) : bins_(set.values_per_map()) {
  // The defined maps whose values are all there and finite: the functions that build an index
  // check their sets first, and one built from a caller's set by hand leaves the rest out.
  auto usable = [&](std::size_t k) {
    if (set.states[k] != MapState::defined || (k + 1) * bins_ > set.values.size()) return false;
    return std::all_of(set.map(k), set.map(k) + bins_, [](Scalar x) { return std::isfinite(x); });
  };
  std::vector<std::pair<Scalar, std::size_t>> keyed;
  for (std::size_t k = 0; k < set.map_count(); ++k) {
    if (usable(k)) keyed.push_back({key_of(set.map(k)), k});
  }
  std::sort(keyed.begin(), keyed.end());
  values_.resize(keyed.size() * bins_);
  row_of_id_.assign(set.map_count(), npos);
  for (std::size_t r = 0; r < keyed.size(); ++r) {
    keys_.push_back(keyed[r].first);
    ids_.push_back(keyed[r].second);
    row_of_id_[keyed[r].second] = r;
    Scalar mass = 0;
    for (std::size_t k = 0; k < bins_; ++k) mass += std::abs(set.map(keyed[r].second)[k]);
    largest_mass_ = std::max(largest_mass_, mass);
    block_sums_.push_back(block_sums(set.map(keyed[r].second)));
    std::copy(set.map(keyed[r].second), set.map(keyed[r].second) + bins_,
              values_.begin() + static_cast<std::ptrdiff_t>(r * bins_));
  }
}

template <class Scalar>
std::pair<std::size_t, Scalar> NearestMap<Scalar>::nearest(const Scalar* query,
                                                           std::size_t hint) const {
  std::size_t best_id = npos;
  Scalar best = detail::infinity<Scalar>();
  if (ids_.empty()) return {best_id, best};
  // Rounding can make the computed key gap exceed the computed L1 distance by a few ulps of
  // the descriptors' mass (1 for maps; more for the dense step's distance vectors): stop only
  // past that slack, so pruning never drops the brute-force answer.
  Scalar query_mass = 0;
  for (std::size_t k = 0; k < bins_; ++k) query_mass += std::abs(query[k]);
  const Scalar slack = Scalar(64) * static_cast<Scalar>(bins_) *
                       std::numeric_limits<Scalar>::epsilon() *
                       std::max({Scalar(1), query_mass, largest_mass_});
  const Scalar key = key_of(query);
  auto distance_below = [&](std::size_t r, Scalar limit) {
    const Scalar* x = values_.data() + r * bins_;
    Scalar sum = 0;
    std::size_t k = 0;
    for (; k + 4 <= bins_; k += 4) {
      sum += std::abs(query[k] - x[k]);
      sum += std::abs(query[k + 1] - x[k + 1]);
      sum += std::abs(query[k + 2] - x[k + 2]);
      sum += std::abs(query[k + 3] - x[k + 3]);
      if (sum > limit) return sum;  // partial sums only grow: it cannot win
    }
    for (; k < bins_; ++k) sum += std::abs(query[k] - x[k]);
    return sum;
  };
  const auto query_blocks = block_sums(query);
  auto consider = [&](std::size_t r) {
    Scalar bound = 0;
    for (std::size_t b = 0; b < blocks; ++b) bound += std::abs(query_blocks[b] - block_sums_[r][b]);
    if (bound > best + slack) return;
    const Scalar d = distance_below(r, best);
    if (d < best || (d == best && ids_[r] < best_id)) {
      best = d;
      best_id = ids_[r];
    }
  };
  if (hint < row_of_id_.size() && row_of_id_[hint] != npos) {
    best = distance_below(row_of_id_[hint], detail::infinity<Scalar>());
    best_id = hint;
  }
  // Walk outwards from the query's key, nearest key first, until both sides are out of reach.
  std::size_t right =
      static_cast<std::size_t>(std::lower_bound(keys_.begin(), keys_.end(), key) - keys_.begin());
  std::size_t left = right;  // candidates [left-1] and [right]
  for (;;) {
    const bool has_left = left > 0 && key - keys_[left - 1] <= best + slack;
    const bool has_right = right < keys_.size() && keys_[right] - key <= best + slack;
    if (!has_left && !has_right) break;
    if (has_left && (!has_right || key - keys_[left - 1] <= keys_[right] - key)) {
      consider(--left);
    } else {
      consider(right++);
    }
  }
  return {best_id, best};
}

namespace detail {

// Voting's first half (paper Section 4.1): each defined map (p, q) of A finds its nearest map
// (r, s) of B and votes once for p -> r and once for q -> s.
struct Votes {
  std::size_t na = 0, nb = 0;
  std::vector<std::size_t> count;  // na x nb: votes for feature i of A -> feature r of B
  std::size_t operator()(std::size_t i, std::size_t r) const { return count[i * nb + r]; }
};

template <class Scalar, class Index>
Result<Votes> cast_votes(const MapSet<Scalar, Index>& a, const MapSet<Scalar, Index>& b,
                         const BatchOptions& batch) {
  const NearestMap<Scalar> index(b);
  Votes votes;
  votes.na = a.points.size();
  votes.nb = b.points.size();
  std::vector<std::size_t> nearest(a.map_count(), npos);
  // The nearest-map search is the hot loop; rows of A are independent.
  const std::size_t row = votes.na - 1;
  Status status = parallel_for(votes.na, batch, [&](unsigned, std::size_t i) {
    for (std::size_t k = i * row; k < (i + 1) * row; ++k) {
      if (a.states[k] == MapState::defined) nearest[k] = index.nearest(a.map(k)).first;
    }
  });
  if (!status) return status;
  votes.count.assign(votes.na * votes.nb, 0);
  for (std::size_t k = 0; k < nearest.size(); ++k) {
    if (nearest[k] == npos) continue;
    const auto [p, q] = a.pair_of(k);
    const auto [r, s] = b.pair_of(nearest[k]);
    ++votes.count[p * votes.nb + r];
    ++votes.count[q * votes.nb + s];
  }
  return votes;
}

}  // namespace detail

template <class Scalar, class Index>
Result<std::vector<Match<Scalar, Index>>> vote_correspondence(const MapSet<Scalar, Index>& a,
                                                              const MapSet<Scalar, Index>& b,
                                                              const BatchOptions& batch) {
  Status status = detail::check_comparable(a, b, MapKind::bilateral);
  if (!status) return status;
  auto cast = detail::cast_votes(a, b, batch);
  if (!cast) return cast.status();
  const detail::Votes& votes = *cast;
  const std::size_t na = votes.na, nb = votes.nb;
  // Each A feature's best B feature (ties: lower B index) ...
  std::vector<std::size_t> choice(na, nb);
  for (std::size_t i = 0; i < na; ++i) {
    std::size_t best = 0;
    for (std::size_t r = 0; r < nb; ++r) {
      if (votes(i, r) > best) {
        best = votes(i, r);
        choice[i] = r;
      }
    }
  }
  // ... then, for each B feature, the A feature with most votes for it (ties: lower A index).
  std::vector<std::size_t> owner(nb, na);
  for (std::size_t i = 0; i < na; ++i) {
    const std::size_t r = choice[i];
    if (r == nb) continue;
    if (owner[r] == na || votes(i, r) > votes(owner[r], r)) owner[r] = i;
  }
  std::vector<Match<Scalar, Index>> matches;
  for (std::size_t r = 0; r < nb; ++r) {
    if (owner[r] == na) continue;
    const std::size_t i = owner[r];
    matches.push_back({a.points[i], b.points[r], votes(i, r), Scalar(0), i, r, Scalar(0)});
  }
  std::sort(matches.begin(), matches.end(), [](const auto& x, const auto& y) {
    return x.votes != y.votes ? x.votes > y.votes : x.feature_a < y.feature_a;
  });
  return matches;
}

template <class Scalar, class Index>
Result<std::vector<Match<Scalar, Index>>> nearest_correspondence(const MapSet<Scalar, Index>& a,
                                                                 const MapSet<Scalar, Index>& b) {
  Status status = detail::check_comparable(a, b, MapKind::single_point);
  if (!status) return status;
  const NearestMap<Scalar> index(b);
  std::vector<Match<Scalar, Index>> matches;
  for (std::size_t i = 0; i < a.map_count(); ++i) {
    if (a.states[i] != MapState::defined) continue;
    const auto [r, d] = index.nearest(a.map(i));
    if (r == npos) continue;
    matches.push_back({a.points[i], b.points[r], 0, d, i, r, Scalar(0)});
  }
  std::sort(matches.begin(), matches.end(), [](const auto& x, const auto& y) {
    return x.distance != y.distance ? x.distance < y.distance : x.feature_a < y.feature_a;
  });
  return matches;
}

// ---------------------------------------------------------------------------- consistent ---

namespace detail {

// The fields describe the map set's points on the map set's mesh (`shape` names them: "A").
template <class Scalar, class Index>
Status check_maps_and_fields(const MapSet<Scalar, Index>& maps,
                             const GeodesicFields<Scalar, Index>& fields, const char* shape) {
  const std::string what = std::string("the fields of ") + shape;
  Status status = check_field_arrays(fields, what.c_str());
  if (!status) return status;
  if (maps.mesh_id != fields.mesh_id) {
    return failure(Error::invalid_argument, "the maps and the fields of ", shape,
                   " were made on different meshes (mesh ", hex(maps.mesh_id), " and mesh ",
                   hex(fields.mesh_id), ")");
  }
  if (maps.points != fields.sources) {
    return failure(Error::invalid_argument, "the maps of ", shape,
                   " are of other points than its fields (", maps.points.size(), " and ",
                   fields.size(), " points)");
  }
  return {};
}

inline Status check_consistent_options(const ConsistentOptions& o) {
  if (o.candidates == 0 || o.candidates > 64) {
    return failure(Error::invalid_argument, "candidates must be between 1 and 64, got ",
                   o.candidates);
  }
  if (Status status = check_non_negative("alpha", o.alpha); !status) return status;
  if (!(o.discretise >= 0 && o.discretise <= 1))
    return failure(Error::invalid_argument, "discretise must be in [0, 1], got ", o.discretise);
  if (!(o.keep >= 0 && o.keep <= 1))
    return failure(Error::invalid_argument, "keep must be in [0, 1], got ", o.keep);
  if (o.rounds > 1000)
    return failure(Error::invalid_argument, "rounds must be at most 1000, got ", o.rounds);
  if (o.neighbours > 1024)
    return failure(Error::invalid_argument, "neighbours must be at most 1024, got ", o.neighbours);
  return {};
}

// Progress of one phase of a longer job: done counts on from `before`, out of `total`.
inline BatchOptions phase_of(const BatchOptions& batch, std::size_t before, std::size_t total) {
  BatchOptions out = batch;
  if (batch.progress) {
    out.progress = [&batch, before, total](std::size_t done, std::size_t) {
      return batch.progress(before + done, total);
    };
  }
  return out;
}

template <class Scalar>
Scalar median_of(std::vector<Scalar> values, Scalar otherwise) {
  if (values.empty()) return otherwise;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The two terms of eq. (2)-(3) between two matches p -> r and q -> t of A's features to B's,
// each over its typical value on right pairs, and their affinity (see ConsistentOptions).
template <class Scalar, class Index>
class PairCost {
 public:
  PairCost(const MapSet<Scalar, Index>& a, const GeodesicFields<Scalar, Index>& fa,
           const MapSet<Scalar, Index>& b, const GeodesicFields<Scalar, Index>& fb, double alpha)
      : a_(a), fa_(fa), b_(b), fb_(fb), alpha_(static_cast<Scalar>(alpha)) {}

  Scalar distance_a(std::size_t p, std::size_t q) const { return distance(fa_, p, q); }
  Scalar distance_b(std::size_t r, std::size_t t) const { return distance(fb_, r, t); }
  Scalar scale() const noexcept { return scale_; }
  // delta: the L1 distance of the two maps of each direction, averaged (2 where undefined).
  Scalar dissimilarity(std::size_t p, std::size_t q, std::size_t r, std::size_t t) const {
    return (l1(a_.pair_index(p, q), b_.pair_index(r, t)) +
            l1(a_.pair_index(q, p), b_.pair_index(t, r))) /
           Scalar(2);
  }
  // gamma: |s d_A - d_B| (+inf where a distance is: another component).
  Scalar inconsistency(std::size_t p, std::size_t q, std::size_t r, std::size_t t) const {
    return std::abs(scale_ * distance_a(p, q) - distance_b(r, t));
  }
  // exp(-(delta / sigma_delta)^2 - alpha (gamma / sigma_gamma)^2), the geodesic term once
  // calibrate_geometry() has set its scales.
  Scalar affinity(std::size_t p, std::size_t q, std::size_t r, std::size_t t) const {
    const Scalar d = dissimilarity(p, q, r, t) / sigma_delta_;
    Scalar exponent = d * d;
    if (geometry_) {
      const Scalar g = inconsistency(p, q, r, t) / sigma_gamma_;
      exponent += alpha_ * g * g;
    }
    return std::isfinite(exponent) ? std::exp(-exponent) : Scalar(0);
  }
  // sigma_delta: the median delta over the pairs of a matching (per feature of A, a feature
  // of B or npos) that is mostly right: the most-voted one.
  void calibrate_dissimilarity(const std::vector<std::size_t>& image) {
    std::vector<Scalar> deltas;
    for_pairs(image, [&](std::size_t p, std::size_t q) {
      deltas.push_back(dissimilarity(p, q, image[p], image[q]));
    });
    // The floor keeps the affinity defined where every right pair costs nothing (a shape and
    // its exact copy).
    sigma_delta_ = std::max(median_of(deltas, Scalar(1)), Scalar(1e-6));
  }
  // s, the median ratio d_B / d_A, and sigma_gamma, the median gamma, over the pairs of a
  // matching; from then on the affinity has the geodesic term (when alpha > 0). The most-voted
  // matching would not do for s: on a partial A its wrong matches lie farther apart on B.
  void calibrate_geometry(const std::vector<std::size_t>& image) {
    std::vector<Scalar> ratios, gammas;
    for_pairs(image, [&](std::size_t p, std::size_t q) {
      const Scalar da = distance_a(p, q), db = distance_b(image[p], image[q]);
      if (da > 0 && db > 0 && std::isfinite(da) && std::isfinite(db)) ratios.push_back(db / da);
    });
    scale_ = median_of(ratios, Scalar(1));
    for_pairs(image, [&](std::size_t p, std::size_t q) {
      const Scalar g = inconsistency(p, q, image[p], image[q]);
      if (std::isfinite(g)) gammas.push_back(g);
    });
    sigma_gamma_ = std::max(median_of(gammas, Scalar(1)), Scalar(1e-6) * distance_scale());
    geometry_ = alpha_ > 0;
  }

 private:
  static Scalar distance(const GeodesicFields<Scalar, Index>& f, std::size_t i, std::size_t j) {
    return f.distances(i)[static_cast<std::size_t>(f.sources[j])];
  }
  Scalar distance_scale() const { return std::max(fb_.largest_distance(), Scalar(1e-30)); }
  Scalar l1(std::size_t ka, std::size_t kb) const {
    if (a_.states[ka] != MapState::defined || b_.states[kb] != MapState::defined) return Scalar(2);
    const Scalar* x = a_.map(ka);
    const Scalar* y = b_.map(kb);
    Scalar sum = 0;
    for (std::size_t k = 0; k < a_.values_per_map(); ++k) sum += std::abs(x[k] - y[k]);
    return sum;
  }
  template <class Visit>
  static void for_pairs(const std::vector<std::size_t>& image, Visit&& visit) {
    for (std::size_t p = 0; p < image.size(); ++p) {
      for (std::size_t q = p + 1; q < image.size(); ++q) {
        if (image[p] != npos && image[q] != npos && image[p] != image[q]) visit(p, q);
      }
    }
  }
  const MapSet<Scalar, Index>& a_;
  const GeodesicFields<Scalar, Index>& fa_;
  const MapSet<Scalar, Index>& b_;
  const GeodesicFields<Scalar, Index>& fb_;
  Scalar alpha_;
  Scalar scale_ = 1, sigma_delta_ = 1, sigma_gamma_ = 1;
  bool geometry_ = false;
};

// Step 1: per feature of A, the `count` features of B with most of its votes (ties: lower
// index; none without votes), as (feature of A, feature of B) pairs, most voted first.
inline std::vector<std::pair<std::size_t, std::size_t>> vote_candidates(const Votes& votes,
                                                                        std::size_t count) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::vector<std::size_t> order(votes.nb);
  const std::size_t kept = std::min(count, votes.nb);
  for (std::size_t i = 0; i < votes.na; ++i) {
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(kept), order.end(),
                      [&](std::size_t r, std::size_t t) {
                        return votes(i, r) != votes(i, t) ? votes(i, r) > votes(i, t) : r < t;
                      });
    for (std::size_t k = 0; k < kept && votes(i, order[k]) > 0; ++k) out.push_back({i, order[k]});
  }
  return out;
}

// Steps 2 and 3: the affinity matrix of the candidates, its principal eigenvector by power
// iteration (Leordeanu and Hebert 2005), and the greedy one-to-one discretisation. Returns,
// per feature of A, its feature of B or npos.
template <class Scalar, class Index>
Result<std::vector<std::size_t>> spectral_matching(
    const PairCost<Scalar, Index>& cost,
    const std::vector<std::pair<std::size_t, std::size_t>>& candidates, std::size_t na,
    std::size_t nb, double discretise, const BatchOptions& batch) {
  const std::size_t n = candidates.size();
  std::vector<Scalar> affinity(n * n, Scalar(0));
  Status status = parallel_for(n, batch, [&](unsigned, std::size_t x) {
    const auto [p, r] = candidates[x];
    for (std::size_t y = 0; y < n; ++y) {
      const auto [q, t] = candidates[y];
      if (p != q && r != t) affinity[x * n + y] = cost.affinity(p, q, r, t);
    }
  });
  if (!status) return status;
  std::vector<Scalar> v(n, Scalar(1)), next(n);
  for (int iteration = 0; iteration < 100; ++iteration) {
    Scalar norm = 0;
    for (std::size_t x = 0; x < n; ++x) {
      Scalar sum = 0;
      for (std::size_t y = 0; y < n; ++y) sum += affinity[x * n + y] * v[y];
      next[x] = sum;
      norm += sum * sum;
    }
    if (!(norm > 0)) break;  // no two candidates agree: nothing to match
    norm = std::sqrt(norm);
    Scalar change = 0;
    for (std::size_t x = 0; x < n; ++x) {
      change += std::abs(next[x] / norm - v[x]);
      v[x] = next[x] / norm;
    }
    if (change < Scalar(1e-7)) break;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t x, std::size_t y) { return v[x] != v[y] ? v[x] > v[y] : x < y; });
  std::vector<std::size_t> image(na, npos);
  std::vector<char> taken(nb, 0);
  const Scalar floor = n ? static_cast<Scalar>(discretise) * v[order.front()] : Scalar(0);
  for (const std::size_t x : order) {
    const auto [p, r] = candidates[x];
    if (!(v[x] > 0) || v[x] < floor) break;
    if (image[p] != npos || taken[r]) continue;
    image[p] = r;
    taken[r] = 1;
  }
  return image;
}

// The support of p -> r: its summed affinity with the other matches of `image`.
template <class Scalar, class Index>
Scalar support(const PairCost<Scalar, Index>& cost, const std::vector<std::size_t>& image,
               std::size_t p, std::size_t r) {
  Scalar sum = 0;
  for (std::size_t q = 0; q < image.size(); ++q) {
    if (q != p && image[q] != npos && image[q] != r) sum += cost.affinity(p, q, r, image[q]);
  }
  return sum;
}

// Step 4, one round: every feature of A takes the feature of B with the largest support
// (ties: lower index), all at once; then one-to-one by support (ties: lower feature of A),
// keeping those with `keep` of the best support. Returns the new matches; `supports` gets
// theirs.
template <class Scalar, class Index>
Result<std::vector<std::size_t>> refine_once(const PairCost<Scalar, Index>& cost,
                                             const std::vector<std::size_t>& image, std::size_t nb,
                                             double keep, const BatchOptions& batch,
                                             std::vector<Scalar>& supports) {
  const std::size_t na = image.size();
  std::vector<std::size_t> best(na, npos);
  std::vector<Scalar> best_support(na, Scalar(0));
  Status status = parallel_for(na, batch, [&](unsigned, std::size_t p) {
    for (std::size_t r = 0; r < nb; ++r) {
      const Scalar s = support(cost, image, p, r);
      if (s > best_support[p]) best_support[p] = s, best[p] = r;
    }
  });
  if (!status) return status;
  std::vector<std::size_t> order(na);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return best_support[x] != best_support[y] ? best_support[x] > best_support[y] : x < y;
  });
  const Scalar floor = na ? static_cast<Scalar>(keep) * best_support[order.front()] : Scalar(0);
  std::vector<std::size_t> next(na, npos);
  std::vector<char> taken(nb, 0);
  supports.assign(na, Scalar(0));
  for (const std::size_t p : order) {
    if (best[p] == npos || !(best_support[p] > 0) || best_support[p] < floor) break;
    if (taken[best[p]]) continue;
    next[p] = best[p];
    taken[best[p]] = 1;
    supports[p] = best_support[p];
  }
  return next;
}

// The score of a match: the margin of its support over the next best feature of B, relative
// to its own (1: no other feature of B fits nearly as well; 0: another fits as well). A
// feature whose true image lies between two features of B, or near a symmetric twin, scores
// low, so the best matches come first.
template <class Scalar, class Index>
Scalar support_margin(const PairCost<Scalar, Index>& cost, const std::vector<std::size_t>& image,
                      std::size_t p, std::size_t nb, Scalar own) {
  if (!(own > 0)) return Scalar(0);
  Scalar second = 0;
  for (std::size_t t = 0; t < nb; ++t) {
    if (t != image[p]) second = std::max(second, support(cost, image, p, t));
  }
  return std::max(Scalar(0), own - second) / own;
}

// Step 5: the vertex of B where matched feature p lies, near its feature r = image[p]: of the
// vertices within `radius` of r (r included), the one whose distances to the images of p's
// `neighbours` nearest other matches (on A) best agree, in L1, with p's own times the scale:
// eq. (2)'s geodesic term for p, minimised over B's vertices (ties: lower vertex).
template <class Scalar, class Index>
Index locate(const PairCost<Scalar, Index>& cost, const GeodesicFields<Scalar, Index>& fb,
             const std::vector<std::size_t>& image, std::size_t p, std::size_t neighbours,
             Scalar radius, std::vector<std::pair<Scalar, std::size_t>>& near) {
  const std::size_t r = image[p];
  near.clear();
  for (std::size_t q = 0; q < image.size(); ++q) {
    const Scalar d = cost.distance_a(p, q);
    if (q != p && image[q] != npos && std::isfinite(d)) near.push_back({d, q});
  }
  const std::size_t k = std::min(neighbours, near.size());
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
  near.resize(k);
  const Scalar* from_r = fb.distances(r);
  Index best_vertex = fb.sources[r];
  Scalar best = infinity<Scalar>();
  for (std::size_t w = 0; w < fb.vertex_count && k > 0; ++w) {
    if (!(from_r[w] <= radius)) continue;
    Scalar sum = 0;
    for (const auto& [d, q] : near) sum += std::abs(cost.scale() * d - fb.distances(image[q])[w]);
    if (sum < best) best = sum, best_vertex = static_cast<Index>(w);
  }

  return best_vertex;
}

// The spacing of B's features: the median distance from a feature to its nearest other.
template <class Scalar, class Index>
Scalar feature_spacing(const GeodesicFields<Scalar, Index>& f) {
  std::vector<Scalar> nearest;
  for (std::size_t r = 0; r < f.size(); ++r) {
    Scalar d = infinity<Scalar>();
    for (std::size_t t = 0; t < f.size(); ++t) {
      const Scalar x = f.distances(r)[static_cast<std::size_t>(f.sources[t])];
      if (t != r && x > 0) d = std::min(d, x);
    }
    if (std::isfinite(d)) nearest.push_back(d);
  }
  return median_of(nearest, Scalar(0));
}

}  // namespace detail

template <class Scalar, class Index>
Result<std::vector<Match<Scalar, Index>>> consistent_correspondence(
    const MapSet<Scalar, Index>& maps_a, const GeodesicFields<Scalar, Index>& fields_a,
    const MapSet<Scalar, Index>& maps_b, const GeodesicFields<Scalar, Index>& fields_b,
    const ConsistentOptions& options) {
  Status status = detail::check_consistent_options(options);
  if (status) status = detail::check_comparable(maps_a, maps_b, MapKind::bilateral);
  if (status) status = detail::check_maps_and_fields(maps_a, fields_a, "A");
  if (status) status = detail::check_maps_and_fields(maps_b, fields_b, "B");
  if (!status) return status;
  const std::size_t na = maps_a.points.size(), nb = maps_b.points.size();
  // Progress runs over four phases of na steps: the votes, the affinity rows, the rounds, the
  // scores and locations.
  const BatchOptions& batch = options.batch;
  auto votes = detail::cast_votes(maps_a, maps_b, detail::phase_of(batch, 0, 4 * na));
  if (!votes) return votes.status();
  const auto candidates = detail::vote_candidates(*votes, options.candidates);
  detail::PairCost<Scalar, Index> cost(maps_a, fields_a, maps_b, fields_b, options.alpha);
  std::vector<std::size_t> top(na, npos);
  for (const auto& [p, r] : candidates) {
    if (top[p] == npos) top[p] = r;  // each feature's most voted comes first
  }
  cost.calibrate_dissimilarity(top);
  auto image = detail::spectral_matching(cost, candidates, na, nb, options.discretise,
                                         detail::phase_of(batch, na, 4 * na));
  if (!image) return image.status();
  cost.calibrate_geometry(*image);
  std::vector<Scalar> supports(na, Scalar(0));
  for (std::size_t p = 0; p < na; ++p) {
    if ((*image)[p] != npos) supports[p] = detail::support(cost, *image, p, (*image)[p]);
  }
  for (std::size_t round = 0; round < options.rounds; ++round) {
    std::vector<Scalar> next_supports;
    auto next = detail::refine_once(cost, *image, nb, options.keep,
                                    detail::phase_of(batch, 2 * na, 4 * na), next_supports);
    if (!next) return next.status();
    const bool settled = *next == *image;
    *image = std::move(*next);
    supports = std::move(next_supports);
    if (settled) break;
  }
  // Scores and locations, each from the final matching alone.
  std::vector<Index> located(na);
  std::vector<Scalar> scores(na, Scalar(0));
  const Scalar radius = detail::feature_spacing(fields_b);
  status = detail::parallel_for(
      na, detail::phase_of(batch, 3 * na, 4 * na), [&](unsigned, std::size_t p) {
        const std::size_t r = (*image)[p];
        if (r == npos) return;
        std::vector<std::pair<Scalar, std::size_t>> near;
        located[p] = options.neighbours == 0 ? maps_b.points[r]
                                             : detail::locate(cost, fields_b, *image, p,
                                                              options.neighbours, radius, near);
        scores[p] = detail::support_margin(cost, *image, p, nb, supports[p]);
      });
  if (!status) return status;
  std::vector<Match<Scalar, Index>> matches;
  for (std::size_t p = 0; p < na; ++p) {
    const std::size_t r = (*image)[p];
    if (r != npos)
      matches.push_back({maps_a.points[p], located[p], (*votes)(p, r), Scalar(0), p, r, scores[p]});
  }
  std::sort(matches.begin(), matches.end(), [](const auto& x, const auto& y) {
    return x.score != y.score ? x.score > y.score : x.feature_a < y.feature_a;
  });
  return matches;
}

// ---------------------------------------------------------------------------- retrieval ----

template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> retrieval_signature(const Mesh<Scalar, Index>& mesh,
                                                  std::size_t points, const MapOptions& options,
                                                  const BatchOptions& batch) {
  SamplingOptions sampling;
  sampling.batch = batch;
  auto fields = farthest_point_fields(mesh, points, sampling);
  if (!fields) return fields.status();
  return bilateral_maps(mesh, *fields, options, batch);
}

namespace detail {

// The nearest-map distances between two signatures, from the matrix of L1 distances between
// their defined maps, each computed once: the row minima (each of f1's maps to its nearest in
// f2) summed in map order, and with `Columns` the column minima (each of f2's maps to its
// nearest in f1). At retrieval sizes (hundreds of maps) pruning seldom skips a map, so this
// beats two pruned nearest-map passes (380 x 380 maps: 0.86 ms against 1.16 ms), and the sums
// are the nearest-map search's to the last bit.
template <class Scalar>
struct NearestMaps {
  Scalar rows = 0;               // the sum of the row minima
  std::size_t row_count = 0;     // f1's defined maps
  std::size_t column_count = 0;  // f2's defined maps
  std::vector<Scalar> columns;   // with Columns: the column minima, in f2's map order
};

template <bool Columns, class Scalar, class Index>
NearestMaps<Scalar> nearest_maps(const MapSet<Scalar, Index>& f1, const MapSet<Scalar, Index>& f2) {
  const std::size_t bins = f1.values_per_map();
  std::vector<const Scalar*> columns;
  for (std::size_t k = 0; k < f2.map_count(); ++k) {
    if (f2.states[k] == MapState::defined) columns.push_back(f2.map(k));
  }
  NearestMaps<Scalar> out;
  out.column_count = columns.size();
  if constexpr (Columns) out.columns.assign(columns.size(), infinity<Scalar>());
  for (std::size_t k = 0; k < f1.map_count(); ++k) {
    if (f1.states[k] != MapState::defined) continue;
    ++out.row_count;
    const Scalar* x = f1.map(k);
    Scalar nearest = infinity<Scalar>();
    for (std::size_t c = 0; c < columns.size(); ++c) {
      Scalar d = 0;
      for (std::size_t b = 0; b < bins; ++b) d += std::abs(x[b] - columns[c][b]);
      nearest = std::min(nearest, d);
      if constexpr (Columns) out.columns[c] = std::min(out.columns[c], d);
    }
    out.rows += nearest;
  }
  return out;
}

// Eq. (5): both sums (+inf when a side has no defined map).
template <class Scalar, class Index>
Scalar eq5_distance(const MapSet<Scalar, Index>& f1, const MapSet<Scalar, Index>& f2) {
  const NearestMaps<Scalar> m = nearest_maps<true>(f1, f2);
  if (m.row_count == 0 || m.column_count == 0) return infinity<Scalar>();
  Scalar cols = 0;
  for (const Scalar d : m.columns) cols += d;
  return m.rows + cols;
}

// Its directed half as a mean over the query's maps (partial_distance).
template <class Scalar, class Index>
Scalar directed_distance(const MapSet<Scalar, Index>& query, const MapSet<Scalar, Index>& shape) {
  const NearestMaps<Scalar> m = nearest_maps<false>(query, shape);
  if (m.row_count == 0 || m.column_count == 0) return infinity<Scalar>();
  return m.rows / static_cast<Scalar>(m.row_count);
}

// The partial ranking's score: the directed distance, plus a quarter of the mean distance from
// the better half of the shape's maps to their nearest in the query. The directed half alone
// never asks whether the shape has what the query has; all of the reverse half counts the maps
// of the part the query lacks (eq. (5)'s fault); its better half is about the part the query
// has. 20-point queries against 30-point members, top-3 (docs/evaluation.md): watertight10 with
// holes 0.675 -> 0.790, cut by 40% 0.855 -> 0.875, complete 0.985 -> 0.990; TOSCA cut 0.947 ->
// 0.974, with holes and complete unchanged (0.934, 1.000). Weights 0.5 and 1 did worse; shares
// 0.3 and 0.6 of the shape's maps came within 2 points of the half.
constexpr double partial_reverse_weight = 0.25, partial_reverse_share = 0.5;

template <class Scalar, class Index>
std::pair<Scalar, Scalar> partial_distance_and_score(const MapSet<Scalar, Index>& query,
                                                     const MapSet<Scalar, Index>& shape) {
  NearestMaps<Scalar> m = nearest_maps<true>(query, shape);
  if (m.row_count == 0 || m.column_count == 0) return {infinity<Scalar>(), infinity<Scalar>()};
  const Scalar directed = m.rows / static_cast<Scalar>(m.row_count);
  const std::size_t kept = std::max<std::size_t>(
      1, static_cast<std::size_t>(partial_reverse_share * static_cast<double>(m.columns.size())));
  std::nth_element(m.columns.begin(), m.columns.begin() + static_cast<std::ptrdiff_t>(kept - 1),
                   m.columns.end());
  std::sort(m.columns.begin(), m.columns.begin() + static_cast<std::ptrdiff_t>(kept));
  Scalar covered = 0;
  for (std::size_t i = 0; i < kept; ++i) covered += m.columns[i];
  const Scalar weight = static_cast<Scalar>(partial_reverse_weight);
  return {directed, directed + weight * covered / static_cast<Scalar>(kept)};
}

}  // namespace detail

template <class Scalar, class Index>
Result<Scalar> set_distance(const MapSet<Scalar, Index>& f1, const MapSet<Scalar, Index>& f2) {
  Status status = detail::check_map_set(f1, "the first signature");
  if (status) status = detail::check_map_set(f2, "the second signature");
  if (status) status = detail::same_recipe(f1.recipe, f2.recipe, "the signatures");
  if (!status) return status;
  return detail::eq5_distance(f1, f2);
}

template <class Scalar, class Index>
Result<Scalar> partial_distance(const MapSet<Scalar, Index>& query,
                                const MapSet<Scalar, Index>& shape) {
  Status status = detail::check_map_set(query, "the query");
  if (status) status = detail::check_map_set(shape, "the shape");
  if (status) status = detail::same_recipe(query.recipe, shape.recipe, "the query and the shape");
  if (!status) return status;
  return detail::directed_distance(query, shape);
}

template <class Scalar>
Scalar neighbourhood_radius(std::vector<Scalar> distances, std::size_t k) {
  distances.erase(std::remove_if(distances.begin(), distances.end(),
                                 [](Scalar d) { return !std::isfinite(d); }),
                  distances.end());
  if (distances.empty() || k == 0) return detail::infinity<Scalar>();
  const std::size_t m = std::min(k, distances.size());
  std::partial_sort(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(m),
                    distances.end());
  Scalar sum = 0;
  for (std::size_t i = 0; i < m; ++i) sum += distances[i];
  return sum / static_cast<Scalar>(m);
}

template <class Scalar>
Scalar ranking_score(Scalar d, Scalar r_query, Scalar r_shape, Ranking ranking) {
  const bool usable =
      r_query > 0 && r_shape > 0 && std::isfinite(r_query) && std::isfinite(r_shape);
  if (ranking == Ranking::set_distance || ranking == Ranking::partial || !usable ||
      !std::isfinite(d))
    return d;
  if (ranking == Ranking::local_scaling) return d / std::sqrt(r_query * r_shape);
  return d - (r_query + r_shape) / 2;
}

namespace detail {

inline Status check_ranking(const RankingOptions& options) {
  if (options.neighbours == 0 || options.neighbours > 1024) {
    return failure(Error::invalid_argument, "neighbours must be between 1 and 1024, got ",
                   options.neighbours);
  }
  return {};
}

// A collection's recipe and ranking are ones the library can make and rank: a collection
// with others holds nothing (add, rank and save_collection say why).
inline Status check_collection(const SignatureRecipe& recipe, const RankingOptions& ranking) {
  const unsigned region = static_cast<unsigned>(recipe.maps.region),
                 graph = static_cast<unsigned>(recipe.graph),
                 method = static_cast<unsigned>(ranking.ranking);
  if (region > 1 || graph > 2 || method > 3 || recipe.strip_depth < 2 || recipe.strip_depth > 8) {
    return failure(Error::invalid_argument,
                   "the collection's recipe or ranking is invalid: region ", region, ", graph ",
                   graph, ", strip depth ", recipe.strip_depth, ", ranking ", method);
  }
  if (recipe.points < 2 || recipe.query_points == 1) {
    return failure(Error::invalid_argument, "the collection's recipe has ",
                   recipe.points < 2 ? recipe.points : recipe.query_points,
                   recipe.points < 2 ? " points" : " query points", "; signatures need at least 2");
  }
  Status status = check_map_options(recipe.maps);
  if (status) status = check_ranking(ranking);
  return status;
}

// The shortlist's summary of a signature: its maps among its first `summary_points` points.
// For farthest-point samples that is the signature of a coarser sampling (the greedy order
// makes every prefix a farthest-point sampling), and eq. (5) between two summaries costs
// 30 x 30 map distances instead of 380 x 380. It bounds nothing, hence "shortlist".
constexpr std::size_t summary_points = 6;

template <class Scalar, class Index>
MapSet<Scalar, Index> signature_summary(const MapSet<Scalar, Index>& set) {
  MapSet<Scalar, Index> summary;
  summary.mesh_id = set.mesh_id;
  summary.recipe = set.recipe;
  const std::size_t m = std::min(summary_points, set.points.size());
  summary.points.assign(set.points.begin(), set.points.begin() + static_cast<std::ptrdiff_t>(m));
  auto take = [&](std::size_t k) {
    summary.states.push_back(set.states[k]);
    summary.values.insert(summary.values.end(), set.map(k), set.map(k) + set.values_per_map());
  };
  for (std::size_t i = 0; i < m; ++i) {
    if (!set.pairwise()) take(i);
    for (std::size_t j = 0; set.pairwise() && j < m; ++j) {
      if (j != i) take(set.pair_index(i, j));
    }
  }
  return summary;
}

// The shortlist's first stage, among many members: a vector of fixed length per signature, so
// that a scan over 10^5 members takes milliseconds where their summaries would take seconds.
// Each defined map gives the positions (in [0, 1] along its values: for the paper's layout,
// along the path from p) of the 1/6, ..., 5/6 quantiles of its area; the vector holds, per
// quantile, the histogram of those positions over the maps, at 16 positions with linear
// interpolation. L1 between two vectors compares how the two shapes' maps are distributed.
// Alone it finds fewer of a shape's 10 nearest than the summaries (within the 20 nearest by
// it: 0.85 against 0.83 on watertight10, 0.80 against 0.95 on TOSCA), so it only narrows the
// members to prefilter_factor times the shortlist, among which the summaries choose.
constexpr std::size_t vector_quantiles = 5, vector_positions = 16;
constexpr std::size_t vector_length = vector_quantiles * vector_positions;
constexpr std::size_t prefilter_factor = 8;

template <class Scalar, class Index>
void append_summary_vector(const MapSet<Scalar, Index>& set, std::vector<Scalar>& out) {
  const std::size_t at = out.size(), size = set.values_per_map();
  out.resize(at + vector_length, Scalar(0));
  Scalar* histogram = out.data() + at;
  std::size_t maps = 0;
  for (std::size_t k = 0; k < set.map_count(); ++k) {
    if (set.states[k] != MapState::defined) continue;
    const Scalar* x = set.map(k);
    Scalar total = 0;
    for (std::size_t b = 0; b < size; ++b) total += x[b];
    if (!(total > 0)) continue;
    ++maps;
    Scalar before = 0;  // the area of the values before b
    std::size_t b = 0;
    for (std::size_t q = 0; q < vector_quantiles; ++q) {
      const Scalar wanted = total * Scalar(q + 1) / Scalar(vector_quantiles + 1);
      for (; b + 1 < size && before + x[b] < wanted; ++b) before += x[b];
      const Scalar inside = x[b] > 0 ? std::min(Scalar(1), (wanted - before) / x[b]) : Scalar(0.5);
      const Scalar position = (Scalar(b) + inside) / Scalar(size);  // in [0, 1]
      const Scalar t = std::max(Scalar(0), position * Scalar(vector_positions) - Scalar(0.5));
      const std::size_t low = std::min(static_cast<std::size_t>(t), vector_positions - 1);
      const Scalar high_share = low + 1 < vector_positions ? t - Scalar(low) : Scalar(0);
      histogram[q * vector_positions + low] += 1 - high_share;
      if (high_share > 0) histogram[q * vector_positions + low + 1] += high_share;
    }
  }
  for (std::size_t i = 0; maps > 0 && i < vector_length; ++i) histogram[i] /= Scalar(maps);
}

// measure(member) for each listed member, in parallel, `chunk` members per work item.
template <class T, class Measure>
Result<std::vector<T>> measure_listed(const std::vector<std::size_t>& listed, std::size_t chunk,
                                      const BatchOptions& batch, Measure&& measure) {
  std::vector<T> out(listed.size());
  Status status =
      parallel_for((listed.size() + chunk - 1) / chunk, batch, [&](unsigned, std::size_t c) {
        for (std::size_t i = c * chunk; i < std::min(listed.size(), (c + 1) * chunk); ++i)
          out[i] = measure(listed[i]);
      });
  if (!status) return status;
  return out;
}

// The `keep` of the listed members with the smallest keys (ties: lower index), in index order.
template <class Scalar, class Key>
Result<std::vector<std::size_t>> nearest_listed(const std::vector<std::size_t>& listed,
                                                std::size_t keep, const BatchOptions& batch,
                                                Key&& key) {
  BatchOptions quiet = batch;
  quiet.progress = nullptr;  // one progress report per call: the distances'
  // 256 members per work item: a key can take 0.1 us.
  auto keys = measure_listed<Scalar>(listed, 256, quiet, key);
  if (!keys) return keys.status();
  std::vector<std::pair<Scalar, std::size_t>> keyed(listed.size());
  for (std::size_t i = 0; i < listed.size(); ++i) keyed[i] = {(*keys)[i], listed[i]};
  if (keyed.size() > keep) {
    std::nth_element(keyed.begin(), keyed.begin() + static_cast<std::ptrdiff_t>(keep), keyed.end());
    keyed.resize(keep);
  }
  std::vector<std::size_t> out;
  out.reserve(keyed.size());
  for (const auto& entry : keyed) out.push_back(entry.second);
  std::sort(out.begin(), out.end());
  return out;
}

// The map recipe of a collection's signatures.
inline MapRecipe map_recipe(const SignatureRecipe& recipe) {
  MapRecipe out;
  out.layout = recipe.maps;
  out.graph = recipe.graph;
  out.strip_depth = recipe.graph == Graph::strips ? recipe.strip_depth : 0;
  return out;
}

// A signature may join a collection: whole, bilateral, with the recipe's points and maps.
template <class Scalar, class Index>
Status check_member(const SignatureRecipe& recipe, const MapSet<Scalar, Index>& signature,
                    const std::string& what) {
  Status status = check_map_set(signature, what.c_str());
  if (status)
    status = same_recipe(signature.recipe, map_recipe(recipe), what + " and the collection");
  if (!status) return status;
  if (signature.points.size() != recipe.points) {
    return failure(Error::invalid_argument, what, " has ", signature.points.size(),
                   " points; the collection's recipe has ", recipe.points);
  }
  return {};
}

// Keeps the k smallest of a sorted list after offering it d.
template <class Scalar>
void offer_nearest(std::vector<Scalar>& nearest, Scalar d, std::size_t k) {
  if (!std::isfinite(d) || (nearest.size() == k && !(d < nearest.back()))) return;
  nearest.insert(std::upper_bound(nearest.begin(), nearest.end(), d), d);
  if (nearest.size() > k) nearest.pop_back();
}

}  // namespace detail

template <class Scalar, class Index>
SignatureRecipe signature_recipe(const MapSet<Scalar, Index>& set) {
  SignatureRecipe out;
  out.points = set.points.size();
  out.maps = set.recipe.layout;
  out.graph = set.recipe.graph;
  if (set.recipe.graph == Graph::strips) out.strip_depth = set.recipe.strip_depth;
  return out;
}

template <class Scalar, class Index>
Collection<Scalar, Index>::Collection(const SignatureRecipe& recipe, const RankingOptions& ranking)
    : recipe_(recipe), ranking_(ranking) {}

template <class Scalar, class Index>
Scalar Collection<Scalar, Index>::radius(std::size_t i) const {
  return neighbourhood_radius(nearest_[i], ranking_.neighbours);
}

// Every member before `until` but `exclude`, or the shortlist of them: among many, first the
// prefilter_factor x shortlist nearest by summary vector, then the shortlist nearest among those
// by summary.
template <class Scalar, class Index>
Result<std::vector<std::size_t>> Collection<Scalar, Index>::candidates(
    const MapSet<Scalar, Index>& summary, const Scalar* vector, std::size_t exclude,
    std::size_t until, const BatchOptions& batch) const {
  std::vector<std::size_t> listed;
  listed.reserve(until);
  for (std::size_t i = 0; i < until; ++i) {
    if (i != exclude) listed.push_back(i);
  }
  const std::size_t shortlist = ranking_.shortlist;
  if (shortlist == 0 || listed.size() <= shortlist) return listed;
  if (listed.size() > detail::prefilter_factor * shortlist) {
    auto near = detail::nearest_listed<Scalar>(
        listed, detail::prefilter_factor * shortlist, batch, [&](std::size_t i) {
          const Scalar* other = vectors_.data() + i * detail::vector_length;
          Scalar d = 0;
          for (std::size_t b = 0; b < detail::vector_length; ++b)
            d += std::abs(vector[b] - other[b]);
          return d;
        });
    if (!near) return near.status();
    listed = std::move(*near);
  }
  return detail::nearest_listed<Scalar>(listed, shortlist, batch, [&](std::size_t i) {
    return detail::eq5_distance(summary, summaries_[i]);
  });
}

template <class Scalar, class Index>
Status Collection<Scalar, Index>::insert(MapSet<Scalar, Index> signature, std::string name) {
  Status status = detail::check_collection(recipe_, ranking_);
  if (status) status = detail::check_member(recipe_, signature, "signature '" + name + "'");
  if (!status) return status;
  summaries_.push_back(detail::signature_summary(signature));
  detail::append_summary_vector(signature, vectors_);
  signatures_.push_back(std::move(signature));
  names_.push_back(std::move(name));
  nearest_.emplace_back();
  return {};
}

template <class Scalar, class Index>
Result<std::vector<MemberDistance<Scalar>>> Collection<Scalar, Index>::distances(
    std::size_t first, std::size_t last, const BatchOptions& batch) const {
  if (first > last || last > size()) {
    return detail::failure(Error::invalid_argument, "members ", first, " to ", last,
                           " are not a block of a collection of ", size());
  }
  std::vector<MemberDistance<Scalar>> out;
  // Eq. (5) and the partial distance rank without radii: their members need no distances.
  if (ranking_.ranking == Ranking::set_distance || ranking_.ranking == Ranking::partial) return out;
  for (std::size_t added = first; added < last; ++added) {
    auto listed = candidates(summaries_[added], vectors_.data() + added * detail::vector_length,
                             npos, added, batch);
    if (!listed) return listed.status();
    auto found = detail::measure_listed<Scalar>(*listed, 1, batch, [&](std::size_t i) {
      return detail::eq5_distance(signatures_[added], signatures_[i]);
    });
    if (!found) return found.status();
    for (std::size_t i = 0; i < listed->size(); ++i)
      out.push_back({added, (*listed)[i], (*found)[i]});
  }
  return out;
}

template <class Scalar, class Index>
Status Collection<Scalar, Index>::offer(const std::vector<MemberDistance<Scalar>>& distances) {
  for (std::size_t k = 0; k < distances.size(); ++k) {
    const MemberDistance<Scalar>& d = distances[k];
    if (d.added >= size() || d.member >= size() || d.added == d.member || std::isnan(d.distance) ||
        d.distance < 0) {
      return detail::failure(Error::invalid_argument, "distance ", k, " (members ", d.added,
                             " and ", d.member, ", ", d.distance,
                             ") is not one of a collection of ", size(),
                             ": two members, a distance >= 0; nothing was offered");
    }
  }
  for (const MemberDistance<Scalar>& d : distances) {
    detail::offer_nearest(nearest_[d.member], d.distance, ranking_.neighbours);
    detail::offer_nearest(nearest_[d.added], d.distance, ranking_.neighbours);
  }
  return {};
}

template <class Scalar, class Index>
Status Collection<Scalar, Index>::add(MapSet<Scalar, Index> signature, std::string name,
                                      const BatchOptions& batch) {
  Status status = insert(std::move(signature), std::move(name));
  if (!status) return status;
  auto found = distances(size() - 1, size(), batch);
  if (!found) {  // a cancel: the collection as it was
    summaries_.pop_back();
    vectors_.resize(vectors_.size() - detail::vector_length);
    signatures_.pop_back();
    names_.pop_back();
    nearest_.pop_back();
    return found.status();
  }
  return offer(*found);
}

template <class Scalar, class Index>
Result<std::vector<Ranked<Scalar>>> Collection<Scalar, Index>::rank(
    const MapSet<Scalar, Index>& query, const BatchOptions& batch, std::size_t exclude) const {
  Status status = detail::check_collection(recipe_, ranking_);
  if (status) status = detail::check_map_set(query, "the query");
  if (status) {
    status = detail::same_recipe(query.recipe, detail::map_recipe(recipe_),
                                 "the query and the collection's signatures");
  }
  if (!status) return status;
  std::vector<Scalar> vector;
  detail::append_summary_vector(query, vector);
  auto shortlisted =
      candidates(detail::signature_summary(query), vector.data(), exclude, size(), batch);
  if (!shortlisted) return shortlisted.status();
  const std::vector<std::size_t>& listed = *shortlisted;
  // Each listed shape's distance to the query, and the partial ranking's own score.
  const bool partial = ranking_.ranking == Ranking::partial;
  auto measured =
      detail::measure_listed<std::pair<Scalar, Scalar>>(listed, 1, batch, [&](std::size_t i) {
        if (partial) return detail::partial_distance_and_score(query, signatures_[i]);
        const Scalar d = detail::eq5_distance(query, signatures_[i]);
        return std::pair<Scalar, Scalar>(d, d);
      });
  if (!measured) return measured.status();
  std::vector<Scalar> distances(listed.size());
  for (std::size_t i = 0; i < listed.size(); ++i) distances[i] = (*measured)[i].first;
  const Scalar r_query = neighbourhood_radius(distances, ranking_.neighbours);
  std::vector<Ranked<Scalar>> ranked(listed.size());
  for (std::size_t i = 0; i < listed.size(); ++i) {
    const auto [d, partial_score] = (*measured)[i];
    const Scalar score =
        partial ? partial_score : ranking_score(d, r_query, radius(listed[i]), ranking_.ranking);
    ranked[i] = {listed[i], score, d};
  }
  std::sort(ranked.begin(), ranked.end(), [](const Ranked<Scalar>& x, const Ranked<Scalar>& y) {
    return x.score != y.score ? x.score < y.score : x.shape < y.shape;
  });
  return ranked;
}

template <class Scalar, class Index>
Result<std::vector<Ranked<Scalar>>> rank_collection(
    const MapSet<Scalar, Index>& query, const std::vector<MapSet<Scalar, Index>>& collection,
    const RankingOptions& ranking, const BatchOptions& batch) {
  Status status = detail::check_ranking(ranking);
  if (status) status = detail::check_map_set(query, "the query");
  if (!status) return status;
  // The members' recipe (the first one's; the others must agree), which the query must share.
  const SignatureRecipe recipe = signature_recipe(collection.empty() ? query : collection.front());
  Collection<Scalar, Index> held(recipe, ranking);
  for (std::size_t c = 0; c < collection.size(); ++c) {
    status = held.add(collection[c], std::to_string(c), batch);
    if (!status) return status;
  }
  return held.rank(query, batch);
}

// ---------------------------------------------------------------------------- files -------

namespace detail {

// Version 2 (library 0.2): every map set carries its mesh id and its recipe. Version 3: a
// signature file also holds the name of its shape, so that a collection assembled from
// signature files names its members as one built in one process does; a collection file, the
// points of its queries. Version 2 files are still read (no name; queries of the members'
// points).
constexpr std::uint32_t oldest_format_version = 2, file_format_version = 3;
constexpr std::uint32_t byte_order_mark = 0x01020304;
constexpr std::size_t file_header_size = 40;
constexpr const char* signature_magic = "BMAPSIG\n";
constexpr const char* collection_magic = "BMAPCOL\n";

inline std::uint64_t fnv1a(const unsigned char* data, std::size_t size) {
  std::uint64_t hash = 14695981039346656037ull;
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ data[i]) * 1099511628211ull;
  return hash;
}

// Little-endian, byte by byte, so files move between machines.
struct ByteWriter {
  std::vector<unsigned char> bytes;
  void u8(std::uint8_t v) { bytes.push_back(v); }
  void u32(std::uint32_t v) {
    for (unsigned i = 0; i < 4; ++i) bytes.push_back(static_cast<unsigned char>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (unsigned i = 0; i < 8; ++i) bytes.push_back(static_cast<unsigned char>(v >> (8 * i)));
  }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    u64(bits);
  }
  template <class Scalar>
  void scalar(Scalar v) {
    if constexpr (sizeof(Scalar) == 4) {
      std::uint32_t bits;
      std::memcpy(&bits, &v, 4);
      u32(bits);
    } else {
      f64(v);
    }
  }
  void text(const std::string& s) {
    u64(s.size());
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
};

// Reads what ByteWriter wrote; every read checks that the bytes are there, and the first
// shortfall is kept as the error (later reads then fail quietly).
class ByteReader {
 public:
  ByteReader() = default;
  ByteReader(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}
  std::size_t remaining() const noexcept { return size_ - at_; }
  const Status& status() const noexcept { return status_; }
  bool ok() const noexcept { return status_.ok(); }
  void fail(Status status) {
    if (status_) status_ = std::move(status);
  }
  bool take(std::size_t n, const char* what) {
    if (!status_) return false;
    if (remaining() < n) {
      fail(failure(Error::invalid_argument, "the file is truncated: ", what, " needs ", n,
                   " bytes at offset ", at_, ", ", remaining(), " are left"));
      return false;
    }
    return true;
  }
  std::uint64_t u(unsigned bytes, const char* what) {
    if (!take(bytes, what)) return 0;
    std::uint64_t v = 0;
    for (unsigned i = 0; i < bytes; ++i) v |= std::uint64_t{data_[at_ + i]} << (8 * i);
    at_ += bytes;
    return v;
  }
  double f64(const char* what) {
    const std::uint64_t bits = u(8, what);
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
  }
  template <class Scalar>
  Scalar scalar(const char* what) {
    if constexpr (sizeof(Scalar) == 4) {
      const std::uint32_t bits = static_cast<std::uint32_t>(u(4, what));
      Scalar v;
      std::memcpy(&v, &bits, 4);
      return v;
    } else {
      return static_cast<Scalar>(f64(what));
    }
  }
  // A count of items of `item_bytes` each that must still fit in the file: a corrupted count
  // fails here instead of allocating.
  std::size_t count(std::size_t item_bytes, const char* what) {
    const std::uint64_t n = u(8, what);
    if (ok() && n > remaining() / std::max<std::size_t>(item_bytes, 1)) {
      fail(failure(Error::invalid_argument, "the file is truncated or corrupted: ", what, " is ", n,
                   ", but only ", remaining(), " bytes follow"));
      return 0;
    }
    return static_cast<std::size_t>(n);
  }
  std::string text(const char* what) {
    const std::size_t n = count(1, what);
    if (!ok()) return {};
    std::string s(reinterpret_cast<const char*>(data_ + at_), n);
    at_ += n;
    return s;
  }

 private:
  const unsigned char* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t at_ = 0;
  Status status_;
};

template <class Scalar, class Index>
std::vector<unsigned char> envelope(const char* magic, const std::vector<unsigned char>& payload) {
  ByteWriter w;
  for (std::size_t i = 0; i < 8; ++i) w.u8(static_cast<std::uint8_t>(magic[i]));
  w.u32(file_format_version);
  w.u32(byte_order_mark);
  w.u32(BILATERAL_MAP_VERSION);
  w.u8(sizeof(Scalar));
  w.u8(sizeof(Index));
  w.u8(0);
  w.u8(0);
  w.u64(payload.size());
  w.u64(fnv1a(payload.data(), payload.size()));
  w.bytes.insert(w.bytes.end(), payload.begin(), payload.end());
  return std::move(w.bytes);
}

// Checks the header and the payload's length and hash; returns a reader on the payload and
// the file's format version.
template <class Scalar>
Result<std::pair<ByteReader, std::uint32_t>> open_envelope(const unsigned char* bytes,
                                                           std::size_t size, const char* magic,
                                                           const char* other_magic,
                                                           const char* kind) {
  if (bytes == nullptr && size > 0)
    return failure(Error::invalid_argument, "the ", kind, " bytes are null");
  if (size < file_header_size) {
    return failure(Error::invalid_argument, "the file is truncated: ", size,
                   " bytes, the header alone has ", file_header_size);
  }
  if (std::memcmp(bytes, magic, 8) != 0) {
    const bool other = std::memcmp(bytes, other_magic, 8) == 0;
    return failure(Error::invalid_argument, other ? "this is not a " : "not a bilateral_map ", kind,
                   other ? " file: it holds the other kind (signature or collection)"
                         : " file: its first 8 bytes differ");
  }
  ByteReader header(bytes + 8, file_header_size - 8);
  const std::uint64_t version = header.u(4, "the version"),
                      mark = header.u(4, "the byte-order mark");
  const std::uint64_t library = header.u(4, "the library version"),
                      scalar = header.u(1, "the scalar size");
  const std::uint64_t index = header.u(1, "the index size"),
                      reserved = header.u(2, "the reserved bytes");
  const std::uint64_t length = header.u(8, "the payload length"),
                      hash = header.u(8, "the payload hash");
  if (mark != byte_order_mark) {
    return failure(Error::invalid_argument, "the byte-order mark is ", mark, ", not ",
                   byte_order_mark, ": the file is corrupted or was not written by bilateral_map");
  }
  if (version == 1) {
    return failure(Error::invalid_argument, "file format version 1 (library version ", library,
                   ") does not record how its maps were made (region, theta, graph); this "
                   "library reads version ",
                   file_format_version, ": make the ", kind, " again");
  }
  if (version < oldest_format_version || version > file_format_version) {
    return failure(Error::invalid_argument, "file format version ", version, " (library version ",
                   library, ") is not a version this library reads (", oldest_format_version,
                   " to ", file_format_version, ")");
  }
  if (scalar != sizeof(Scalar)) {
    return failure(Error::invalid_argument, "the file holds ", scalar, "-byte scalars; this ", kind,
                   " type has ", sizeof(Scalar), "-byte ones (float is 4, double 8)");
  }
  if ((index != 1 && index != 2 && index != 4 && index != 8) || reserved != 0) {
    return failure(Error::invalid_argument, "the header is corrupted: index size ", index,
                   ", reserved bytes ", reserved);
  }
  if (length != size - file_header_size) {
    return failure(Error::invalid_argument, "the file is ",
                   length < size - file_header_size ? "too long" : "truncated",
                   ": the header announces ", length, " payload bytes, ", size - file_header_size,
                   " follow");
  }
  const unsigned char* payload = bytes + file_header_size;
  if (fnv1a(payload, size - file_header_size) != hash) {
    return failure(Error::invalid_argument,
                   "the file is corrupted: its payload does not match the hash in its header");
  }
  return std::pair<ByteReader, std::uint32_t>(ByteReader(payload, size - file_header_size),
                                              static_cast<std::uint32_t>(version));
}

// A map set's provenance and recipe, then its points, states and values.
template <class Scalar, class Index>
void write_map_set(ByteWriter& w, const MapSet<Scalar, Index>& set) {
  const MapRecipe& r = set.recipe;
  w.u64(set.mesh_id);
  w.u8(static_cast<std::uint8_t>(r.kind));
  w.u64(r.layout.bins);
  w.u64(r.layout.sides);
  w.u64(r.layout.across);
  w.u8(static_cast<std::uint8_t>(r.layout.region));
  w.f64(r.layout.theta);
  w.f64(r.layout.tau);
  w.f64(r.geodesic.scale);
  w.f64(r.geodesic.radius_reference);
  w.u8(static_cast<std::uint8_t>(r.graph));
  w.u64(r.strip_depth);
  w.u8(r.face_property ? 1 : 0);
  w.u64(set.points.size());
  for (Index p : set.points) w.u64(static_cast<std::uint64_t>(p));
  for (MapState s : set.states) w.u8(static_cast<std::uint8_t>(s));
  for (Scalar v : set.values) w.scalar(v);
}

// A recipe as written, checked: one the library makes (check_map_options), known enums, a
// strip depth only on the strips graph, a positive scale and a radius reference >= 0.
inline MapRecipe read_recipe(ByteReader& r) {
  MapRecipe recipe;
  const std::uint64_t kind = r.u(1, "the maps' kind");
  recipe.layout.bins = static_cast<std::size_t>(r.u(8, "the bins"));
  recipe.layout.sides = static_cast<std::size_t>(r.u(8, "the sides"));
  recipe.layout.across = static_cast<std::size_t>(r.u(8, "the across bins"));
  const std::uint64_t region = r.u(1, "the region");
  recipe.layout.theta = r.f64("theta");
  recipe.layout.tau = r.f64("tau");
  recipe.geodesic.scale = r.f64("the geodesic scale");
  recipe.geodesic.radius_reference = r.f64("the radius reference");
  const std::uint64_t graph = r.u(1, "the graph");
  recipe.strip_depth = static_cast<std::size_t>(r.u(8, "the strip depth"));
  const std::uint64_t property = r.u(1, "the property flag");
  if (!r.ok()) return recipe;
  const bool strips = graph == static_cast<std::uint64_t>(Graph::strips);
  const bool depth_ok =
      strips ? recipe.strip_depth >= 2 && recipe.strip_depth <= 8 : recipe.strip_depth == 0;
  if (kind > 1 || region > 1 || graph > 2 || !depth_ok || property > 1) {
    r.fail(failure(Error::invalid_argument, "the maps' recipe is invalid: kind ", kind, ", region ",
                   region, ", graph ", graph, ", strip depth ", recipe.strip_depth,
                   ", property flag ", property));
    return recipe;
  }
  recipe.kind = static_cast<MapKind>(kind);
  recipe.layout.region = static_cast<Region>(region);
  recipe.graph = static_cast<Graph>(graph);
  recipe.face_property = property == 1;
  Status status = check_map_options(recipe.layout);
  if (status) status = check_positive("the geodesic scale", recipe.geodesic.scale);
  if (status) status = check_non_negative("the radius reference", recipe.geodesic.radius_reference);
  if (status && recipe.kind == MapKind::single_point && recipe.layout.size() != recipe.layout.bins)
    status = failure(Error::invalid_argument, "single-point maps have 1 side and 1 across bin");
  if (!status)
    r.fail(failure(Error::invalid_argument, "the maps' recipe is invalid: ", status.message()));
  recipe.geodesic.bins = recipe.layout.bins;
  return recipe;
}

// A map set as written, checked value by value: a recipe the library can make, points the
// Index type holds, known states, finite non-negative values, zero for undefined maps.
template <class Scalar, class Index>
MapSet<Scalar, Index> read_map_set(ByteReader& r) {
  MapSet<Scalar, Index> set;
  set.mesh_id = r.u(8, "the mesh id");
  set.recipe = read_recipe(r);
  const std::size_t n = r.count(8, "the point count");
  if (!r.ok()) return set;
  set.points.resize(n);
  for (std::size_t i = 0; i < n && r.ok(); ++i) {
    const std::uint64_t p = r.u(8, "a point");
    if (r.ok() && p >= static_cast<std::uint64_t>(std::numeric_limits<Index>::max())) {
      r.fail(failure(Error::too_large, "point ", i, " is vertex ", p,
                     ", which the index type cannot hold"));
    }
    set.points[i] = static_cast<Index>(p);
  }
  const std::size_t size = set.values_per_map();
  const std::size_t count = set.pairwise() ? (n < 2 ? 0 : n * (n - 1)) : n;
  if (!r.ok() || !r.take(count, "the map states") || !r.take(count * size, "the map values"))
    return set;
  set.states.resize(count);
  for (std::size_t k = 0; k < count && r.ok(); ++k) {
    const std::uint64_t s = r.u(1, "a map state");
    if (s > static_cast<std::uint64_t>(MapState::empty_region)) {
      r.fail(failure(Error::invalid_argument, "map ", k, " has state ", s,
                     ", which is none of the four"));
    }
    set.states[k] = static_cast<MapState>(s);
  }
  if (!r.ok() || !r.take(count * size * sizeof(Scalar), "the map values")) return set;
  set.values.resize(count * size);
  for (std::size_t i = 0; i < set.values.size() && r.ok(); ++i) {
    const Scalar v = r.scalar<Scalar>("a map value");
    const bool defined = set.states[i / size] == MapState::defined;
    if (!std::isfinite(v) || v < 0 || (!defined && v != 0)) {
      r.fail(failure(Error::invalid_argument, "value ", i % size, " of map ", i / size, " is ", v,
                     defined ? ": values are finite and >= 0" : ": an undefined map is all zero"));
    }
    set.values[i] = v;
  }
  return set;
}

}  // namespace detail

template <class Scalar, class Index>
Result<std::vector<unsigned char>> save_signature(const MapSet<Scalar, Index>& signature,
                                                  const std::string& name) {
  Status status = detail::check_map_set(signature, "the signature");
  if (!status) return status;
  detail::ByteWriter w;
  detail::write_map_set(w, signature);
  w.text(name);
  return detail::envelope<Scalar, Index>(detail::signature_magic, w.bytes);
}

template <class Scalar, class Index>
Result<MapSet<Scalar, Index>> load_signature(const unsigned char* bytes, std::size_t size,
                                             std::string* name) {
  auto opened = detail::open_envelope<Scalar>(bytes, size, detail::signature_magic,
                                              detail::collection_magic, "signature");
  if (!opened) return opened.status();
  detail::ByteReader& r = opened->first;
  MapSet<Scalar, Index> set = detail::read_map_set<Scalar, Index>(r);
  std::string named = opened->second >= 3 ? r.text("the shape's name") : std::string();
  if (r.ok() && r.remaining() > 0) {
    r.fail(detail::failure(Error::invalid_argument, "the file is corrupted: ", r.remaining(),
                           " bytes follow the ", opened->second >= 3 ? "name" : "map set"));
  }
  if (!r.ok()) return r.status();
  if (name) *name = std::move(named);
  return set;
}

template <class Scalar, class Index>
Result<std::vector<unsigned char>> save_collection(const Collection<Scalar, Index>& collection) {
  Status status = detail::check_collection(collection.recipe_, collection.ranking_);
  if (!status) return status;
  detail::ByteWriter w;
  const SignatureRecipe& recipe = collection.recipe_;
  w.u64(recipe.points);
  w.u64(recipe.maps.bins);
  w.u64(recipe.maps.sides);
  w.u64(recipe.maps.across);
  w.u8(static_cast<std::uint8_t>(recipe.maps.region));
  w.f64(recipe.maps.theta);
  w.f64(recipe.maps.tau);
  w.u8(static_cast<std::uint8_t>(recipe.graph));
  w.u64(recipe.strip_depth);
  w.u64(recipe.query_points);
  w.u8(static_cast<std::uint8_t>(collection.ranking_.ranking));
  w.u64(collection.ranking_.neighbours);
  w.u64(collection.ranking_.shortlist);
  w.u64(collection.size());
  for (std::size_t i = 0; i < collection.size(); ++i) {
    w.text(collection.names_[i]);
    detail::write_map_set(w, collection.signatures_[i]);
    w.u64(collection.nearest_[i].size());
    for (Scalar d : collection.nearest_[i]) w.scalar(d);
  }
  return detail::envelope<Scalar, Index>(detail::collection_magic, w.bytes);
}

template <class Scalar, class Index>
Result<Collection<Scalar, Index>> load_collection(const unsigned char* bytes, std::size_t size) {
  auto opened = detail::open_envelope<Scalar>(bytes, size, detail::collection_magic,
                                              detail::signature_magic, "collection");
  if (!opened) return opened.status();
  detail::ByteReader& r = opened->first;
  SignatureRecipe recipe;
  RankingOptions ranking;
  recipe.points = static_cast<std::size_t>(r.u(8, "the recipe's points"));
  recipe.maps.bins = static_cast<std::size_t>(r.u(8, "the recipe's bins"));
  recipe.maps.sides = static_cast<std::size_t>(r.u(8, "the recipe's sides"));
  recipe.maps.across = static_cast<std::size_t>(r.u(8, "the recipe's across bins"));
  const std::uint64_t region = r.u(1, "the recipe's region");
  recipe.maps.theta = r.f64("the recipe's theta");
  recipe.maps.tau = r.f64("the recipe's tau");
  const std::uint64_t graph = r.u(1, "the recipe's graph");
  recipe.strip_depth = static_cast<std::size_t>(r.u(8, "the recipe's strip depth"));
  if (opened->second >= 3)
    recipe.query_points = static_cast<std::size_t>(r.u(8, "the recipe's query points"));
  const std::uint64_t method = r.u(1, "the ranking");
  ranking.neighbours = static_cast<std::size_t>(r.u(8, "the ranking's neighbours"));
  ranking.shortlist = static_cast<std::size_t>(r.u(8, "the ranking's shortlist"));
  if (!r.ok()) return r.status();
  recipe.maps.region = static_cast<Region>(region);
  recipe.graph = static_cast<Graph>(graph);
  ranking.ranking = static_cast<Ranking>(method);
  Status status = region > 1 || graph > 2 || method > 3
                      ? detail::failure(Error::invalid_argument,
                                        "the collection's recipe or ranking is invalid: region ",
                                        region, ", graph ", graph, ", strip depth ",
                                        recipe.strip_depth, ", ranking ", method)
                      : detail::check_collection(recipe, ranking);
  if (!status) return status;
  Collection<Scalar, Index> collection(recipe, ranking);
  const std::size_t count = r.count(1, "the shape count");
  for (std::size_t i = 0; i < count && r.ok(); ++i) {
    std::string name = r.text("a shape's name");
    MapSet<Scalar, Index> signature = detail::read_map_set<Scalar, Index>(r);
    std::vector<Scalar> nearest(r.count(sizeof(Scalar), "a shape's neighbour count"));
    for (Scalar& d : nearest) d = r.scalar<Scalar>("a neighbour distance");
    if (!r.ok()) break;
    const bool sorted = std::is_sorted(nearest.begin(), nearest.end());
    const bool valid = std::all_of(nearest.begin(), nearest.end(),
                                   [](Scalar d) { return std::isfinite(d) && d >= 0; });
    if (nearest.size() > ranking.neighbours || !sorted || !valid) {
      return detail::failure(Error::invalid_argument, "shape ", i, " ('", name,
                             "') has an invalid list of ", nearest.size(),
                             " neighbour distances (at most ", ranking.neighbours,
                             ", ascending, finite, >= 0)");
    }
    status =
        detail::check_member(recipe, signature, "shape " + std::to_string(i) + " ('" + name + "')");
    if (!status) return status;
    collection.summaries_.push_back(detail::signature_summary(signature));
    detail::append_summary_vector(signature, collection.vectors_);
    collection.signatures_.push_back(std::move(signature));
    collection.names_.push_back(std::move(name));
    collection.nearest_.push_back(std::move(nearest));
  }
  if (r.ok() && r.remaining() > 0) {
    r.fail(detail::failure(Error::invalid_argument, "the file is corrupted: ", r.remaining(),
                           " bytes follow the last shape"));
  }
  if (!r.ok()) return r.status();
  return collection;
}

// ---------------------------------------------------------------------------- dense -------

namespace detail {

// The distance fields of a set of landmark vertices, vertex by vertex: row v holds v's
// distances to every landmark, so the search reads one vertex's row at a time. Stored as
// float, whatever the scalar: the map compares them in L1, where float's 24 bits are ample,
// at half the memory of double (fields of 100 landmarks on 10^6 vertices take 400 MB).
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

// Columns first, first + 1, ... of `out` from one Dijkstra per source, on batch.threads;
// welded-away vertices then take their canonical's whole row.
template <class Scalar, class Index>
Status fill_fields(const Mesh<Scalar, Index>& mesh, const std::vector<Id>& sources,
                   std::size_t first, const BatchOptions& batch, LandmarkFields& out) {
  const std::size_t l = out.landmarks;
  std::vector<GeodesicSolver<Scalar, Index>> solvers(worker_count(batch, sources.size()),
                                                     GeodesicSolver<Scalar, Index>(mesh));
  Status status = parallel_for(sources.size(), batch, [&](unsigned w, std::size_t i) {
    GeodesicSolver<Scalar, Index>& solver = solvers[w];
    solver.run_ids(&sources[i], 1, infinity<Scalar>());
    for (const Id v : solver.settled())
      out.values[v * l + first + i] = static_cast<float>(solver.distance_id(v));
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
// only the new ones' computed (with no `marks`, the landmarks (a, b) alone).
template <class Scalar, class Index>
Result<Landmarks> add_landmarks(const Mesh<Scalar, Index>& mesh_a,
                                const Mesh<Scalar, Index>& mesh_b, const Landmarks& marks,
                                const std::vector<Id>& a, const std::vector<Id>& b,
                                const BatchOptions& batch) {
  Landmarks out;
  out.a = marks.a;
  out.a.insert(out.a.end(), a.begin(), a.end());
  out.b = marks.b;
  out.b.insert(out.b.end(), b.begin(), b.end());
  for (auto [mesh, sources, old, to] : {std::make_tuple(&mesh_a, &a, &marks.on_a, &out.on_a),
                                        std::make_tuple(&mesh_b, &b, &marks.on_b, &out.on_b)}) {
    auto made = empty_fields(mesh->vertex_count(), old->landmarks + sources->size());
    if (!made) return made.status();
    *to = std::move(*made);
    for (std::size_t v = 0; old->landmarks > 0 && v < mesh->vertex_count(); ++v)
      std::copy(old->row(v), old->row(v) + old->landmarks, to->values.data() + v * to->landmarks);
    if (Status status = fill_fields(*mesh, *sources, old->landmarks, batch, *to); !status)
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
  std::vector<char> agree(n * n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const double da = s * marks.distance_a(i, j), db = marks.distance_b(i, j);
      agree[i * n + j] = i != j && std::isfinite(da) && std::isfinite(db) &&
                         std::abs(da - db) <= options.tolerance * std::max(da, db);
    }
  }
  std::vector<char> kept(n, 1);
  for (std::size_t left = n; left > 1; --left) {
    std::size_t worst = n;
    double worst_share = 2;
    for (std::size_t i = 0; i < n; ++i) {
      if (!kept[i]) continue;
      std::size_t count = 0;
      for (std::size_t j = 0; j < n; ++j)
        count += static_cast<std::size_t>(kept[j] && agree[i * n + j]);
      const double share = static_cast<double>(count) / static_cast<double>(left - 1);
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
  const Vec3 from = point_of(mesh, x), to = point_of(mesh, at);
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
  const double probe_a = 0.05 * std::sqrt(static_cast<double>(mesh_a.total_area())),
               probe_b = 0.05 * std::sqrt(static_cast<double>(mesh_b.total_area()));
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
  // Per vertex, its surface point on B (locate_on_faces): a face (no_id: unmatched) and the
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

// Every vertex of A, by Search::exact (each against all of B, in blocks over batch.threads) or
// Search::local (walks, outward from the landmarks; the cells of the landmarks in parallel).
template <class Scalar, class Index>
Result<VertexMap> map_vertices(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                               const Landmarks& marks, double scale, const DenseOptions& options) {
  const std::size_t na = mesh_a.vertex_count(), nb = mesh_b.vertex_count();
  VertexMap out;
  out.image.assign(na, no_id);
  out.residual.assign(na, infinity<double>());
  out.face.assign(na, no_id);
  out.weights.assign(na, {1, 0, 0});
  // Place one vertex, and a matched one also on a face of B; `seeds` are vertices of B to walk
  // from (local search): the images of placed neighbours, if any, then the cell landmark's. A
  // vertex of B that a landmark does not reach (another component) costs +inf.
  auto place = [&](std::size_t v, const Id* seeds, std::size_t seed_count,
                   std::vector<std::size_t>& columns, std::vector<double>& x,
                   std::vector<double>& y) {
    double mass = 0;
    if (!describe_vertex(marks.on_a, v, options.nearest, scale, columns, x, mass)) return;
    auto cost = [&](std::size_t w) { return landmark_cost(marks.on_b, w, columns, x); };
    double best = infinity<double>();
    Id at = no_id;
    if (options.search == Search::exact) {
      for (std::size_t w = 0; w < nb; ++w) {
        const double c = cost(w);
        if (c < best) best = c, at = static_cast<Id>(w);
      }
    } else {
      // The first walk starts from the cheapest of the placed neighbours' images (from the
      // landmark's when none is placed), a second from the landmark's only when the first
      // leaves the vertex unsure of its place.
      const Id landmark = seeds[seed_count - 1];
      Id first = seeds[0];
      double first_cost = cost(first);
      for (std::size_t s = 1; s + 1 < seed_count; ++s) {
        const double c = cost(seeds[s]);
        if (c < first_cost) first_cost = c, first = seeds[s];
      }
      for (const Id seed : {first, landmark}) {
        double c = 0;
        const Id found = descend(mesh_b, seed, cost, c);
        if (c < best) best = c, at = found;
        if (first == landmark || best / mass <= 0.5 * options.unmatched) break;
      }
    }
    out.image[v] = at;
    out.residual[v] = at == no_id ? infinity<double>() : best / mass;
    if (out.residual[v] <= options.unmatched)
      locate_on_faces(mesh_b, marks, columns, x, at, y, out.face[v], out.weights[v]);
  };
  Status status;
  if (options.search == Search::exact) {
    status = parallel_for((na + 255) / 256, options.batch, [&](unsigned, std::size_t block) {
      std::vector<std::size_t> columns;
      std::vector<double> x, y;
      for (std::size_t v = 256 * block; v < std::min(na, 256 * block + 256); ++v)
        place(v, nullptr, 0, columns, x, y);
    });
  } else {
    // One search from every landmark of A: each vertex's parent in it is nearer to the
    // landmarks, and is placed first; its cell is its root's landmark.
    GeodesicSolver<Scalar, Index> solver(mesh_a);
    solver.run_ids(marks.a.data(), marks.size(), infinity<Scalar>());
    std::vector<std::size_t> cell(na, npos);
    std::vector<std::vector<Id>> cells(marks.size());
    for (std::size_t i = 0; i < marks.size(); ++i) {
      if (cell[marks.a[i]] == npos) cell[marks.a[i]] = i;
    }
    for (const Id v : solver.settled()) {
      const Id parent = solver.predecessor_id(v);
      if (parent != no_id) cell[v] = cell[parent];
      cells[cell[v]].push_back(v);
    }
    status = parallel_for(marks.size(), options.batch, [&](unsigned, std::size_t i) {
      std::vector<std::size_t> columns;
      std::vector<double> x, y;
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
        place(v, seeds.data(), seeds.size(), columns, x, y);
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
// Faces with an unmatched corner count in neither, nor do faces whose image is degenerate
// (smaller than a tenth of the face's area times the scale squared).
struct Turned {
  double share = 0;
  std::vector<double> cell_share, cell_area;
};

template <class Scalar, class Index>
Vec3 surface_point(const Mesh<Scalar, Index>& mesh_b, const VertexMap& map, Id v) {
  Vec3 p{0, 0, 0};
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec3 corner = point_of(mesh_b, mesh_b.corner(map.face[v], static_cast<int>(k)));
    for (std::size_t axis = 0; axis < 3; ++axis) p[axis] += map.weights[v][k] * corner[axis];
  }
  return p;
}

template <class Scalar, class Index>
Turned turned_over(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                   const Landmarks& marks, const VertexMap& map, double scale) {
  Turned out;
  out.cell_share.assign(marks.size(), 0);
  out.cell_area.assign(marks.size(), 0);
  double turned = 0, total = 0;
  for (std::size_t f = 0; f < mesh_a.face_count(); ++f) {
    const Id c[3] = {mesh_a.corner(f, 0), mesh_a.corner(f, 1), mesh_a.corner(f, 2)};
    if (map.face[c[0]] == no_id || map.face[c[1]] == no_id || map.face[c[2]] == no_id) continue;
    Vec3 p[3], normal{0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      p[k] = surface_point(mesh_b, map, c[k]);
      const auto n = mesh_b.vertex_normal(static_cast<Index>(map.image[c[k]]));
      for (std::size_t axis = 0; axis < 3; ++axis) normal[axis] += double(n[axis]);
    }
    const Vec3 e = cross({p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]},
                         {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]});
    const double area = static_cast<double>(mesh_a.face_area(f));
    if (0.5 * std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) < 0.1 * scale * scale * area)
      continue;
    const double det = e[0] * normal[0] + e[1] * normal[1] + e[2] * normal[2];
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
                             Turned& turned) {
  auto map = map_vertices(mesh_a, mesh_b, marks, scale, options);
  if (!map) return map.status();
  turned = turned_over(mesh_a, mesh_b, marks, *map, scale);
  return map;
}

// The map of `marks` (all kept already), with its orientation test: without `mirror`, the
// landmarks whose cells turn over are dropped and the map made once more.
template <class Scalar, class Index>
Result<VertexMap> oriented_map(const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
                               Landmarks& marks, double scale, const DenseOptions& options,
                               Turned& turned) {
  auto map = placed_map(mesh_a, mesh_b, marks, scale, options, turned);
  if (!map || options.mirror) return map;
  std::vector<std::size_t> upright;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    if (!(turned.cell_share[i] > 0.5)) upright.push_back(i);
  }
  if (upright.size() == marks.size() || upright.size() < 3) return map;
  marks = select_landmarks(std::move(marks), upright);
  return placed_map(mesh_a, mesh_b, marks, scale, options, turned);
}

}  // namespace detail

template <class Scalar, class Index>
Result<DenseCorrespondence<Scalar, Index>> dense_correspondence(
    const Mesh<Scalar, Index>& mesh_a, const Mesh<Scalar, Index>& mesh_b,
    const std::vector<Match<Scalar, Index>>& matches, const DenseOptions& options) {
  Status status = detail::check_dense_options(options);
  std::vector<Id> on_a, on_b;
  if (status) status = detail::offered_landmarks(mesh_a, mesh_b, matches, options.top, on_a, on_b);
  if (!status) return status;
  const std::size_t offered = on_a.size();
  auto all = detail::add_landmarks(mesh_a, mesh_b, detail::Landmarks{}, on_a, on_b, options.batch);
  if (!all) return all.status();
  double scale = 1;
  bool enough = false;
  const std::vector<std::size_t> kept =
      detail::kept_landmarks(mesh_a, mesh_b, *all, options, scale, enough);
  detail::Landmarks marks = detail::select_landmarks(std::move(*all), kept);
  detail::Turned turned;
  auto map = detail::oriented_map(mesh_a, mesh_b, marks, scale, options, turned);
  if (!map) return map.status();
  // Refinement: round r adds the next refine_points farthest points of A (the samples of a
  // farthest-point sampling come in rounds of refine_points) whose images are confident.
  std::vector<Index> samples;
  const std::size_t count = std::min(options.refine_points * options.rounds, mesh_a.vertex_count());
  Id seed = 0;
  if (count > 0 && detail::first_sample(mesh_a, -1, seed)) {
    auto found = detail::farthest_points(mesh_a, seed, count, {});
    if (found) samples = std::move(*found);  // fewer distinct vertices: no refinement
  }
  std::size_t rounds = 0;
  // A round is judged against the first landmarks (the matches'), not its own: more landmarks
  // nearer to each vertex change what its own residual measures. They are set aside only once
  // a round replaces them, and the kept map's residual is carried from round to round.
  detail::Landmarks first;
  bool replaced = false;
  double residual = detail::infinity<double>();
  for (std::size_t round = 0; round < options.rounds; ++round) {
    const std::size_t begin = round * options.refine_points;
    const std::size_t end = std::min(samples.size(), begin + options.refine_points);
    std::vector<Id> add_a, add_b;
    for (std::size_t k = begin; k < end; ++k) {
      const Id v = static_cast<Id>(samples[k]);
      if (map->image[v] == no_id || !(map->residual[v] <= 0.5 * options.unmatched)) continue;
      if (std::find(marks.a.begin(), marks.a.end(), v) != marks.a.end()) continue;
      add_a.push_back(v);
      add_b.push_back(map->image[v]);
    }
    if (add_a.empty()) break;
    if (round == 0) residual = detail::residual_against(marks, *map, scale, options);
    auto grown = detail::add_landmarks(mesh_a, mesh_b, marks, add_a, add_b, options.batch);
    if (!grown) return grown.status();
    double next_scale = 1;
    bool next_enough = false;
    const std::vector<std::size_t> next_kept =
        detail::kept_landmarks(mesh_a, mesh_b, *grown, options, next_scale, next_enough);
    detail::Landmarks next_marks = detail::select_landmarks(std::move(*grown), next_kept);
    detail::Turned next_turned;
    auto next = detail::oriented_map(mesh_a, mesh_b, next_marks, next_scale, options, next_turned);
    if (!next) return next.status();
    const double next_residual =
        detail::residual_against(replaced ? first : marks, *next, next_scale, options);
    if (!(next_residual < residual)) break;  // no better: keep the previous map
    if (!replaced) first = std::move(marks), replaced = true;
    residual = next_residual;
    map = std::move(next);
    marks = std::move(next_marks);
    turned = std::move(next_turned);
    scale = next_scale;
    rounds = round + 1;
  }
  DenseCorrespondence<Scalar, Index> out;
  const std::size_t na = mesh_a.vertex_count();
  out.image.assign(na, DenseCorrespondence<Scalar, Index>::unmatched);
  out.confidence.assign(na, Scalar(0));
  out.face.assign(options.surface_points ? na : 0, DenseCorrespondence<Scalar, Index>::no_face);
  out.barycentric.assign(options.surface_points ? na : 0, {0, 0, 0});
  for (std::size_t v = 0; v < na; ++v) {
    const double share = 1 - map->residual[v] / options.unmatched;
    if (map->image[v] == no_id || !(share >= 0)) continue;
    out.image[v] = static_cast<Index>(map->image[v]);
    out.confidence[v] = static_cast<Scalar>(share);
    if (options.surface_points && map->face[v] != no_id) {
      out.face[v] = map->face[v];
      for (std::size_t k = 0; k < 3; ++k)
        out.barycentric[v][k] = static_cast<Scalar>(map->weights[v][k]);
    }
  }
  for (std::size_t i = 0; i < marks.size(); ++i)
    out.landmarks.push_back({static_cast<Index>(marks.a[i]), static_cast<Index>(marks.b[i])});
  out.scale = static_cast<Scalar>(scale);
  out.rounds = rounds;
  out.offered = offered;
  out.agreed = enough ? kept.size() : 0;
  out.turned_over = static_cast<Scalar>(turned.share);
  out.low_confidence = !enough || (!options.mirror && turned.share > 0.5);
  return out;
}

template <class Scalar, class Index>
Result<std::vector<Match<Scalar, Index>>> lift_matches(
    const std::vector<Match<Scalar, Index>>& matches, const std::vector<Index>& full_vertex_a,
    const Mesh<Scalar, Index>& full_a, const std::vector<Index>& full_vertex_b,
    const Mesh<Scalar, Index>& full_b) {
  std::vector<Match<Scalar, Index>> out = matches;
  for (std::size_t k = 0; k < out.size(); ++k) {
    for (int side = 0; side < 2; ++side) {
      const std::vector<Index>& full_vertex = side == 0 ? full_vertex_a : full_vertex_b;
      const Mesh<Scalar, Index>& full = side == 0 ? full_a : full_b;
      Index& vertex = side == 0 ? out[k].a : out[k].b;
      const char* name = side == 0 ? "A" : "B";
      if (static_cast<std::size_t>(vertex) >= full_vertex.size()) {
        return detail::failure(Error::index_out_of_range, "match ", k, ": proxy vertex ", vertex,
                               " of ", name, " has no full vertex: full_vertex_",
                               side == 0 ? "a" : "b", " has ", full_vertex.size(), " entries");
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

}  // namespace v0_2
}  // namespace bilateral_map

#undef BILATERAL_MAP_EXCEPTIONS

#endif  // BILATERAL_MAP_HPP_INCLUDED
