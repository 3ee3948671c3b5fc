// Drop-in: an interleaved vertex buffer (position, normal, uv) read through a byte stride.
#include <bilateral_map/bilateral_map.hpp>

#include <cstdio>
#include <vector>

#include "shapes.hpp"

struct GpuVertex {
  float position[3];
  float normal[3];
  float uv[2];
};

int main() {
  const mesh_io::MeshData tube = shapes::cylinder(24, 12, 1.0, 0.25);
  std::vector<GpuVertex> buffer(tube.vertex_count());
  for (std::size_t v = 0; v < buffer.size(); ++v) {
    for (std::size_t k = 0; k < 3; ++k)
      buffer[v].position[k] = static_cast<float>(tube.positions[3 * v + k]);
    buffer[v].normal[0] = buffer[v].position[0];
    buffer[v].normal[1] = buffer[v].position[1];
    buffer[v].normal[2] = 0;
  }
  auto mesh = bilateral_map::Mesh<float, std::uint32_t>::build_strided(
      buffer[0].position, buffer.size(), sizeof(GpuVertex), tube.triangles.data(),
      tube.triangles.size());
  if (!mesh) {
    std::fprintf(stderr, "%s\n", mesh.status().message().c_str());
    return 1;
  }
  // Two rings apart along the tube: the region between them is a band.
  auto roi = bilateral_map::pair_region(*mesh, 0u, static_cast<std::uint32_t>(12 * 24));
  if (!roi) return 1;
  std::printf(
      "open tube: %zu faces, %zu boundary edges; the map (0, %d) covers %zu faces over a path of "
      "%zu vertices\n",
      mesh->face_count(), mesh->report().boundary_edges, 12 * 24, roi->faces.size(),
      roi->path.size());
  return 0;
}
