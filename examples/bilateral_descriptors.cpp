// bilateral_descriptors: prints the bilateral map of every ordered pair of feature points.
//
//   bilateral_descriptors [MESH] [--points i,j,k | --features N] [--bins 20] [--theta 0.3]
//                         [--region path|fuzzy] [--tau 0.3] [--threads T] [--repair]
//
// One line per ordered pair: "p q h1 ... hb" (%.9g), or "p q" alone where the map is
// undefined (p = q, q unreachable, empty region). Without MESH it runs on a built-in shape.

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cli.hpp"

namespace bm = bilateral_map;

static const char* const usage =
    "usage: bilateral_descriptors [MESH] [--points i,j,k | --features N] [--bins B]\n"
    "                             [--theta T] [--region path|fuzzy] [--tau T] [--threads N] [--repair]\n"
    "\n"
    "Prints the bilateral map (van Kaick et al. 2013) of every ordered pair of feature points,\n"
    "one line 'p q h1 ... hb' per pair (0-based vertices), or 'p q' where the map is undefined.\n"
    "MESH is OFF, OBJ or PLY (ASCII or binary little-endian); without it, a built-in shape.\n"
    "\n"
    "  --points i,j,k   the feature points (0-based vertex ids)\n"
    "  --features N     N geodesic farthest-point samples instead (default 50)\n"
    "  --bins B         bins per map (default 20)\n"
    "  --theta T        path region width relative to d(p,q) (default 0.3)\n"
    "  --region R       path (default) or fuzzy\n"
    "  --tau T          fuzzy region threshold relative to d(p,q) (default 0.3)\n"
    "  --threads N      worker threads (default 1; 0: all hardware threads)\n"
    "  --repair         drop faces on non-manifold edges and weld coincident vertices\n"
    "  -o, --output F   write the maps to F instead of standard output\n";

int main(int argc, char** argv) {
  std::string path;
  std::vector<std::uint32_t> points;
  std::size_t features = 50;
  bm::DescriptorOptions options;
  bm::BatchOptions batch;
  bool repair = false;
  std::string output;
  auto bad = [](const std::string& message) {
    std::fprintf(stderr, "bilateral_descriptors: %s (see --help)\n", message.c_str());
    return 2;
  };
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&](std::string& out) {
      if (a + 1 >= argc) return false;
      out = argv[++a];
      return true;
    };
    std::string v;
    if (arg == "-h" || arg == "--help") {
      std::fputs(usage, stdout);
      return 0;
    } else if (arg == "--points") {
      if (!value(v) || !cli::parse_list(v, points)) return bad("--points needs a list like 3,17,42");
    } else if (arg == "--features") {
      if (!value(v) || !cli::parse_size(v, features) || features < 2) return bad("--features needs an integer >= 2");
    } else if (arg == "--bins") {
      if (!value(v) || !cli::parse_size(v, options.bins) || options.bins < 1) return bad("--bins needs an integer >= 1");
    } else if (arg == "--theta") {
      if (!value(v) || !cli::parse_number(v, options.theta) || !(options.theta > 0)) return bad("--theta needs a number > 0");
    } else if (arg == "--tau") {
      if (!value(v) || !cli::parse_number(v, options.tau) || !(options.tau > 0)) return bad("--tau needs a number > 0");
    } else if (arg == "--region") {
      if (!value(v) || (v != "path" && v != "fuzzy")) return bad("--region is path or fuzzy");
      options.region = v == "path" ? bm::Region::path : bm::Region::fuzzy;
    } else if (arg == "--threads") {
      std::size_t t = 0;
      if (!value(v) || !cli::parse_size(v, t) || t > 1024) return bad("--threads needs an integer from 0 to 1024");
      batch.threads = static_cast<unsigned>(t);
    } else if (arg == "--repair") {
      repair = true;
    } else if (arg == "-o" || arg == "--output") {
      if (!value(output)) return bad("-o needs a file name");
    } else if (!arg.empty() && arg[0] == '-') {
      return bad("unknown option " + arg);
    } else if (path.empty()) {
      path = arg;
    } else {
      return bad("more than one mesh given");
    }
  }
  cli::MeshD mesh;
  if (!cli::load_mesh(path, repair, "bilateral_descriptors", mesh)) return 1;
  bm::Result<bm::GeodesicFields<double, std::uint32_t>> fields =
      points.empty() ? bm::farthest_point_fields(mesh, features, bm::SamplingOptions{-1, batch})
                     : bm::geodesic_fields(mesh, points, batch);
  if (!fields) {
    std::fprintf(stderr, "bilateral_descriptors: %s\n", fields.status().message().c_str());
    return 1;
  }
  if (points.empty()) points = fields->sources;
  batch.progress = cli::progress_line("bilateral_descriptors: maps");
  auto maps = bm::bilateral_maps(mesh, *fields, options, batch);
  if (!maps) {
    std::fprintf(stderr, "bilateral_descriptors: %s\n", maps.status().message().c_str());
    return 1;
  }
  std::FILE* out = cli::open_output(output, "bilateral_descriptors");
  if (!out) return 1;
  std::string line;
  char number[32];
  for (std::size_t k = 0; k < maps->descriptor_count(); ++k) {
    const auto [i, j] = maps->pair_of(k);
    line = std::to_string(points[i]) + " " + std::to_string(points[j]);
    if (maps->states[k] == bm::MapState::defined) {
      for (std::size_t b = 0; b < maps->bins; ++b) {
        std::snprintf(number, sizeof number, " %.9g", maps->descriptor(k)[b]);
        line += number;
      }
    }
    line += '\n';
    std::fputs(line.c_str(), out);
  }
  const bool written = std::fflush(out) == 0 && (out == stdout || std::fclose(out) == 0);
  if (!written) std::fprintf(stderr, "bilateral_descriptors: writing the maps failed\n");
  return written ? 0 : 1;
}
