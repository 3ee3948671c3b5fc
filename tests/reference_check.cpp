// reference_check MESH... [--features N] [--region path|fuzzy] [--sides S] [--across A]
// Compares the library's all-pairs maps with the plain reference implementation on real
// meshes and prints, per mesh, the largest L1 difference and how many maps differ by more
// than 1e-5 (ties between equally short paths may pick different paths). The reference
// takes the faces as the library oriented them (orientation is tested on its own).

#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli.hpp"
#include "reference.hpp"

int main(int argc, char** argv) {
  std::size_t features = 20, sides = 1, across = 1;
  bool fuzzy = false;
  std::vector<std::string> paths;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--features" && a + 1 < argc) {
      if (!cli::parse_size(argv[++a], features)) return 2;
    } else if (arg == "--region" && a + 1 < argc) {
      fuzzy = std::string(argv[++a]) == "fuzzy";
    } else if (arg == "--sides" && a + 1 < argc) {
      if (!cli::parse_size(argv[++a], sides)) return 2;
    } else if (arg == "--across" && a + 1 < argc) {
      if (!cli::parse_size(argv[++a], across)) return 2;
    } else {
      paths.push_back(arg);
    }
  }
  int failures = 0;
  for (const auto& path : paths) {
    cli::MeshD mesh;
    mesh_io::MeshData data;
    if (!cli::load_mesh(path, cli::Loading{}, "reference_check", mesh, &data)) return 1;
    auto fields = bilateral_map::farthest_point_fields(mesh, features);
    bilateral_map::MapOptions options;
    options.region = fuzzy ? bilateral_map::Region::fuzzy : bilateral_map::Region::path;
    options.sides = sides;
    options.across = across;
    auto maps = bilateral_map::bilateral_maps(mesh, *fields, options);
    if (!fields || !maps) return 1;
    std::vector<std::uint32_t> oriented;
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
      for (std::uint32_t v : mesh.face_vertices(f)) oriented.push_back(v);
    }
    const reference::Graph graph = reference::make_graph(data.positions, oriented);
    std::vector<reference::Field> ref;
    for (auto s : fields->sources) ref.push_back(reference::dijkstra(graph, {s}));
    double worst = 0;
    std::size_t over = 0, state_mismatch = 0;
    reference::Layout layout;
    layout.fuzzy = fuzzy;
    layout.sides = sides;
    layout.across = across;
    auto compare = [&](std::size_t k, const std::vector<double>& expected) {
      const auto [i, j] = maps->pair_of(k);
      if (expected.empty() != (maps->states[k] != bilateral_map::MapState::defined)) {
        ++state_mismatch;
        return;
      }
      if (expected.empty()) return;
      double d = 0;
      for (std::size_t b = 0; b < maps->values_per_map(); ++b)
        d += std::abs(expected[b] - maps->map(k)[b]);
      worst = std::max(worst, d);
      if (d > 1e-5) ++over;
      if (d > 1e-5 && std::getenv("REFERENCE_VERBOSE"))
        std::printf("  pair %zu %zu l1 %.3g\n", i, j, d);
    };
    for (std::size_t i = 0; i < fields->size(); ++i) {
      for (std::size_t j = i + 1; j < fields->size(); ++j) {
        const auto expected = reference::bilateral_pair(graph, ref[i], ref[j], fields->sources[i],
                                                        fields->sources[j], layout);
        compare(maps->pair_index(i, j), expected.first);
        compare(maps->pair_index(j, i), expected.second);
      }
    }
    std::printf("%s maps %zu worst_l1 %.3g over_1e-5 %zu state_mismatch %zu\n", path.c_str(),
                maps->map_count(), worst, over, state_mismatch);
    if (state_mismatch > 0 || over * 100 > maps->map_count()) ++failures;
  }
  return failures == 0 ? 0 : 1;
}
