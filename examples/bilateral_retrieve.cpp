// bilateral_retrieve: ranks a collection of shapes against each other (paper Section 4.2).
//
//   bilateral_retrieve [--points 20] [--threads N] [--repair] MESH...
//
// For each mesh given, prints one line: its path, then every other path in increasing set
// distance (eq. 5) between their signatures (the bilateral maps of `points` samples).

#include <cstdio>
#include <string>

#include "cli.hpp"

namespace bm = bilateral_map;

static const char* const usage =
    "usage: bilateral_retrieve [--points N] [--region path|fuzzy] [--threads N] [--repair] MESH...\n"
    "\n"
    "Prints, for each mesh given, one line: the mesh's path followed by all the other paths in\n"
    "increasing distance. A shape's signature is the set of bilateral maps of its N farthest-\n"
    "point samples (default 20, so 380 maps); two signatures are compared by eq. (5) of the\n"
    "paper (sum of nearest-map L1 distances, both ways).\n";

int main(int argc, char** argv) {
  std::vector<std::string> paths;
  std::size_t points = 20;
  bm::DescriptorOptions options;
  bm::BatchOptions batch;
  bool repair = false;
  auto bad = [](const std::string& message) {
    std::fprintf(stderr, "bilateral_retrieve: %s (see --help)\n", message.c_str());
    return 2;
  };
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    std::string v;
    auto value = [&]() {
      if (a + 1 >= argc) return false;
      v = argv[++a];
      return true;
    };
    if (arg == "-h" || arg == "--help") {
      std::fputs(usage, stdout);
      return 0;
    } else if (arg == "--points") {
      if (!value() || !cli::parse_size(v, points) || points < 2) return bad("--points needs an integer >= 2");
    } else if (arg == "--region") {
      if (!value() || (v != "path" && v != "fuzzy")) return bad("--region is path or fuzzy");
      options.region = v == "path" ? bm::Region::path : bm::Region::fuzzy;
    } else if (arg == "--threads") {
      std::size_t t = 0;
      if (!value() || !cli::parse_size(v, t) || t > 1024) return bad("--threads needs an integer from 0 to 1024");
      batch.threads = static_cast<unsigned>(t);
    } else if (arg == "--repair") {
      repair = true;
    } else if (!arg.empty() && arg[0] == '-') {
      return bad("unknown option " + arg);
    } else {
      paths.push_back(arg);
    }
  }
  if (paths.size() < 2) return bad("give at least two meshes");
  std::vector<cli::Maps> signatures;
  for (const auto& path : paths) {
    cli::MeshD mesh;
    if (!cli::load_mesh(path, repair, "bilateral_retrieve", mesh)) return 1;
    auto signature = bm::retrieval_signature(mesh, points, options, batch);
    if (!signature) {
      std::fprintf(stderr, "bilateral_retrieve: %s: %s\n", path.c_str(), signature.status().message().c_str());
      return 1;
    }
    signatures.push_back(std::move(*signature));
  }
  for (std::size_t q = 0; q < paths.size(); ++q) {
    auto ranked = bm::rank_collection(signatures[q], signatures, batch);
    if (!ranked) {
      std::fprintf(stderr, "bilateral_retrieve: %s\n", ranked.status().message().c_str());
      return 1;
    }
    std::string line = paths[q];
    for (const auto& [c, d] : *ranked) {
      if (c != q) line += " " + paths[c];
    }
    std::printf("%s\n", line.c_str());
  }
  return std::fflush(stdout) == 0 ? 0 : 1;
}
