// Drop-in: std::array vertices, an Eigen-style type with operator[], and 16-bit indices.
#include <bilateral_map/bilateral_map.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "shapes.hpp"

// Stands in for Eigen::Vector3d: coordinates through operator[] with a signed index.
struct EigenLike {
  double v[3];
  double operator[](long i) const { return v[i]; }
};

int main() {
  const mesh_io::MeshData sphere = shapes::icosphere(2);
  std::vector<std::array<double, 3>> as_arrays(sphere.vertex_count());
  std::vector<EigenLike> as_eigen(sphere.vertex_count());
  for (std::size_t v = 0; v < sphere.vertex_count(); ++v) {
    for (std::size_t k = 0; k < 3; ++k)
      as_arrays[v][k] = as_eigen[v].v[k] = sphere.positions[3 * v + k];
  }
  const std::vector<std::uint16_t> indices(sphere.triangles.begin(), sphere.triangles.end());
  using Mesh16 = bilateral_map::Mesh<double, std::uint16_t>;
  auto a = Mesh16::build(as_arrays.data(), as_arrays.size(), indices.data(), indices.size());
  auto b = Mesh16::build(as_eigen.data(), as_eigen.size(), indices.data(), indices.size());
  if (!a || !b) return 1;
  auto fields_a = bilateral_map::farthest_point_fields(*a, 6);
  auto fields_b = bilateral_map::farthest_point_fields(*b, 6);
  auto maps_a = bilateral_map::bilateral_maps(*a, *fields_a);
  auto maps_b = bilateral_map::bilateral_maps(*b, *fields_b);
  if (!maps_a || !maps_b) return 1;
  std::printf("std::array and operator[] vertices give %s maps (%zu each)\n",
              maps_a->values == maps_b->values ? "identical" : "DIFFERENT", maps_a->map_count());
  return maps_a->values == maps_b->values ? 0 : 1;
}
