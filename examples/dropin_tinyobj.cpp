// Drop-in: an OBJ file loaded by tinyobjloader (built only when Debian's libtinyobjloader-dev
// is installed); welding joins the vertices that OBJ splits along UV seams.
//   dropin_tinyobj FILE.obj
#include <bilateral_map/bilateral_map.hpp>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: dropin_tinyobj FILE.obj\n");
    return 2;
  }
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(argv[1])) {
    std::fprintf(stderr, "dropin_tinyobj: %s: %s\n", argv[1], reader.Error().c_str());
    return 1;
  }
  const auto& positions = reader.GetAttrib().vertices;  // x, y, z per vertex
  std::vector<unsigned> indices;
  for (const auto& shape : reader.GetShapes()) {
    std::size_t at = 0;
    for (const auto corners : shape.mesh.num_face_vertices) {
      for (std::size_t k = 1; k + 1 < corners; ++k) {  // fan-triangulate polygons
        for (std::size_t c : {std::size_t{0}, k, k + 1})
          indices.push_back(static_cast<unsigned>(shape.mesh.indices[at + c].vertex_index));
      }
      at += corners;
    }
  }
  bilateral_map::BuildOptions options;
  options.weld = true;
  auto mesh = bilateral_map::Mesh<float, unsigned>::build_strided(
      positions.data(), positions.size() / 3, 3 * sizeof(float), indices.data(), indices.size(),
      options);
  if (!mesh) {
    std::fprintf(stderr, "dropin_tinyobj: %s: %s\n", argv[1], mesh.status().message().c_str());
    return 1;
  }
  auto fields = bilateral_map::farthest_point_fields(
      *mesh, std::min<std::size_t>(10, mesh->vertex_count() - mesh->report().vertices_welded));
  auto maps = fields
                  ? bilateral_map::bilateral_maps(*mesh, *fields)
                  : bilateral_map::Result<bilateral_map::MapSet<float, unsigned>>(fields.status());
  if (!maps) {
    std::fprintf(stderr, "dropin_tinyobj: %s: %s\n", argv[1], maps.status().message().c_str());
    return 1;
  }
  std::printf("%s: %zu faces, %zu vertices welded, %zu bilateral maps\n", argv[1],
              mesh->face_count(), mesh->report().vertices_welded, maps->map_count());
  return 0;
}
