// instances.hpp - the library's templates for the types this repository's tests and tools
// use most (Scalar double and float, Index std::uint32_t), declared `extern template` here and
// instantiated once, in instances_double.cpp and instances_float.cpp (the target
// bilateral_map_support, support/CMakeLists.txt), so that each test and tool does not compile
// them again. A build-speed device of this repository; a user of the header needs none of it.
// Every signature must match the header's declaration exactly: a mismatch is a compile error
// in the instance units, never a silent copy.

#ifndef BILATERAL_MAP_SUPPORT_INSTANCES_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_INSTANCES_HPP_INCLUDED

#include <bilateral_map/bilateral_map.hpp>

#include <cstdint>
#include <vector>

// EXTERN is `extern` (a declaration) or empty (the definitions, in instances_double.cpp and
// instances_float.cpp).
#define BILATERAL_MAP_INSTANCES(EXTERN, S, I)                                                      \
  EXTERN template class Mesh<S, I>;                                                                \
  EXTERN template Result<Mesh<S, I>> Mesh<S, I>::build_strided<double>(                            \
      const double*, std::size_t, std::size_t, const I*, std::size_t, const BuildOptions&);        \
  EXTERN template class GeodesicSolver<S, I>;                                                      \
  EXTERN template struct GeodesicFields<S, I>;                                                     \
  EXTERN template Result<std::vector<S>> geodesic_distances<S, I>(const Mesh<S, I>&,               \
                                                                  const std::vector<I>&, S);       \
  EXTERN template Result<std::vector<I>> shortest_path<S, I>(const Mesh<S, I>&, I, I);             \
  EXTERN template Result<std::vector<S>> face_values<S, I>(const Mesh<S, I>&,                      \
                                                           const std::vector<S>&);                 \
  EXTERN template Result<GeodesicFields<S, I>> farthest_point_fields<S, I>(                        \
      const Mesh<S, I>&, std::size_t, const SamplingOptions&);                                     \
  EXTERN template Result<GeodesicFields<S, I>> geodesic_fields<S, I>(                              \
      const Mesh<S, I>&, const std::vector<I>&, const BatchOptions&);                              \
  EXTERN template Result<std::vector<S>> face_property_from_faces<S, I>(const Mesh<S, I>&,         \
                                                                        const S*, std::size_t);    \
  EXTERN template Result<std::vector<S>> face_property_from_vertices<S, I>(const Mesh<S, I>&,      \
                                                                           const S*, std::size_t); \
  EXTERN template Result<Map<S>> pair_map<S, I>(const Mesh<S, I>&, I, I, const MapOptions&,        \
                                                const std::vector<S>*);                            \
  EXTERN template Result<RegionOfInterest<S, I>> pair_region<S, I>(const Mesh<S, I>&, I, I,        \
                                                                   const MapOptions&);             \
  EXTERN template Result<MapSet<S, I>> bilateral_maps<S, I>(                                       \
      const Mesh<S, I>&, const GeodesicFields<S, I>&, const MapOptions&, const BatchOptions&,      \
      const std::vector<S>*);                                                                      \
  EXTERN template Result<MapSet<S, I>> geodesic_maps<S, I>(                                        \
      const Mesh<S, I>&, const GeodesicFields<S, I>&, const GeodesicMapOptions&,                   \
      const std::vector<S>*);                                                                      \
  EXTERN template NearestMap<S>::NearestMap(const MapSet<S, I>&);                                  \
  EXTERN template Result<std::vector<Match<S, I>>> vote_correspondence<S, I>(                      \
      const MapSet<S, I>&, const MapSet<S, I>&, const BatchOptions&);                              \
  EXTERN template Result<std::vector<Match<S, I>>> nearest_correspondence<S, I>(                   \
      const MapSet<S, I>&, const MapSet<S, I>&);                                                   \
  EXTERN template Result<std::vector<Match<S, I>>> consistent_correspondence<S, I>(                \
      const MapSet<S, I>&, const GeodesicFields<S, I>&, const MapSet<S, I>&,                       \
      const GeodesicFields<S, I>&, const ConsistentOptions&);                                      \
  EXTERN template Result<MapSet<S, I>> retrieval_signature<S, I>(                                  \
      const Mesh<S, I>&, std::size_t, const MapOptions&, const BatchOptions&);                     \
  EXTERN template Result<S> set_distance<S, I>(const MapSet<S, I>&, const MapSet<S, I>&);          \
  EXTERN template Result<S> partial_distance<S, I>(const MapSet<S, I>&, const MapSet<S, I>&);      \
  EXTERN template Result<std::vector<Ranked<S>>> rank_collection<S, I>(                            \
      const MapSet<S, I>&, const std::vector<MapSet<S, I>>&, const RankingOptions&,                \
      const BatchOptions&);                                                                        \
  EXTERN template class Collection<S, I>;                                                          \
  EXTERN template Result<std::vector<unsigned char>> save_signature<S, I>(const MapSet<S, I>&,     \
                                                                          const std::string&);     \
  EXTERN template Result<MapSet<S, I>> load_signature<S, I>(const unsigned char*, std::size_t,     \
                                                            std::string*);                         \
  EXTERN template Result<std::vector<unsigned char>> save_collection<S, I>(                        \
      const Collection<S, I>&);                                                                    \
  EXTERN template Result<Collection<S, I>> load_collection<S, I>(const unsigned char*,             \
                                                                 std::size_t);                     \
  EXTERN template Result<DenseCorrespondence<S, I>> dense_correspondence<S, I>(                    \
      const Mesh<S, I>&, const Mesh<S, I>&, const std::vector<Match<S, I>>&, const DenseOptions&); \
  EXTERN template Result<std::vector<Match<S, I>>> lift_matches<S, I>(                             \
      const std::vector<Match<S, I>>&, const std::vector<I>&, const Mesh<S, I>&,                   \
      const std::vector<I>&, const Mesh<S, I>&);

#define BILATERAL_MAP_SCALAR_INSTANCES(EXTERN, S) \
  EXTERN template class NearestMap<S>;            \
  EXTERN template S neighbourhood_radius<S>(std::vector<S>, std::size_t);

#ifndef BILATERAL_MAP_DEFINE_INSTANCES
namespace bilateral_map {
BILATERAL_MAP_SCALAR_INSTANCES(extern, double)
BILATERAL_MAP_SCALAR_INSTANCES(extern, float)
BILATERAL_MAP_INSTANCES(extern, double, std::uint32_t)
BILATERAL_MAP_INSTANCES(extern, float, std::uint32_t)
}  // namespace bilateral_map
#endif

#endif  // BILATERAL_MAP_SUPPORT_INSTANCES_HPP_INCLUDED
