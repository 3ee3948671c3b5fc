// On SCAPE (when the dataset sits beside the checkout): a pair that match() once mapped turned
// half around comes out right. mesh014 -> mesh068: the 70-sample candidate (0.233) loses to its
// rival (0.302), a half-turned body whose regional rival stays at 0.304, while the candidate's
// own regional rival is right (0.049): match() makes that one too (docs/evaluation.md). And
// mesh042 -> mesh028, which every candidate and rival turns half around (0.298), comes out right
// by the flip of B's fourth eigenfunction (MatchOptions::spectral_flips: 0.026), while mesh050 ->
// mesh055, whose flip keeps the curvature better and is nearer the mirror (0.228), keeps its
// right map (0.051): the bilateral maps agree with it better. Exits 1 on a failed check, naming
// it.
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

namespace {

// match() from SCAPE's mesh `from` to mesh `to` with the defaults, as the tool runs them, and
// its mean error; false when a mesh cannot be read or the call fails.
bool matched(const std::string& dir, const char* from, const char* to,
             bm::Correspondence<double, std::uint32_t>& out, double& error) {
  MeshD a, b;
  if (!cli::load_mesh(dir + from + ".off", cli::Loading{}, "scape_match", a) ||
      !cli::load_mesh(dir + to + ".off", cli::Loading{}, "scape_match", b))
    return false;
  bm::MatchOptions options;
  options.execution.threads = 2;
  auto c = bm::match(a, b, options);
  if (!c) return std::fprintf(stderr, "%s\n", c.status().message().c_str()), false;
  // SCAPE's vertex v is the same point on every pose.
  std::vector<std::uint32_t> same(a.vertex_count());
  std::iota(same.begin(), same.end(), std::uint32_t{0});
  error = pair_error(b, c->dense, same, same, 50);
  std::printf("%s -> %s: mean error %.3f, rival %d, regional rival %d, spectral flip %zu\n", from,
              to, error, c->rival, c->regional_rival, c->spectral_flip);
  out = std::move(*c);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: scape_match DIR\n"), 2;
  const std::string dir = std::string(argv[1]) + "/";
  bm::Correspondence<double, std::uint32_t> c;
  double error = 1;
  if (!matched(dir, "mesh014", "mesh068", c, error)) return 1;
  const bool regional = error < 0.1 && c.regional_rival && !c.low_confidence;
  std::printf("%s: mesh014 -> mesh068 is mapped right, by a regional rival, unflagged\n",
              regional ? "ok" : "FAILED");
  if (!matched(dir, "mesh042", "mesh028", c, error)) return 1;
  const bool flipped = error < 0.1 && c.spectral_flip == 3 && !c.low_confidence;
  std::printf(
      "%s: mesh042 -> mesh028 is mapped right, by the flip of B's fourth eigenfunction, "
      "unflagged\n",
      flipped ? "ok" : "FAILED");
  if (!matched(dir, "mesh050", "mesh055", c, error)) return 1;
  const bool unflipped = error < 0.1 && c.spectral_flip == 0;
  std::printf("%s: mesh050 -> mesh055 keeps its right map, not its flip\n",
              unflipped ? "ok" : "FAILED");
  return regional && flipped && unflipped ? 0 : 1;
}
