// On SCAPE (when the dataset sits beside the checkout): a pair that match() once mapped turned
// half around comes out right. mesh014 -> mesh068: the 70-sample candidate (0.233) loses to its
// rival (0.302), a half-turned body whose regional rival stays at 0.304, while the candidate's
// own regional rival is right (0.049): match() makes that one too (docs/evaluation.md). Exits 1
// on a failed check, naming it.
//   scape_match DIR

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cli.hpp"

#ifdef BILATERAL_MAP_USE_INSTANCES
#include "instances.hpp"
#endif

namespace bm = bilateral_map;
using MeshD = cli::MeshD;

namespace {

// The mean normalised geodesic error at every 50th vertex of A (SCAPE's vertex v is the same
// point on every pose; unmatched counts 1), by the edge graph's distances on B.
double mean_error(const MeshD& b, const bm::DenseCorrespondence<double, std::uint32_t>& map) {
  const double unit = std::sqrt(static_cast<double>(b.total_area()));
  double sum = 0;
  std::size_t count = 0;
  for (std::uint32_t v = 0; v < map.image.size(); v += 50, ++count) {
    if (map.image[v] == map.unmatched) {
      sum += 1;
      continue;
    }
    auto d = bm::geodesic_distances(b, std::vector<std::uint32_t>{v});
    if (!d) std::fprintf(stderr, "%s\n", d.status().message().c_str()), std::exit(2);
    sum += std::min(1.0, static_cast<double>((*d)[map.image[v]]) / unit);
  }
  return sum / static_cast<double>(count);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: scape_match DIR\n"), 2;
  const std::string dir = std::string(argv[1]) + "/";
  MeshD a, b;
  if (!cli::load_mesh(dir + "mesh014.off", cli::Loading{}, "scape_match", a) ||
      !cli::load_mesh(dir + "mesh068.off", cli::Loading{}, "scape_match", b))
    return 2;
  bm::MatchOptions options;  // the defaults, as the tool runs them
  options.execution.threads = 2;
  auto c = bm::match(a, b, options);
  if (!c) return std::fprintf(stderr, "%s\n", c.status().message().c_str()), 1;
  const double error = mean_error(b, c->dense);
  std::printf("mesh014 -> mesh068: mean error %.3f, rival %d, regional rival %d\n", error, c->rival,
              c->regional_rival);
  const bool ok = error < 0.1 && c->regional_rival && !c->low_confidence;
  std::printf("%s: mesh014 -> mesh068 is mapped right, by a regional rival, unflagged\n",
              ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
