// dense_scale: the dense step and the whole matching pipeline against the vertex count.
//
//   dense_scale A B [--levels 2] [--reps 3] [--threads 2] [--write DIR] [--proxy-faces N]
//
// A and B are two poses with the same vertex ids (SCAPE meshes: mesh000.off mesh001.off), so
// vertex v of A is vertex v of B, and each is subdivided (each triangle into four at jittered
// edge midpoints, up to --levels times: 12.5K, 50K, 200K vertices from SCAPE). At each level,
// interleaved over --reps: the pipeline of `bilateral_match A B --dense` on --threads (fields of 50
// farthest points, oriented maps, consistent correspondence, dense_correspondence), each stage
// timed. Prints the medians, the dense map's mean error (geodesic on B / sqrt(area), every 50th
// vertex of the unsubdivided mesh, unmatched as 1: the subdivision keeps those vertices first,
// while the midpoints of two meshes triangulated differently, as SCAPE's poses are, are not the
// same points) and the fitted exponent of the dense step and of the whole (least squares of log
// time against log vertices). --write saves each level's meshes as DIR/a_LEVEL.off and
// DIR/b_LEVEL.off, for timing the tool (with --reps 0, only that).
// --proxy-faces N runs the sparse stage on proxies of about N faces (support/proxy.hpp, as
// bilateral_match does; needs meshoptimizer) for meshes above N faces, and the dense map as
// bilateral_match makes it from them (proxy::dense_map: the refinement rounds tried on the
// proxies first).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli.hpp"
#include "proxy.hpp"
#include "shapes.hpp"
#include "stats.hpp"

namespace bm = bilateral_map;

