// --------------------------------------------------------------------------------------------
// 6. Geodesics, definitions
// --------------------------------------------------------------------------------------------
// parts/06_geodesics_impl.hpp; the declarations: parts/06_geodesics.hpp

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
  if (Status status = detail::check_mesh(*mesh_, "the solver's mesh"); !status) return status;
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
  if (Status status = detail::check_mesh(mesh, "the mesh"); !status) return status;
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
  Status status = detail::check_mesh(mesh, "the mesh");
  if (status) status = detail::checked_vertex(mesh, target, "target", t);
  if (!status) return status;
  GeodesicSolver<Scalar, Index> solver(mesh);
  status = solver.run(source);
  if (!status) return status;
  return solver.path_to(target);
}

template <class Scalar, class Index>
Result<std::vector<Scalar>> face_values(const Mesh<Scalar, Index>& mesh,
                                        const std::vector<Scalar>& vertex_values) {
  if (Status status = detail::check_mesh(mesh, "the mesh"); !status) return status;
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
