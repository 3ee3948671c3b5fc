// The built-in shape's descriptors through the root header (not single_include/), printed
// like bilateral_descriptors --features 8; a test compares the two outputs byte for byte.
#include "../bilateral_map.hpp"
#include "shapes.hpp"

#include <cstdio>

int main() {
  const mesh_io::MeshData data = shapes::blob();
  auto mesh = bilateral_map::Mesh<double, std::uint32_t>::build_strided(
      data.positions.data(), data.vertex_count(), 24, data.triangles.data(), data.triangles.size());
  if (!mesh) return 1;
  auto fields = bilateral_map::farthest_point_fields(*mesh, 8);
  if (!fields) return 1;
  auto maps = bilateral_map::bilateral_maps(*mesh, *fields);
  if (!maps) return 1;
  for (std::size_t k = 0; k < maps->map_count(); ++k) {
    const auto [i, j] = maps->pair_of(k);
    std::printf("%u %u", maps->points[i], maps->points[j]);
    if (maps->states[k] == bilateral_map::MapState::defined)
      for (std::size_t b = 0; b < maps->values_per_map(); ++b)
        std::printf(" %.9g", maps->map(k)[b]);
    std::printf("\n");
  }
  return 0;
}
