// On SCAPE (when the dataset sits beside the checkout): a pair that match() once mapped turned
// half around comes out right. mesh014 -> mesh068: the 70-sample candidate (0.233) loses to its
// rival (0.302), a half-turned body whose regional rival stays at 0.304, while the candidate's
// own regional rival is right (0.049): match() makes that one too (docs/evaluation.md). Exits 1
// on a failed check, naming it.
//   scape_match DIR

#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "cli.hpp"
#include "pair_error.hpp"

#ifdef BILATERAL_MAP_USE_INSTANCES
#include "instances.hpp"
#endif

namespace bm = bilateral_map;
using MeshD = cli::MeshD;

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
  // SCAPE's vertex v is the same point on every pose.
  std::vector<std::uint32_t> same(a.vertex_count());
  std::iota(same.begin(), same.end(), std::uint32_t{0});
  const double error = pair_error(b, c->dense, same, same, 50);
  std::printf("mesh014 -> mesh068: mean error %.3f, rival %d, regional rival %d\n", error, c->rival,
              c->regional_rival);
  const bool ok = error < 0.1 && c->regional_rival && !c->low_confidence;
  std::printf("%s: mesh014 -> mesh068 is mapped right, by a regional rival, unflagged\n",
              ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
