// bilateral_match: point correspondences between two shapes (paper Section 4.1).
//
//   bilateral_match A B [--features 50] [--top 0.5] [--region path|fuzzy]
//                   [--method bilateral|geodesic --scale S] [--threads N] [--repair]
//
// Prints one line "va vb score" per match, best first: 0-based vertices of A and B, and the
// votes (bilateral maps) or the descriptor distance (geodesic maps).

#include <cstdio>
#include <string>

#include "cli.hpp"

namespace bm = bilateral_map;

static const char* const usage =
    "usage: bilateral_match A B [--features N] [--top F] [--region path|fuzzy]\n"
    "                       [--method bilateral|geodesic] [--scale S] [--threads N] [--repair]\n"
    "\n"
    "Matches the feature points of mesh A to those of mesh B and prints one line per match,\n"
    "best first: 'va vb score' (0-based vertices; score = votes for bilateral maps, the L1\n"
    "descriptor distance for geodesic maps).\n"
    "\n"
    "  --features N   farthest-point samples on each shape (default 50)\n"
    "  --top F        print the best fraction F of the matches (default 0.5)\n"
    "  --region R     bilateral map region: path (default) or fuzzy\n"
    "  --method M     bilateral (default: voting over pairs of maps) or geodesic (single-point\n"
    "                 baseline: nearest geodesic map)\n"
    "  --scale S      geodesic map radius as a fraction of the largest distance (default 0.6)\n"
    "  --bins B --theta T --tau T   descriptor parameters (defaults 20, 0.3, 0.3)\n"
    "  --threads N    worker threads (default 1; 0: all)\n"
    "  --repair       drop faces on non-manifold edges and weld coincident vertices\n"
    "  -o, --output F write the matches to F instead of standard output\n";

int main(int argc, char** argv) {
  std::vector<std::string> meshes;
  std::size_t features = 50;
  double top = 0.5;
  cli::Method method;
  bm::BatchOptions batch;
  bool repair = false;
  std::string output;
  auto bad = [](const std::string& message) {
    std::fprintf(stderr, "bilateral_match: %s (see --help)\n", message.c_str());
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
    } else if (arg == "--features") {
      if (!value() || !cli::parse_size(v, features) || features < 2) return bad("--features needs an integer >= 2");
    } else if (arg == "--top") {
      if (!value() || !cli::parse_number(v, top) || !(top > 0 && top <= 1)) return bad("--top needs a fraction in (0, 1]");
    } else if (arg == "--region") {
      if (!value() || (v != "path" && v != "fuzzy")) return bad("--region is path or fuzzy");
      method.options.region = v == "path" ? bm::Region::path : bm::Region::fuzzy;
    } else if (arg == "--method") {
      if (!value() || (v != "bilateral" && v != "geodesic")) return bad("--method is bilateral or geodesic");
      method.geodesic = v == "geodesic";
    } else if (arg == "--scale") {
      if (!value() || !cli::parse_number(v, method.scale) || !(method.scale > 0)) return bad("--scale needs a number > 0");
    } else if (arg == "--bins") {
      if (!value() || !cli::parse_size(v, method.options.bins) || method.options.bins < 1) return bad("--bins needs an integer >= 1");
    } else if (arg == "--theta") {
      if (!value() || !cli::parse_number(v, method.options.theta) || !(method.options.theta > 0)) return bad("--theta needs a number > 0");
    } else if (arg == "--tau") {
      if (!value() || !cli::parse_number(v, method.options.tau) || !(method.options.tau > 0)) return bad("--tau needs a number > 0");
    } else if (arg == "--threads") {
      std::size_t t = 0;
      if (!value() || !cli::parse_size(v, t) || t > 1024) return bad("--threads needs an integer from 0 to 1024");
      batch.threads = static_cast<unsigned>(t);
    } else if (arg == "--repair") {
      repair = true;
    } else if (arg == "-o" || arg == "--output") {
      if (!value()) return bad("-o needs a file name");
      output = v;
    } else if (!arg.empty() && arg[0] == '-') {
      return bad("unknown option " + arg);
    } else {
      meshes.push_back(arg);
    }
  }
  if (meshes.size() != 2) return bad("give exactly two meshes, A and B");
  cli::MeshD mesh[2];
  cli::Maps maps[2];
  for (int s = 0; s < 2; ++s) {
    if (!cli::load_mesh(meshes[static_cast<std::size_t>(s)], repair, "bilateral_match", mesh[s])) return 1;
    auto fields = bm::farthest_point_fields(mesh[s], features, bm::SamplingOptions{-1, batch});
    if (!fields) {
      std::fprintf(stderr, "bilateral_match: %s: %s\n", meshes[static_cast<std::size_t>(s)].c_str(), fields.status().message().c_str());
      return 1;
    }
    bm::BatchOptions with_progress = batch;
    with_progress.progress = cli::progress_line("bilateral_match: maps of " + meshes[static_cast<std::size_t>(s)]);
    auto described = cli::describe(mesh[s], *fields, method, with_progress);
    if (!described) {
      std::fprintf(stderr, "bilateral_match: %s\n", described.status().message().c_str());
      return 1;
    }
    maps[s] = std::move(*described);
  }
  auto matches = cli::correspond(maps[0], maps[1], method, batch);
  if (!matches) {
    std::fprintf(stderr, "bilateral_match: %s\n", matches.status().message().c_str());
    return 1;
  }
  std::FILE* out = cli::open_output(output, "bilateral_match");
  if (!out) return 1;
  const std::size_t count = cli::top_count(matches->size(), top);
  for (std::size_t k = 0; k < count; ++k) {
    const auto& m = (*matches)[k];
    if (method.geodesic) {
      std::fprintf(out, "%u %u %.9g\n", m.a, m.b, m.distance);
    } else {
      std::fprintf(out, "%u %u %zu\n", m.a, m.b, m.votes);
    }
  }
  const bool written = std::fflush(out) == 0 && (out == stdout || std::fclose(out) == 0);
  if (!written) std::fprintf(stderr, "bilateral_match: writing the matches failed\n");
  return written ? 0 : 1;
}
