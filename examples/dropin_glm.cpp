// Drop-in: a glm-style vertex struct (x, y, z members) and 32-bit indices.
#include <bilateral_map/bilateral_map.hpp>

#include <cstdio>
#include <vector>

struct vec3 {
  float x, y, z;
};  // glm::vec3, or any engine's vector

int main() {
  // A unit cube: 8 corners, 12 triangles.
  const std::vector<vec3> vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                      {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const std::vector<unsigned> indices = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                         1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  auto mesh = bilateral_map::Mesh<float, unsigned>::build(vertices.data(), vertices.size(),
                                                          indices.data(), indices.size());
  if (!mesh) {
    std::fprintf(stderr, "%s\n", mesh.status().message().c_str());
    return 1;
  }
  bilateral_map::MapOptions options;
  options.bins = 5;
  auto map = bilateral_map::pair_map(*mesh, 0u, 6u, options);  // opposite corners
  if (!map || map->state != bilateral_map::MapState::defined) return 1;
  std::printf("map (0, 6) of a cube:");
  for (float h : map->values) std::printf(" %.3f", h);
  std::printf("\n");
  return 0;
}
