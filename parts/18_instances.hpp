// ============================================================================================
// 18. Compiled once: explicit instances (stb's IMPLEMENTATION, for templates)
// ============================================================================================
// parts/18_instances.hpp; the definitions: parts/18_instances_impl.hpp
//
// Every function here is a template, compiled in each translation unit that uses it: 10 s
// and more per unit for the whole pipeline at -O2. To compile them once instead, define
// BILATERAL_MAP_EXTERN_TEMPLATES before every inclusion (or for the whole build): the
// instances for Scalar float and double with Index std::uint32_t and std::int32_t are then
// declared extern, and one translation unit that also defines BILATERAL_MAP_INSTANTIATE
// compiles them:
//
//   // bilateral_map.cpp, once in the program:
//   #define BILATERAL_MAP_EXTERN_TEMPLATES
//   #define BILATERAL_MAP_INSTANTIATE
//   #include "bilateral_map.hpp"
//
// Other types instantiate the same way with the lists below, outside any function:
//   namespace bilateral_map {
//   BILATERAL_MAP_TEMPLATES(extern template, double, std::uint16_t)  // in every unit
//   BILATERAL_MAP_TEMPLATES(template, double, std::uint16_t)         // in one unit
//   }
// BILATERAL_MAP_SCALAR_TEMPLATES(PREFIX, Scalar) lists the templates of Scalar alone, once
// per Scalar.

