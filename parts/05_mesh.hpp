// ============================================================================================
// 5. Mesh: validation, repair, half-edge graph
// ============================================================================================
// parts/05_mesh.hpp; the definitions: parts/05_mesh_impl.hpp
//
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
// area^1.5) stays as given. Only oriented maps (MapOptions::sides = 2) depend on it:
// every distance and area is the same either way.
enum class Orientation : std::uint8_t {
  outward,     // default: components face outward, so oriented maps of two shapes compare
  consistent,  // each component as its first face in the input says
};

// What to do when no orientation agrees across every edge (a Moebius strip, a scan whose
// repair left a twisted band). Distances, areas and the paper's maps need no orientation.
enum class NonOrientablePolicy : std::uint8_t {
  reject,  // default: an error naming two faces that disagree and their edge
  seam,    // orient along a breadth-first spanning tree of faces; an edge whose two faces
           // still disagree becomes a seam: it stays in the graph (distances cross it), but
           // its half-edges get no twin, and oriented maps (sides = 2) are refused on the mesh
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
  // Bridge holes, for distances only (issue 34): a boundary loop whose perimeter is below
  // bridge_holes times the square root of the mesh's area, and that lies across the surface
  // (its rim's normals, on average, within 60 degrees of the loop's own axis, its vector
  // area), gets straight arcs between its vertices, so a path crosses the hole as it would
  // the missing surface instead of running around it. A cut-off limb or body, whose rim runs
  // around a tube (normals across the axis), keeps its boundary. 0: no bridges, the paper.
  double bridge_holes = 0.0;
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
  std::size_t holes_bridged = 0;              // boundary loops bridged (bridge_holes)
  std::size_t bridge_arcs = 0;                // the arcs across them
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
  // A Mesh default-constructed or moved from has no vertices and no faces (and id 0): every
  // function that takes a mesh refuses it.
  std::size_t vertex_count() const noexcept { return position_.size() / 3; }
  std::size_t face_count() const noexcept { return face_source_.size(); }
  std::size_t edge_count() const noexcept { return edge_length_.size(); }
  std::size_t half_edge_count() const noexcept { return half_edge_origin_.size(); }
  std::size_t component_count() const noexcept { return report_.components; }
  const BuildReport& report() const noexcept { return report_; }

  // The mesh's identity: a hash of its positions, its faces as oriented and its graph. Fields,
  // map sets and signatures record the id of the mesh they were made on, and every function
  // that takes them with a mesh refuses another mesh's (a re-posed copy has another id).
  std::uint64_t id() const noexcept { return face_source_.empty() ? 0 : id_; }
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
  // Whether the build turned the face over to agree with its neighbours (or its component
  // outward): its corners are then the caller's corners 0, 2, 1 (canonical vertices).
  bool face_turned(std::size_t face) const {
    BILATERAL_MAP_ASSERT(face < face_count());
    return face_turned_[face] != 0;
  }
  Scalar face_area(std::size_t face) const {
    BILATERAL_MAP_ASSERT(face < face_count());
    return face_area_[face];
  }
  const std::vector<Scalar>& face_areas() const noexcept { return face_area_; }
  // The mean of the face's three corners.
  std::array<Scalar, 3> face_centroid(std::size_t face) const {
    BILATERAL_MAP_ASSERT(face < face_count());
    return from_frame(face_centroid_.data() + 3 * face);
  }
  // The mesh's frame, in which its geometry is computed and kept: a caller position x is
  // (x - origin()) / unit() there, unit() the power of two at or above the mesh's extent and
  // origin() a multiple of it near the mesh's centre (0 on an axis where the mesh lies within
  // its own size of 0). So nothing overflows or underflows at any scale the scalar holds (a
  // mesh 1e-100 or 1e40 across matches as at 1), and a mesh far from the origin keeps its
  // precision (a float mesh 3 units across at 1e4 keeps the sides of its oriented maps). A
  // power of two scales exactly: at ordinary scales the frame changes no bit.
  double unit() const noexcept { return unit_; }
  const std::array<double, 3>& origin() const noexcept { return origin_; }
  std::array<Scalar, 3> frame_position(Index vertex) const;
  std::array<Scalar, 3> frame_centroid(std::size_t face) const {
    BILATERAL_MAP_ASSERT(face < face_count());
    return {face_centroid_[3 * face], face_centroid_[3 * face + 1], face_centroid_[3 * face + 2]};
  }
  // The sum over the faces (a, b, c) around the vertex of (x_b - x_a) x (x_c - x_a) in the
  // frame: twice the area-weighted normal over unit()^2, facing the way the faces are
  // oriented (zero in no face).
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

  std::array<Scalar, 3> from_frame(const Scalar* at) const {
    std::array<Scalar, 3> out;
    for (std::size_t k = 0; k < 3; ++k)
      out[k] = static_cast<Scalar>(origin_[k] + static_cast<double>(at[k]) * unit_);
    return out;
  }

  std::vector<Scalar> position_;  // 3 per caller vertex, in the frame
  std::vector<Id> canonical_;     // per caller vertex; empty when nothing was welded
  std::vector<std::pair<Id, Id>> welded_;
  std::vector<std::size_t> face_source_;   // caller's face index of each kept face
  std::vector<std::uint8_t> face_turned_;  // per face: corners 1 and 2 swapped by the build
  std::vector<Id> half_edge_origin_;
  std::vector<Id> half_edge_twin_;
  std::vector<Id> half_edge_edge_;
  std::vector<Scalar> edge_length_;
  std::vector<Scalar> face_area_;
  std::vector<Scalar>
      face_centroid_;  // 3 per face, in the frame: the sides of oriented maps read it in face order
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
  double unit_ = 1;
  std::array<double, 3> origin_ = {0, 0, 0};
  Scalar longest_edge_ = 0;
  BuildReport report_;
};
