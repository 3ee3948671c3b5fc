// bilateral_distances: the distance field of one vertex, as the library measures it.
//
//   bilateral_distances MESH --source V [--graph edges|unfolded|strips] [--repair]
//                       [--bridge-holes S] [-o FILE]
//
// Prints one line "v d" per vertex, in vertex order (0-based; %.9g, "inf" for a vertex the
// source cannot reach).

#include <cmath>
#include <cstdio>
#include <string>

#include "cli.hpp"

namespace bm = bilateral_map;

static const char* const usage =
    "usage: bilateral_distances MESH --source V [--graph edges|unfolded|strips] [--repair]\n"
    "                           [--bridge-holes S] [-o F]\n"
    "\n"
    "Prints the geodesic distance from vertex V to every vertex, one line 'v d' per vertex in\n"
    "vertex order (0-based), with 'inf' where V cannot reach.\n"
    "\n"
    "  --source V     the source vertex (0-based)\n"
    "  --graph G      edges (default: shortest paths along the mesh edges), unfolded (plus the\n"
    "                 one-ring unfolded arcs) or strips (plus straight segments across strips of\n"
    "                 up to 3 edges); docs/conventions.md, Distances\n"
    "  --repair       drop faces on non-manifold edges and weld coincident vertices\n"
    "  --bridge-holes S  paths cross holes whose rim is shorter than S sqrt(area) and lies\n"
    "                 across the surface (BuildOptions::bridge_holes; default 0: none)\n"
    "  -o, --output F write the distances to F instead of standard output\n";

int main(int argc, char** argv) {
  std::string path, output;
  std::size_t source = 0;
  bool has_source = false;
  cli::Loading loading;
  cli::Arguments args(argc, argv, "bilateral_distances");
  while (args.next()) {
    cli::Flag flag = args.loading(loading);
    if (flag == cli::Flag::other) flag = args.output(output);
    if (flag == cli::Flag::bad) return 2;
    if (flag == cli::Flag::taken) continue;
    if (args.help(usage)) return 0;
    if (args.is("--source")) {
      if (!args.size_value(source) || source > 0xfffffffeu)
        return args.usage_error("--source needs a vertex number");
      has_source = true;
    } else if (args.is_option()) {
      return args.usage_error("unknown option " + args.current());
    } else if (path.empty()) {
      path = args.current();
    } else {
      return args.usage_error("more than one mesh given");
    }
  }
  if (path.empty()) return args.usage_error("give a mesh");
  if (!has_source) return args.usage_error("give --source V");
  cli::MeshD mesh;
  if (!cli::load_mesh(path, loading, "bilateral_distances", mesh)) return 1;
  auto distances =
      bm::geodesic_distances(mesh, std::vector<std::uint32_t>{static_cast<std::uint32_t>(source)});
  if (!distances) {
    std::fprintf(stderr, "bilateral_distances: %s\n", distances.status().message().c_str());
    return 1;
  }
  std::FILE* out = cli::open_output(output, "bilateral_distances");
  if (!out) return 1;
  for (std::size_t v = 0; v < distances->size(); ++v) {
    const double d = (*distances)[v];
    if (std::isfinite(d)) {
      std::fprintf(out, "%zu %.9g\n", v, d);
    } else {
      std::fprintf(out, "%zu inf\n", v);
    }
  }
  const bool written = std::fflush(out) == 0 && (out == stdout || std::fclose(out) == 0);
  if (!written) std::fprintf(stderr, "bilateral_distances: writing the distances failed\n");
  return written ? 0 : 1;
}