#define BILATERAL_MAP_TEMPLATES(PREFIX, S, I)                                                      \
  PREFIX class Mesh<S, I>;                                                                         \
  PREFIX Result<Mesh<S, I>> Mesh<S, I>::build_strided<double>(                                     \
      const double*, std::size_t, std::size_t, const I*, std::size_t, const BuildOptions&);        \
  PREFIX Result<Mesh<S, I>> Mesh<S, I>::build_strided<float>(                                      \
      const float*, std::size_t, std::size_t, const I*, std::size_t, const BuildOptions&);         \
  PREFIX class GeodesicSolver<S, I>;                                                               \
  PREFIX struct GeodesicFields<S, I>;                                                              \
  PREFIX Result<std::vector<S>> geodesic_distances<S, I>(const Mesh<S, I>&, const std::vector<I>&, \
                                                         S);                                       \
  PREFIX Result<std::vector<I>> shortest_path<S, I>(const Mesh<S, I>&, I, I);                      \
  PREFIX Result<std::vector<S>> face_values<S, I>(const Mesh<S, I>&, const std::vector<S>&);       \
  PREFIX Result<GeodesicFields<S, I>> farthest_point_fields<S, I>(                                 \
      const Mesh<S, I>&, std::size_t, const SamplingOptions&, const Execution&);                   \
  PREFIX Result<GeodesicFields<S, I>> geodesic_fields<S, I>(                                       \
      const Mesh<S, I>&, const std::vector<I>&, const Execution&);                                 \
  PREFIX Result<std::vector<S>> face_property_from_faces<S, I>(const Mesh<S, I>&, const S*,        \
                                                               std::size_t);                       \
  PREFIX Result<std::vector<S>> face_property_from_vertices<S, I>(const Mesh<S, I>&, const S*,     \
                                                                  std::size_t);                    \
  PREFIX Result<Map<S>> pair_map<S, I>(const Mesh<S, I>&, I, I, const MapOptions&,                 \
                                       const std::vector<S>*);                                     \
  PREFIX Result<RegionOfInterest<S, I>> pair_region<S, I>(const Mesh<S, I>&, I, I,                 \
                                                          const MapOptions&);                      \
  PREFIX Result<MapSet<S, I>> bilateral_maps<S, I>(const Mesh<S, I>&, const GeodesicFields<S, I>&, \
                                                   const MapOptions&, const std::vector<S>*,       \
                                                   const Execution&);                              \
  PREFIX Result<MapSet<S, I>> geodesic_maps<S, I>(const Mesh<S, I>&, const GeodesicFields<S, I>&,  \
                                                  const GeodesicMapOptions&,                       \
                                                  const std::vector<S>*, const Execution&);        \
  PREFIX NearestMap<S>::NearestMap(const MapSet<S, I>&);                                           \
  PREFIX Result<Matches<S, I>> vote_correspondence<S, I>(const MapSet<S, I>&, const MapSet<S, I>&, \
                                                         const Execution&);                        \
  PREFIX Result<Matches<S, I>> nearest_correspondence<S, I>(                                       \
      const MapSet<S, I>&, const MapSet<S, I>&, const Execution&);                                 \
  PREFIX Result<Matches<S, I>> consistent_correspondence<S, I>(                                    \
      const MapSet<S, I>&, const GeodesicFields<S, I>&, const MapSet<S, I>&,                       \
      const GeodesicFields<S, I>&, const ConsistentOptions&, const Execution&);                    \
  PREFIX Result<MapSet<S, I>> retrieval_signature<S, I>(const Mesh<S, I>&, std::size_t,            \
                                                        const MapOptions&, const Execution&);      \
  PREFIX Result<S> set_distance<S, I>(const MapSet<S, I>&, const MapSet<S, I>&);                   \
  PREFIX Result<S> partial_distance<S, I>(const MapSet<S, I>&, const MapSet<S, I>&);               \
  PREFIX Result<std::vector<Ranked<S>>> rank_collection<S, I>(                                     \
      const MapSet<S, I>&, const std::vector<MapSet<S, I>>&, const RankingOptions&,                \
      const Execution&);                                                                           \
  PREFIX SignatureRecipe signature_recipe<S, I>(const MapSet<S, I>&);                              \
  PREFIX class Collection<S, I>;                                                                   \
  PREFIX Result<std::vector<unsigned char>> save_signature<S, I>(const MapSet<S, I>&,              \
                                                                 const std::string&);              \
  PREFIX Result<MapSet<S, I>> load_signature<S, I>(const unsigned char*, std::size_t,              \
                                                   std::string*);                                  \
  PREFIX Result<std::vector<unsigned char>> save_collection<S, I>(const Collection<S, I>&);        \
  PREFIX Result<Collection<S, I>> load_collection<S, I>(const unsigned char*, std::size_t);        \
  PREFIX Result<DenseCorrespondence<S, I>> dense_correspondence<S, I>(                             \
      const Mesh<S, I>&, const Mesh<S, I>&, const Matches<S, I>&, const DenseOptions&,             \
      const Execution&);                                                                           \
  PREFIX Result<Matches<S, I>> lift_matches<S, I>(const Matches<S, I>&, const Proxy<S, I>&,        \
                                                  const Mesh<S, I>&, const Proxy<S, I>&,           \
                                                  const Mesh<S, I>&);                              \
  PREFIX Result<SpectralBasis<S, I>> laplacian_basis<S, I>(                                        \
      const Mesh<S, I>&, const SpectralOptions&, const Execution&);                                \
  PREFIX Result<DenseCorrespondence<S, I>> refine_dense<S, I>(                                     \
      const Mesh<S, I>&, const Mesh<S, I>&, const DenseCorrespondence<S, I>&,                      \
      const SpectralBasis<S, I>&, const SpectralBasis<S, I>&, const RefineOptions&,                \
      const Execution&);                                                                           \
  PREFIX Result<double> signature_distance<S, I>(                                                  \
      const Mesh<S, I>&, const Mesh<S, I>&, const DenseCorrespondence<S, I>&,                      \
      const SpectralBasis<S, I>&, const SpectralBasis<S, I>&, std::size_t);                        \
  PREFIX Result<double> curvature_distance<S, I>(                                                  \
      const Mesh<S, I>&, const Mesh<S, I>&, const DenseCorrespondence<S, I>&, double, double);     \
  PREFIX Result<Correspondence<S, I>> match<S, I>(const Mesh<S, I>&, const Mesh<S, I>&,            \
                                                  const MatchOptions&);                            \
  PREFIX Result<Correspondence<S, I>> match<S, I>(const Mesh<S, I>&, const Mesh<S, I>&,            \
                                                  const Proxy<S, I>&, const Proxy<S, I>&,          \
                                                  const MatchOptions&);

#define BILATERAL_MAP_SCALAR_TEMPLATES(PREFIX, S)                \
  PREFIX class NearestMap<S>;                                    \
  PREFIX S neighbourhood_radius<S>(std::vector<S>, std::size_t); \
  PREFIX S ranking_score<S>(S, S, S, Ranking);