namespace {

struct Times {
  std::vector<double> proxy, fields, maps, matching, dense, total;
  double error = 0;
  std::size_t vertices = 0;
};

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// One run of the pipeline; false (with a message) when a stage fails.
bool run(const mesh_io::MeshData& da, const mesh_io::MeshData& db, unsigned threads, Times& times,
         bool score, std::uint32_t scored, std::size_t proxy_faces) {
  const auto start = std::chrono::steady_clock::now();
  auto a = cli::MeshD::build_strided(da.positions.data(), da.vertex_count(), 24,
                                     da.triangles.data(), da.triangles.size());
  auto b = cli::MeshD::build_strided(db.positions.data(), db.vertex_count(), 24,
                                     db.triangles.data(), db.triangles.size());
  if (!a || !b) return std::fprintf(stderr, "dense_scale: a mesh does not build\n"), false;
  bm::Execution batch;
  batch.threads = threads;
  // The sparse stage on the proxies (bilateral_match's --proxy-faces) or the full meshes.
  auto t = std::chrono::steady_clock::now();
  proxy::Library proxies[2];
  const cli::MeshD* full[2] = {&*a, &*b};
  const cli::MeshD* sparse[2] = {&*a, &*b};
  proxy::Proxy simplified[2];
  bool made[2] = {false, false};
  for (int s = 0; s < 2; ++s) {
    const mesh_io::MeshData& data = s == 0 ? da : db;
    made[s] = proxy_faces > 0 && data.triangles.size() / 3 > proxy_faces &&
              proxy::simplify(data, proxy_faces, simplified[s]);
  }
  const bool through = made[0] || made[1];  // then both go through proxies (one its own)
  for (int s = 0; s < 2 && through; ++s) {
    auto chosen =
        proxy::library_proxy(*full[s], made[s] ? &simplified[s] : nullptr, cli::Loading{});
    if (!chosen) return std::fprintf(stderr, "dense_scale: a proxy does not build\n"), false;
    proxies[s] = std::move(*chosen);
  }
  for (int s = 0; s < 2 && through; ++s) sparse[s] = &proxies[s].mesh;
  times.proxy.push_back(seconds(t));
  t = std::chrono::steady_clock::now();
  auto fa = bm::farthest_point_fields(*sparse[0], 50, bm::SamplingOptions{}, batch);
  auto fb = bm::farthest_point_fields(*sparse[1], 50, bm::SamplingOptions{}, batch);
  if (!fa || !fb) return std::fprintf(stderr, "dense_scale: fields failed\n"), false;
  times.fields.push_back(seconds(t));
  t = std::chrono::steady_clock::now();
  auto ma = bm::bilateral_maps(*sparse[0], *fa, bm::MapOptions::oriented(), nullptr, batch);
  auto mb = bm::bilateral_maps(*sparse[1], *fb, bm::MapOptions::oriented(), nullptr, batch);
  if (!ma || !mb) return std::fprintf(stderr, "dense_scale: maps failed\n"), false;
  times.maps.push_back(seconds(t));
  t = std::chrono::steady_clock::now();
  auto found = bm::consistent_correspondence(*ma, *fa, *mb, *fb, {}, batch);
  if (!found) return std::fprintf(stderr, "dense_scale: matching failed\n"), false;
  times.matching.push_back(seconds(t));
  t = std::chrono::steady_clock::now();
  auto map = proxy::dense_map(*a, *b, through ? &proxies[0] : nullptr,
                              through ? &proxies[1] : nullptr, *found, bm::DenseOptions{}, batch);
  if (!map) {
    std::fprintf(stderr, "dense_scale: %s\n", map.status().message().c_str());
    return false;
  }
  times.dense.push_back(seconds(t));
  times.total.push_back(seconds(start));
  times.vertices = a->vertex_count();
  if (score) {
    bm::GeodesicSolver<double, std::uint32_t> solver(*b);
    double sum = 0;
    std::size_t count = 0;
    for (std::uint32_t v = 0; v < scored; v += 50, ++count) {
      if (map->image[v] == map->unmatched) {
        sum += 1;
        continue;
      }
      if (!solver.run(v)) return false;
      sum += solver.distance_id(map->image[v]) / std::sqrt(b->total_area());
    }
    times.error = sum / static_cast<double>(count);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: dense_scale A B [--levels 2] [--reps 3] [--threads 2] "
                 "[--write DIR]\n");
    return 2;
  }
  int levels = 2, reps = 3;
  std::size_t proxy_faces = 0;
  unsigned threads = 2;
  std::string write;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--levels")
      levels = std::atoi(argv[i + 1]);
    else if (flag == "--reps")
      reps = std::atoi(argv[i + 1]);
    else if (flag == "--threads")
      threads = static_cast<unsigned>(std::atoi(argv[i + 1]));
    else if (flag == "--write")
      write = argv[i + 1];
    else if (flag == "--proxy-faces")
      proxy_faces = std::stoul(argv[i + 1]);
    else
      return std::fprintf(stderr, "dense_scale: unknown flag %s\n", flag.c_str()), 2;
  }
  auto a = mesh_io::read_mesh(argv[1]), b = mesh_io::read_mesh(argv[2]);
  if (!a.ok || !b.ok) return std::fprintf(stderr, "dense_scale: cannot read the meshes\n"), 1;
  std::vector<mesh_io::MeshData> as{a.mesh}, bs{b.mesh};
  for (int level = 1; level <= levels; ++level) {
    as.push_back(shapes::subdivide(as.back(), 0.02));
    bs.push_back(shapes::subdivide(bs.back(), 0.02));
  }
  if (!write.empty()) {
    for (std::size_t level = 0; level < as.size(); ++level) {
      if (!mesh_io::write_off(write + "/a_" + std::to_string(level) + ".off", as[level]) ||
          !mesh_io::write_off(write + "/b_" + std::to_string(level) + ".off", bs[level]))
        return std::fprintf(stderr, "dense_scale: cannot write to %s\n", write.c_str()), 1;
    }
  }
  if (reps <= 0) return 0;  // --reps 0: the meshes only (--write)
  std::vector<Times> times(as.size());
  for (int rep = 0; rep < reps; ++rep) {
    for (std::size_t level = 0; level < as.size(); ++level) {
      if (!run(as[level], bs[level], threads, times[level], rep == 0,
               static_cast<std::uint32_t>(a.mesh.vertex_count()), proxy_faces))
        return 1;
    }
  }
  if (proxy_faces > 0 && !proxy::available())
    std::fprintf(stderr, "dense_scale: built without meshoptimizer: no proxies\n");
  std::printf(
      "| vertices | proxy | fields | maps | consistent | dense | whole | dense error |\n"
      "|---|---|---|---|---|---|---|---|\n");
  std::vector<double> n, dense, total;
  for (const Times& t : times) {
    std::printf("| %zu | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.3f |\n", t.vertices,
                stats::median(t.proxy), stats::median(t.fields), stats::median(t.maps),
                stats::median(t.matching), stats::median(t.dense), stats::median(t.total), t.error);
    n.push_back(static_cast<double>(t.vertices));
    dense.push_back(stats::median(t.dense));
    total.push_back(stats::median(t.total));
  }
  std::printf("| fitted exponent | | | | | | %.2f | %.2f | |\n", stats::fitted_exponent(n, dense),
              stats::fitted_exponent(n, total));
  return 0;
}
