// ============================================================================================
// 4. Vertex and index adaptation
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

// A parameter type that takes no part in template argument deduction (C++20's
// std::type_identity_t), so that a nullptr for an optional pointer needs no cast.
template <class T>
struct identity {
  using type = T;
};
template <class T>
using non_deduced = typename identity<T>::type;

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
inline constexpr Id no_id = std::numeric_limits<Id>::max();
// "None" has one name per type: no_id for the mesh's own ids (faces, half-edges, internal
// vertices), npos for a position in a list (a feature, a map, a shape), and no_vertex<Index>
// for a caller's vertex. The build refuses a mesh whose vertex count reaches no_vertex, so it
// never names a vertex.
inline constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
template <class Index>
inline constexpr Index no_vertex = std::numeric_limits<Index>::max();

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
