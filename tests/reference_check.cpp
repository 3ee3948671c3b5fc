// reference_check MESH... [--features N] [--region path|fuzzy]
// Compares the library's all-pairs maps with the plain reference implementation on real
// meshes and prints, per mesh, the largest L1 difference and how many maps differ by more
// than 1e-5 (ties between equally short paths may pick different paths).

#include <cstdio>
#include <string>

#include "../examples/cli.hpp"
#include "reference.hpp"

int main(int argc, char** argv) {
  std::size_t features = 20;
  bool fuzzy = false;
  std::vector<std::string> paths;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--features" && a + 1 < argc) {
      if (!cli::parse_size(argv[++a], features)) return 2;
    } else if (arg == "--region" && a + 1 < argc) {
      fuzzy = std::string(argv[++a]) == "fuzzy";
    } else {
      paths.push_back(arg);
    }
  }
  int failures = 0;
  for (const auto& path : paths) {
    cli::MeshD mesh;
    mesh_io::MeshData data;
    if (!cli::load_mesh(path, false, "reference_check", mesh, &data)) return 1;
    auto fields = bilateral_map::farthest_point_fields(mesh, features);
    bilateral_map::DescriptorOptions options;
    options.region = fuzzy ? bilateral_map::Region::fuzzy : bilateral_map::Region::path;
    auto maps = bilateral_map::bilateral_maps(mesh, *fields, options);
    if (!fields || !maps) return 1;
    const reference::Graph graph = reference::make_graph(data.positions, data.triangles);
    std::vector<reference::Field> ref;
    for (auto s : fields->sources) ref.push_back(reference::dijkstra(graph, {s}));
    double worst = 0;
    std::size_t over = 0, state_mismatch = 0;
    for (std::size_t k = 0; k < maps->descriptor_count(); ++k) {
      const auto [i, j] = maps->pair_of(k);
      const auto expected = reference::bilateral_map(graph, ref[i], ref[j], fields->sources[i], fields->sources[j], 20, 0.3, fuzzy, 0.3);
      if (expected.empty() != (maps->states[k] != bilateral_map::MapState::defined)) {
        ++state_mismatch;
        continue;
      }
      if (expected.empty()) continue;
      double d = 0;
      for (std::size_t b = 0; b < 20; ++b) d += std::abs(expected[b] - maps->descriptor(k)[b]);
      worst = std::max(worst, d);
      if (d > 1e-5) ++over;
    }
    std::printf("%s maps %zu worst_l1 %.3g over_1e-5 %zu state_mismatch %zu\n", path.c_str(), maps->descriptor_count(), worst, over, state_mismatch);
    if (state_mismatch > 0 || over * 100 > maps->descriptor_count()) ++failures;
  }
  return failures == 0 ? 0 : 1;
}
