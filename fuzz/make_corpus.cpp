// Writes the seed corpus of the fuzz targets: small valid meshes in every format, and broken
// variants (truncated, wrong counts, bad numbers), into DIR/off, DIR/obj, DIR/ply, DIR/mesh;
// a signature and a collection file into DIR/files; byte patterns for the API target into
// DIR/api.

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <bilateral_map/bilateral_map.hpp>
#ifdef BILATERAL_MAP_USE_INSTANCES
#include "instances.hpp"  // the library's templates, compiled once for the build
#endif

#include "shapes.hpp"

namespace {

void write(const std::string& path, const std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return;
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

std::string off(const mesh_io::MeshData& m) {
  std::string s = "OFF\n" + std::to_string(m.vertex_count()) + " " +
                  std::to_string(m.triangles.size() / 3) + " 0\n";
  char line[128];
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    std::snprintf(line, sizeof line, "%.6g %.6g %.6g\n", m.positions[3 * v], m.positions[3 * v + 1],
                  m.positions[3 * v + 2]);
    s += line;
  }
  for (std::size_t f = 0; f < m.triangles.size(); f += 3) {
    s += "3 " + std::to_string(m.triangles[f]) + " " + std::to_string(m.triangles[f + 1]) + " " +
         std::to_string(m.triangles[f + 2]) + "\n";
  }
  return s;
}

std::string obj(const mesh_io::MeshData& m) {
  std::string s = "# seed\n";
  char line[128];
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    std::snprintf(line, sizeof line, "v %.6g %.6g %.6g\n", m.positions[3 * v],
                  m.positions[3 * v + 1], m.positions[3 * v + 2]);
    s += line;
  }
  for (std::size_t f = 0; f < m.triangles.size(); f += 3) {
    s += "f " + std::to_string(m.triangles[f] + 1) + "/1 " +
         std::to_string(m.triangles[f + 1] + 1) + "//2 -" +
         std::to_string(m.vertex_count() - m.triangles[f + 2]) + "\n";
  }
  return s;
}

std::string ply(const mesh_io::MeshData& m, bool binary) {
  std::string s = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                  " 1.0\ncomment seed\nelement vertex " + std::to_string(m.vertex_count()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(m.triangles.size() / 3) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    for (int k = 0; k < 3; ++k) {
      const float c = static_cast<float>(m.positions[3 * v + static_cast<std::size_t>(k)]);
      if (binary)
        s.append(reinterpret_cast<const char*>(&c), 4);
      else
        s += std::to_string(c) + (k == 2 ? "\n" : " ");
    }
  }
  for (std::size_t f = 0; f < m.triangles.size(); f += 3) {
    if (binary) {
      s.push_back(3);
      for (int k = 0; k < 3; ++k) {
        const std::int32_t i =
            static_cast<std::int32_t>(m.triangles[f + static_cast<std::size_t>(k)]);
        s.append(reinterpret_cast<const char*>(&i), 4);
      }
    } else {
      s += "3 " + std::to_string(m.triangles[f]) + " " + std::to_string(m.triangles[f + 1]) + " " +
           std::to_string(m.triangles[f + 2]) + "\n";
    }
  }
  return s;
}

std::string mesh_bytes(const mesh_io::MeshData& m, std::uint8_t flags) {
  std::string s;
  s.push_back(static_cast<char>(flags));
  s.push_back(static_cast<char>(m.vertex_count()));
  for (double c : m.positions) {
    const float f = static_cast<float>(c);
    s.append(reinterpret_cast<const char*>(&f), 4);
  }
  for (std::uint32_t i : m.triangles) s.push_back(static_cast<char>(i));
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_corpus DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  for (const char* sub : {"off", "obj", "ply", "mesh", "files", "api"}) {
    if (std::system(("mkdir -p '" + dir + "/" + sub + "'").c_str()) != 0) return 1;
  }
  const std::vector<std::pair<std::string, mesh_io::MeshData>> meshes = {
      {"grid", shapes::grid(3, 3)},
      {"sphere", shapes::icosphere(1)},
      {"tube", shapes::cylinder(6, 2, 1.0, 0.5)}};
  for (const auto& [name, m] : meshes) {
    write(dir + "/off/" + name + ".off", off(m));
    write(dir + "/obj/" + name + ".obj", obj(m));
    write(dir + "/ply/" + name + ".ply", ply(m, false));
    write(dir + "/ply/" + name + "_binary.ply", ply(m, true));
    const std::string text = off(m);
    write(dir + "/off/" + name + "_truncated.off", text.substr(0, text.size() / 2));
    write(dir + "/ply/" + name + "_binary_truncated.ply",
          ply(m, true).substr(0, ply(m, true).size() - 7));
    if (m.vertex_count() < 48) {
      for (std::uint8_t flags : {0, 1, 3, 7, 0x31})
        write(dir + "/mesh/" + name + "_" + std::to_string(flags), mesh_bytes(m, flags));
    }
  }
  write(dir + "/off/bad_numbers.off", "OFF\n3 1 0\n0 0 0\n1 0x1p3 0\n0 nan 1e999\n3 0 1 2\n");
  write(dir + "/off/huge_counts.off", "OFF\n4000000000 4000000000 0\n0 0 0\n");
  write(dir + "/off/polygon.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  write(dir + "/obj/fin.obj",
        "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  // Signature and collection files of a small sphere (4 points, 5 bins: a short file).
  namespace bm = bilateral_map;
  const mesh_io::MeshData sphere = shapes::icosphere(1);
  auto mesh = bm::Mesh<double, std::uint32_t>::build_strided(
      sphere.positions.data(), sphere.vertex_count(), 24, sphere.triangles.data(),
      sphere.triangles.size());
  bm::SignatureRecipe recipe;
  recipe.points = 4;
  recipe.maps.bins = 5;
  auto signature = mesh ? bm::retrieval_signature(*mesh, recipe.points, recipe.maps)
                        : bm::Result<bm::MapSet<double, std::uint32_t>>(mesh.status());
  if (!signature) return 1;
  auto as_text = [](const std::vector<unsigned char>& bytes) {
    return std::string(bytes.begin(), bytes.end());
  };
  write(dir + "/files/signature", as_text(*bm::save_signature(*signature)));
  bm::Collection<double, std::uint32_t> held(recipe, bm::RankingOptions::hub_aware());
  if (!held.add(*signature, "a").ok() || !held.add(*signature, "b").ok()) return 1;
  write(dir + "/files/collection", as_text(*bm::save_collection(held)));
  // The API target reads choices from its bytes: a few fixed byte patterns start it off.
  for (unsigned seed = 0; seed < 8; ++seed) {
    std::string bytes;
    unsigned state = 2463534242u + seed;
    for (int i = 0; i < 256; ++i) {
      state ^= state << 13, state ^= state >> 17, state ^= state << 5;
      bytes.push_back(static_cast<char>(state & 0xff));
    }
    write(dir + "/api/seed" + std::to_string(seed), bytes);
  }
  write(dir + "/ply/huge.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 99999999999\nproperty float "
        "x\nend_header\n");
  return 0;
}
