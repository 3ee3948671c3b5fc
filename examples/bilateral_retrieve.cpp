// bilateral_retrieve: ranks a collection of shapes against each other (paper Section 4.2).
//
//   bilateral_retrieve [--points 20] [--region path|fuzzy] [--sides 1 --across 1] [--threads N]
//                      [--graph edges|unfolded|strips] [--repair] MESH...
//
// For each mesh given, prints one line: its path, then every other path in increasing set
// distance (eq. 5) between their signatures (the bilateral maps of `points` samples).

#include <cstdio>
#include <string>

#include "cli.hpp"
#include "svg.hpp"

namespace bm = bilateral_map;

static const char* const usage =
    "usage: bilateral_retrieve [--points N] [--region path|fuzzy] [--sides S] [--across A]\n"
    "                          [--threads N] [--graph edges|unfolded|strips] [--repair] MESH...\n"
    "\n"
    "Prints, for each mesh given, one line: the mesh's path followed by all the other paths in\n"
    "increasing distance. A shape's signature is the set of bilateral maps of its N farthest-\n"
    "point samples (default 20, so 380 maps); two signatures are compared by eq. (5) of the\n"
    "paper (sum of nearest-map L1 distances, both ways).\n"
    "\n"
    "  --sides S --across A   signature map layout (default 1 and 1: the paper's; 2 and 2 is\n"
    "                   the oriented layout)\n"
    "  -o, --output F   write the rankings to F instead of standard output\n"
    "  --svg F          also draw the first --svg-rows queries (default 6) with their first five\n"
    "                   results; a green frame marks a result of the query's class (the letters\n"
    "                   of a file name before its first digit)\n";

int main(int argc, char** argv) {
  std::vector<std::string> paths;
  std::size_t points = 20;
  bm::DescriptorOptions options;
  bm::BatchOptions batch;
  cli::Loading loading;
  std::string output, picture;
  std::size_t rows = 6;
  cli::Arguments args(argc, argv, "bilateral_retrieve");
  while (args.next()) {
    cli::Flag flag = args.region(options);
    if (flag == cli::Flag::other && (args.is("--sides") || args.is("--across"))) flag = args.descriptor(options);
    if (flag == cli::Flag::other) flag = args.threads(batch);
    if (flag == cli::Flag::other) flag = args.output(output);
    if (flag == cli::Flag::other) flag = args.loading(loading);
    if (flag == cli::Flag::bad) return 2;
    if (flag == cli::Flag::taken) continue;
    if (args.is("-h") || args.is("--help")) {
      std::fputs(usage, stdout);
      return 0;
    } else if (args.is("--points")) {
      if (!args.size_value(points) || points < 2) return args.usage_error("--points needs an integer >= 2");
    } else if (args.is("--svg")) {
      if (!args.value(picture)) return args.usage_error("--svg needs a file name");
    } else if (args.is("--svg-rows")) {
      if (!args.size_value(rows) || rows < 1) return args.usage_error("--svg-rows needs an integer >= 1");
    } else if (args.is_option()) {
      return args.usage_error("unknown option " + args.current());
    } else {
      paths.push_back(args.current());
    }
  }
  if (paths.size() < 2) return args.usage_error("give at least two meshes");
  std::vector<cli::Maps> signatures;
  std::vector<mesh_io::MeshData> thumbnails;
  for (const auto& path : paths) {
    cli::MeshD mesh;
    mesh_io::MeshData data;
    if (!cli::load_mesh(path, loading, "bilateral_retrieve", mesh, &data)) return 1;
    if (!picture.empty()) thumbnails.push_back(svg::simplify(data, 28));
    auto signature = bm::retrieval_signature(mesh, points, options, batch);
    if (!signature) {
      std::fprintf(stderr, "bilateral_retrieve: %s: %s\n", path.c_str(), signature.status().message().c_str());
      return 1;
    }
    signatures.push_back(std::move(*signature));
  }
  std::FILE* out = cli::open_output(output, "bilateral_retrieve");
  if (!out) return 1;
  auto class_of = [](const std::string& path) {
    const std::string name = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
    return name.substr(0, name.find_first_of("0123456789."));
  };
  auto base_name = [](const std::string& path) { return path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1); };
  const std::size_t drawn = std::min(rows, paths.size());
  svg::Canvas canvas(6 * 150 + 40, 40 + 170 * static_cast<double>(drawn));
  canvas.text(470, 24, "Retrieval by eq. (5) over 380 bilateral maps: each query, then its first five results", 15, "middle", true);
  for (std::size_t q = 0; q < paths.size(); ++q) {
    auto ranked = bm::rank_collection(signatures[q], signatures, batch);
    if (!ranked) {
      std::fprintf(stderr, "bilateral_retrieve: %s\n", ranked.status().message().c_str());
      return 1;
    }
    std::string line = paths[q];
    std::vector<std::size_t> results;
    for (const auto& [c, d] : *ranked) {
      if (c != q) {
        line += " " + paths[c];
        results.push_back(c);
      }
    }
    std::fprintf(out, "%s\n", line.c_str());
    if (picture.empty() || q >= drawn) continue;
    const double y = 40 + 170 * static_cast<double>(q);
    for (std::size_t k = 0; k < 6 && k <= results.size(); ++k) {
      const std::size_t shape = k == 0 ? q : results[k - 1];
      const double x = 20 + 150 * static_cast<double>(k) + (k > 0 ? 20 : 0);
      if (k > 0) canvas.rect(x, y, 140, 150, {-1, -1, -1}, class_of(paths[shape]) == class_of(paths[q]) ? svg::Color{0.1, 0.7, 0.2} : svg::Color{0.85, 0.2, 0.2});
      canvas.mesh(thumbnails[shape], {}, svg::View(thumbnails[shape], x + 5, y + 5, 130, 125, 0.6, -1.35), true);
      canvas.text(x + 70, y + 146, (k == 0 ? "query: " : std::to_string(k) + ". ") + base_name(paths[shape]), 11, "middle", k == 0);
    }
  }
  if (!picture.empty() && !canvas.save(picture)) {
    std::fprintf(stderr, "bilateral_retrieve: %s: cannot write the picture\n", picture.c_str());
    return 1;
  }
  const bool written = std::fflush(out) == 0 && (out == stdout || std::fclose(out) == 0);
  if (!written) std::fprintf(stderr, "bilateral_retrieve: writing the rankings failed\n");
  return written ? 0 : 1;
}
