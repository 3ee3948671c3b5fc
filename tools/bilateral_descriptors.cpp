// bilateral_descriptors: prints the bilateral map of every ordered pair of feature points.
//
//   bilateral_descriptors [MESH] [--points i,j,k | --features N] [--bins 20] [--theta 0.3]
//                         [--region path|fuzzy] [--tau 0.3] [--sides 1] [--across 1]
//                         [--threads T] [--graph edges|unfolded|strips] [--repair]
//                         [--bridge-holes S]
//
// One line per ordered pair: "p q h1 ... hn" (%.9g, n = bins x sides x across), or "p q"
// alone where the map is undefined (p = q, q unreachable, empty region). The default is the
// paper's layout; --sides 2 --across 2 is the oriented one. Without MESH it runs on a
// built-in shape.

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cli.hpp"

namespace bm = bilateral_map;

static const char* const usage =
    "usage: bilateral_descriptors [MESH] [--points i,j,k | --features N] [--bins B]\n"
    "                             [--theta T] [--region path|fuzzy] [--tau T] [--sides S]\n"
    "                             [--across A] [--threads N] [--graph edges|unfolded|strips]\n"
    "                             [--repair]\n"
    "\n"
    "Prints the bilateral map (van Kaick et al. 2013) of every ordered pair of feature points,\n"
    "one line 'p q h1 ... hn' per pair (0-based vertices; n = B x S x A values), or 'p q' where\n"
    "the map is undefined.\n"
    "MESH is OFF, OBJ or PLY (ASCII or binary little-endian); without it, a built-in shape.\n"
    "\n"
    "  --points i,j,k   the feature points (0-based vertex ids)\n"
    "  --features N     N geodesic farthest-point samples instead (default 50)\n"
    "  --bins B         bins per map (default 20)\n"
    "  --theta T        path region width relative to d(p,q) (default 0.3)\n"
    "  --region R       path (default) or fuzzy\n"
    "  --tau T          fuzzy region threshold relative to d(p,q) (default 0.3)\n"
    "  --sides S        1 (default, the paper's maps) or 2: left and right of the path p->q\n"
    "  --across A       bins of distance to the path (default 1); 2 with --sides 2 is the\n"
    "                   recommended oriented layout. Value of bin (along a, side s, across c):\n"
    "                   h[((a * S) + s) * A + c]\n"
    "  --threads N      worker threads (default 1; 0: all hardware threads)\n"
    "  --graph G        distances on the mesh edges (default), or with unfolded arcs: unfolded\n"
    "                   (one ring) or strips (up to 3 edges crossed)\n"
    "  --repair         drop faces on non-manifold edges and weld coincident vertices\n"
    "  --bridge-holes S  distances cross holes whose rim is shorter than S sqrt(area) and\n"
    "                   lies across the surface (BuildOptions::bridge_holes; default 0: none)\n"
    "  --exact          print %.17g, which reads back as the same double, instead of %.9g\n"
    "  -o, --output F   write the maps to F instead of standard output\n";

int main(int argc, char** argv) {
  std::string path;
  std::vector<std::uint32_t> points;
  std::size_t features = 50;
  bm::MapOptions options;
  bm::Execution batch;
  cli::Loading loading;
  std::string output;
  bool exact = false;
  cli::Arguments args(argc, argv, "bilateral_descriptors");
  while (args.next()) {
    cli::Flag flag = args.map_layout(options);
    if (flag == cli::Flag::other) flag = args.threads(batch);
    if (flag == cli::Flag::other) flag = args.output(output);
    if (flag == cli::Flag::other) flag = args.loading(loading);
    if (flag == cli::Flag::other) flag = args.features(features);
    if (flag == cli::Flag::bad) return 2;
    if (flag == cli::Flag::taken) continue;
    std::string v;
    if (args.help(usage)) return 0;
    if (args.is("--points")) {
      if (!args.value(v) || !cli::parse_list(v, points))
        return args.usage_error("--points needs a list like 3,17,42");
    } else if (args.is("--exact")) {
      exact = true;
    } else if (args.is_option()) {
      return args.usage_error("unknown option " + args.current());
    } else if (path.empty()) {
      path = args.current();
    } else {
      return args.usage_error("more than one mesh given");
    }
  }
  cli::MeshD mesh;
  if (!cli::load_mesh(path, loading, "bilateral_descriptors", mesh)) return 1;
  bm::Result<bm::GeodesicFields<double, std::uint32_t>> fields =
      points.empty() ? bm::farthest_point_fields(mesh, features, bm::SamplingOptions{}, batch)
                     : bm::geodesic_fields(mesh, points, batch);
  if (!fields) {
    std::fprintf(stderr, "bilateral_descriptors: %s\n", fields.status().message().c_str());
    return 1;
  }
  if (points.empty()) points = fields->sources;
  batch.progress = cli::progress_line("bilateral_descriptors: maps");
  auto maps = bm::bilateral_maps(mesh, *fields, options, nullptr, batch);
  if (!maps) {
    std::fprintf(stderr, "bilateral_descriptors: %s\n", maps.status().message().c_str());
    return 1;
  }
  std::FILE* out = cli::open_output(output, "bilateral_descriptors");
  if (!out) return 1;
  std::string line;
  char number[32];
  for (std::size_t k = 0; k < maps->map_count(); ++k) {
    const auto [i, j] = maps->pair_of(k);
    line = std::to_string(points[i]) + " " + std::to_string(points[j]);
    if (maps->states[k] == bm::MapState::defined) {
      for (std::size_t b = 0; b < maps->values_per_map(); ++b) {
        std::snprintf(number, sizeof number, exact ? " %.17g" : " %.9g", maps->map(k)[b]);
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
