// The library pipeline on a small mesh, with invariants that must hold for every input:
// a build either fails with a message or gives a mesh; defined maps are finite and sum to 1;
// undefined maps are all zero; matching and retrieval stay finite.

#ifndef BILATERAL_MAP_SUPPORT_FUZZ_PIPELINE_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_FUZZ_PIPELINE_HPP_INCLUDED

#include <bilateral_map/bilateral_map.hpp>
#ifdef BILATERAL_MAP_USE_INSTANCES
#include "instances.hpp"  // the library's templates, compiled once for the build
#endif

#include <cmath>
#include <vector>

namespace fuzz {

inline void require(bool condition) {
  if (!condition) __builtin_trap();
}

template <class Scalar>
void check_maps(const bilateral_map::MapSet<Scalar, std::uint32_t>& maps) {
  for (std::size_t k = 0; k < maps.map_count(); ++k) {
    Scalar sum = 0;
    for (std::size_t b = 0; b < maps.values_per_map(); ++b) {
      const Scalar x = maps.map(k)[b];
      require(std::isfinite(x));
      if (maps.states[k] != bilateral_map::MapState::defined) require(x == 0);
      sum += x;
    }
    if (maps.states[k] == bilateral_map::MapState::defined)
      require(std::abs(sum - Scalar(1)) < Scalar(1e-3));
  }
}

// A shape mapped densely onto itself: a map of valid vertices and confidences, or a reason.
inline void check_dense(const bilateral_map::Mesh<double, std::uint32_t>& mesh,
                        const bilateral_map::Matches<double, std::uint32_t>& matches,
                        bool surface_points) {
  namespace bm = bilateral_map;
  bm::DenseOptions options;
  options.top = 1;  // the fuzz shapes have 4 features: all may become landmarks
  options.surface_points = surface_points;
  auto map = bm::dense_correspondence(mesh, mesh, matches, options);
  if (!map) {
    require(map.status().code() == bm::Error::invalid_argument && !map.status().message().empty());
    return;
  }
  require(map->image.size() == mesh.vertex_count() &&
          map->confidence.size() == mesh.vertex_count());
  require(std::isfinite(map->scale) && map->scale > 0 && !map->landmarks.empty());
  require(map->agreed <= map->offered && map->turned_over >= 0 && map->turned_over <= 1);
  require(map->low_confidence || map->agreed >= 3);
  for (std::size_t v = 0; v < map->image.size(); ++v) {
    require(map->image[v] == map->unmatched || map->image[v] < mesh.vertex_count());
    require(map->confidence[v] >= 0 && map->confidence[v] <= 1);
    if (!surface_points) continue;
    require(map->image[v] != map->unmatched || map->face[v] == map->no_face);
    if (map->face[v] == map->no_face) continue;
    require(map->face[v] < mesh.report().input_faces);  // the caller's triangle
    const auto& w = map->barycentric[v];
    require(w[0] >= 0 && w[1] >= 0 && w[2] >= 0 && std::abs(w[0] + w[1] + w[2] - 1) < 1e-9);
  }
  require(surface_points || map->face.empty());
}

inline void run_pipeline(const std::vector<double>& positions,
                         const std::vector<std::uint32_t>& triangles, std::uint8_t flags) {
  namespace bm = bilateral_map;
  bm::BuildOptions options;
  options.non_manifold =
      (flags & 1) ? bm::NonManifoldPolicy::drop_faces : bm::NonManifoldPolicy::reject;
  options.non_orientable =
      (flags & 1) ? bm::NonOrientablePolicy::seam : bm::NonOrientablePolicy::reject;  // as --repair
  options.weld = (flags & 2) != 0;
  options.weld_distance = (flags & 4) ? 1e-3 : 0.0;
  options.orientation = (flags & 8) ? bm::Orientation::consistent : bm::Orientation::outward;
  options.graph = static_cast<bm::Graph>(flags % 3);  // edges, unfolded, strips
  options.strip_depth = 2 + (flags >> 5) % 4;
  options.bridge_holes = (flags & 128) ? 2.0 : 0.0;
  auto mesh = bm::Mesh<double, std::uint32_t>::build_strided(
      positions.data(), positions.size() / 3, 24, triangles.data(), triangles.size(), options);
  if (!mesh) {
    require(!mesh.status().message().empty());
    return;
  }
  const std::size_t count = std::min<std::size_t>(4, mesh->vertex_count());
  auto fields = bm::farthest_point_fields(*mesh, count);
  if (!fields) {
    require(!fields.status().message().empty());
    return;
  }
  // The paper's layout on both regions, then two-dimensional ones (oriented on the path).
  for (int layout = 0; layout < 4; ++layout) {
    const bm::Region region = layout % 2 == 0 ? bm::Region::path : bm::Region::fuzzy;
    bm::MapOptions descriptor;
    descriptor.region = region;
    descriptor.bins = 1 + (flags >> 4);
    descriptor.sides = layout == 2 ? 2 : 1;
    descriptor.across = layout >= 2 ? 1 + (flags >> 6) : 1;
    if (fields->size() < 2) break;
    auto maps = bm::bilateral_maps(*mesh, *fields, descriptor);
    if (descriptor.sides == 2 && mesh->report().orientation_seams > 0) {  // refused, with a reason
      require(maps.status().code() == bm::Error::non_orientable);
      continue;
    }
    require(maps.ok());
    check_maps(*maps);
    auto matches = bm::vote_correspondence(*maps, *maps);
    require(matches.ok());
    if (layout == 0) check_dense(*mesh, *matches, (flags & 16) != 0);
    auto distance = bm::set_distance(*maps, *maps);
    require(distance.ok() && (*distance == 0 || std::isinf(*distance)));
    // Signature files round-trip; a collection of the shape ranks it at distance 0.
    const std::vector<unsigned char> file = *bm::save_signature(*maps);
    auto loaded = bm::load_signature<double, std::uint32_t>(file.data(), file.size());
    require(loaded.ok() && loaded->values == maps->values && loaded->states == maps->states);
    bm::SignatureRecipe recipe;
    recipe.points = maps->points.size();
    recipe.maps = descriptor;
    recipe.graph = options.graph;
    recipe.strip_depth = options.strip_depth;
    bm::Collection<double, std::uint32_t> held(recipe, bm::RankingOptions::hub_aware());
    require(held.add(*maps, "shape").ok() && held.add(*loaded, "again").ok());
    auto ranked = held.rank(*maps);
    require(ranked.ok() && ranked->size() == 2 &&
            (std::isinf(ranked->front().distance) || ranked->front().distance == 0));
  }
  auto geodesic = bm::geodesic_maps(*mesh, *fields, bm::GeodesicMapOptions{0.5});
  require(geodesic.ok());
  check_maps(*geodesic);
  auto roi = bm::pair_region(*mesh, fields->sources.front(), fields->sources.back());
  require(roi.ok());
  auto oriented = bm::pair_region(*mesh, fields->sources.front(), fields->sources.back(),
                                  bm::MapOptions::oriented());
  if (mesh->report().orientation_seams > 0) {
    require(oriented.status().code() == bm::Error::non_orientable);
    return;
  }
  require(oriented.ok() && oriented->faces.size() == oriented->face_bins.size());
  for (const std::uint32_t bin : oriented->face_bins)
    require(bin < bm::MapOptions::oriented().size());
}

}  // namespace fuzz

#endif  // BILATERAL_MAP_SUPPORT_FUZZ_PIPELINE_HPP_INCLUDED
