// dense_resolution: the dense map of dataset pairs against the resolution, scored with the
// dataset's ground truth.
//
//   dense_resolution [--data ../shared/data/tosca5k] [--every 36] [--levels 0,2,3]
//                    [--threads 2] [--points 100] [--direct] [--original-proxy] [--exact]
//
// For every k-th test pair (A, B), both shapes are subdivided L times for each level L (each
// triangle into four at edge midpoints moved by a seeded jitter of 2% of their edge, so that
// shortest paths do not tie; the original vertices come first, so the ground truth carries
// over: 5K, 20K, 80K, 320K, 1.3M vertices on tosca5k). Each level runs the pipeline of
// `bilateral_match A B --dense --threads N` from the meshes in memory: proxies of 20,000 faces
// for the sparse stage (support/proxy.hpp, when the build has meshoptimizer), fields of 50
// farthest points, oriented maps, consistent correspondence, and proxy::dense_map (--direct:
// dense_correspondence on the full meshes from the lifted matches, as the tool did before).
// --original-proxy: the sparse stage on the unsubdivided shapes instead (a proxy whose vertices
// are exactly the first vertices of every level), to tell what the simplifier's proxies cost
// from what the resolution does to the dense step. --exact: DenseOptions' Search::exact (every
// vertex of A against all of B: slow past 20K vertices).
// The error of a scored ground-truth point (--points per shape, evenly spaced) is the geodesic
// distance on B at that level (edge graph) from the image of A's point to B's, / sqrt(area B);
// "flips" also accepts B's symmetric point; unmatched points count as 1. Levels run in
// increasing order, so the peak resident memory after a level is that of its largest pair.
// Prints, per level: vertices (mean of A's), seconds (median over the pairs: sparse stage,
// dense step, whole), peak memory, mean error and mean error with flips.

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "dataset.hpp"
#include "proxy.hpp"
#include "shapes.hpp"
#include "stats.hpp"

namespace bm = bilateral_map;

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double peak_megabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

// The graph distance on `mesh` from `from` to `to`: a search bounded at twice the last bound
// until it settles `to`, so a small error costs a small disc, not the whole mesh.
double distance_between(bm::GeodesicSolver<double, std::uint32_t>& solver, std::uint32_t from,
                        std::uint32_t to, double start) {
  double bound = start;
  solver.run_ids(&from, 1, bound);
  while (!solver.is_settled(to)) {
    if (solver.settled().size() >= solver.mesh().vertex_count())
      return std::numeric_limits<double>::infinity();
    bound *= 2;
    solver.extend(bound);
  }
  return solver.distance_id(to);
}

struct Run {
  double sparse = 0, dense = 0, whole = 0;
  std::string map;  // the map's landmarks, agreement, rounds and share turned over
  std::vector<double> plain, flipped;
  std::size_t unmatched = 0;  // scored points without an image
};

