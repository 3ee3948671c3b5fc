// ============================================================================================
// 6. Geodesics: indexed binary heap and Dijkstra
// ============================================================================================
// parts/06_geodesics.hpp; the definitions: parts/06_geodesics_impl.hpp
//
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