// One pair at one level: the tool's pipeline, then the scoring. False (with a message) on a
// failure.
bool run(const mesh_io::MeshData& da, const mesh_io::MeshData& db, const dataset::Shape& sa,
         const dataset::Shape& sb, std::size_t points, unsigned threads, bool direct,
         bool original_proxy, bool exact, Run& out) {
  const auto start = std::chrono::steady_clock::now();
  const cli::Loading loading;
  auto a =
      cli::MeshD::build_strided(da.positions.data(), da.vertex_count(), 24, da.triangles.data(),
                                da.triangles.size(), loading.build_options());
  auto b =
      cli::MeshD::build_strided(db.positions.data(), db.vertex_count(), 24, db.triangles.data(),
                                db.triangles.size(), loading.build_options());
  if (!a || !b) return std::fprintf(stderr, "dense_resolution: a mesh does not build\n"), false;
  bm::Execution batch;
  batch.threads = threads;
  const cli::MeshD* full[2] = {&*a, &*b};
  proxy::Library proxies[2];
  const cli::MeshD* sparse[2] = {full[0], full[1]};
  proxy::Proxy simplified[2];
  bool made[2] = {false, false};
  for (int s = 0; s < 2; ++s) {
    const mesh_io::MeshData& data = s == 0 ? da : db;
    const dataset::Shape& shape = s == 0 ? sa : sb;
    if (original_proxy && data.vertex_count() > shape.data.vertex_count()) {
      simplified[s] = {shape.data, proxy::identity(shape.data.vertex_count())};
      made[s] = true;
    } else {
      made[s] = data.triangles.size() / 3 > 20000 && proxy::simplify(data, 20000, simplified[s]);
    }
  }
  const bool through = made[0] || made[1];  // then both go through proxies (one its own)
  for (int s = 0; s < 2 && through; ++s) {
    auto chosen = proxy::library_proxy(*full[s], made[s] ? &simplified[s] : nullptr, loading);
    if (!chosen) return std::fprintf(stderr, "dense_resolution: a proxy does not build\n"), false;
    proxies[s] = std::move(*chosen);
  }
  for (int s = 0; s < 2 && through; ++s) sparse[s] = &proxies[s].mesh;
  auto fa = bm::farthest_point_fields(*sparse[0], 50, bm::SamplingOptions{}, batch);
  auto fb = bm::farthest_point_fields(*sparse[1], 50, bm::SamplingOptions{}, batch);
  if (!fa || !fb) return std::fprintf(stderr, "dense_resolution: fields failed\n"), false;
  auto ma = bm::bilateral_maps(*sparse[0], *fa, bm::MapOptions::oriented(), nullptr, batch);
  auto mb = bm::bilateral_maps(*sparse[1], *fb, bm::MapOptions::oriented(), nullptr, batch);
  if (!ma || !mb) return std::fprintf(stderr, "dense_resolution: maps failed\n"), false;
  auto matches = bm::consistent_correspondence(*ma, *fa, *mb, *fb, {}, batch);
  if (!matches) return std::fprintf(stderr, "dense_resolution: matching failed\n"), false;
  out.sparse = seconds(start);
  const auto dense_start = std::chrono::steady_clock::now();
  bm::DenseOptions options;
  if (exact) options.search = bm::Search::exact;
  bm::Result<proxy::Dense> map = bm::Status(bm::Error::invalid_argument, "not made");
  if (direct && through) {
    auto lifted = bm::lift_matches(*matches, proxies[0], *a, proxies[1], *b);
    map = lifted ? bm::dense_correspondence(*a, *b, *lifted, options, batch)
                 : bm::Result<proxy::Dense>(lifted.status());
  } else {
    map = proxy::dense_map(*a, *b, through ? &proxies[0] : nullptr, through ? &proxies[1] : nullptr,
                           *matches, options, batch);
  }
  if (!map) {
    std::fprintf(stderr, "dense_resolution: %s\n", map.status().message().c_str());
    return false;
  }
  out.dense = seconds(dense_start);
  out.whole = seconds(start);
  char line[160];
  std::snprintf(line, sizeof line, "landmarks %zu, agreed %zu/%zu, rounds %zu, turned %.2f%s",
                map->landmarks.size(), map->agreed, map->offered, map->rounds,
                static_cast<double>(map->turned_over),
                map->low_confidence ? ", low-confidence" : "");
  out.map = line;
  // Scoring: the original vertices keep their ids, so the ground truth holds at every level.
  bm::GeodesicSolver<double, std::uint32_t> solver(*b);
  const double sqrt_area = std::sqrt(static_cast<double>(b->total_area()));
  const std::size_t step = std::max<std::size_t>(1, sa.truth.size() / points);
  for (std::size_t g = 0; g < sa.truth.size(); g += step) {
    const std::uint32_t image = map->image[sa.truth[g]];
    double plain = 1, flipped = 1;
    out.unmatched += image == proxy::Dense::unmatched;
    if (image != proxy::Dense::unmatched) {
      plain =
          std::min(1.0, distance_between(solver, sb.truth[g], image, 0.02 * sqrt_area) / sqrt_area);
      flipped =
          sb.symmetric.empty()
              ? plain
              : std::min(plain, distance_between(solver, sb.symmetric[g], image, 0.02 * sqrt_area) /
                                    sqrt_area);
    }
    out.plain.push_back(plain);
    out.flipped.push_back(flipped);
  }
  return true;
}

double mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

}  // namespace

int main(int argc, char** argv) {
  std::string data_dir = "../shared/data/tosca5k", level_list = "0,2,3";
  std::size_t every = 36, points = 100;
  unsigned threads = 2;
  bool direct = false, original_proxy = false, exact = false;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    const bool has_value = i + 1 < argc;
    if (flag == "--direct") {
      direct = true;
    } else if (flag == "--exact") {
      exact = true;
    } else if (flag == "--original-proxy") {
      original_proxy = true;
    } else if (flag == "--data" && has_value) {
      data_dir = argv[++i];
    } else if (flag == "--every" && has_value) {
      every = std::max<std::size_t>(1, std::stoul(argv[++i]));
    } else if (flag == "--levels" && has_value) {
      level_list = argv[++i];
    } else if (flag == "--threads" && has_value) {
      threads = static_cast<unsigned>(std::max(1, std::atoi(argv[++i])));
    } else if (flag == "--points" && has_value) {
      points = std::max<std::size_t>(1, std::stoul(argv[++i]));
    } else {
      std::fprintf(stderr,
                   "usage: dense_resolution [--data DIR] [--every K] [--levels 0,2,3] "
                   "[--threads N] [--points P] [--direct] [--original-proxy] [--exact]\n");
      return 2;
    }
  }
  std::vector<int> levels;
  std::stringstream list(level_list);
  for (std::string item; std::getline(list, item, ',');) levels.push_back(std::stoi(item));
  std::sort(levels.begin(), levels.end());
  if (!proxy::available())
    std::fprintf(stderr, "dense_resolution: built without meshoptimizer: no proxies\n");
  dataset::Dataset data;
  if (!dataset::load(data_dir, every, threads, "dense_resolution", data)) return 1;
  std::printf("%zu pairs of %s (every %zu-th), %zu points scored per pair, %s%s\n\n",
              data.pairs.size(), data.name.c_str(), every, points,
              direct ? "--direct (dense map on the full meshes from the lifted matches)"
                     : "proxy::dense_map",
              original_proxy ? ", the unsubdivided shapes as proxies" : "");
  std::printf(
      "| level | vertices | sparse (s) | dense (s) | whole (s) | peak memory (MB) | mean error | "
      "mean error, flips |\n|---|---|---|---|---|---|---|---|\n");
  for (const int level : levels) {
    std::vector<double> sparse, dense, whole, plain, flipped;
    double vertices = 0;
    for (const auto& [name_a, name_b] : data.pairs) {
      const dataset::Shape &sa = data.shapes.at(name_a), &sb = data.shapes.at(name_b);
      mesh_io::MeshData da = sa.data, db = sb.data;
      for (int l = 0; l < level; ++l) {
        da = shapes::subdivide(da, 0.02);
        db = shapes::subdivide(db, 0.02);
      }
      vertices += static_cast<double>(da.vertex_count());
      Run r;
      if (!run(da, db, sa, sb, points, threads, direct, original_proxy, exact, r)) {
        std::fprintf(stderr, "dense_resolution: %s -> %s at level %d failed\n", name_a.c_str(),
                     name_b.c_str(), level);
        return 1;
      }
      std::fprintf(stderr,
                   "level %d %s -> %s: %.2f s, error %.3f (flips %.3f), %zu unmatched; %s\n", level,
                   name_a.c_str(), name_b.c_str(), r.whole, mean(r.plain), mean(r.flipped),
                   r.unmatched, r.map.c_str());
      sparse.push_back(r.sparse);
      dense.push_back(r.dense);
      whole.push_back(r.whole);
      plain.insert(plain.end(), r.plain.begin(), r.plain.end());
      flipped.insert(flipped.end(), r.flipped.begin(), r.flipped.end());
    }
    std::printf("| %d | %.0f | %.2f | %.2f | %.2f | %.0f | %.3f | %.3f |\n", level,
                vertices / static_cast<double>(data.pairs.size()), stats::median(sparse),
                stats::median(dense), stats::median(whole), peak_megabytes(), mean(plain),
                mean(flipped));
    std::fflush(stdout);
  }
  return 0;
}
