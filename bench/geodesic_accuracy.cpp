// geodesic_accuracy: the library's distances on each graph (BuildOptions::graph) against
// exact polyhedral geodesics from CGAL's Surface_mesh_shortest_path (Debian libcgal-dev;
// benchmarks only, never a dependency of the header or the tests).
//
//   geodesic_accuracy [--sources 3] [--reps 5] MESH...
//
// Per mesh and graph: the arcs per edge, the mean, p95 and max relative error over the
// vertices (d_graph - d_exact) / d_exact for each of the first `sources` farthest-point
// samples, and the median time of one single-source Dijkstra; graphs interleaved.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "cli.hpp"

namespace bm = bilateral_map;

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using ShortestPath =
    CGAL::Surface_mesh_shortest_path<CGAL::Surface_mesh_shortest_path_traits<Kernel, SurfaceMesh>>;

struct Level {
  const char* name;
  bm::Graph graph;
  std::size_t depth;
};

// Exact distances from `source` to every vertex, on the faces as the library oriented them.
std::vector<double> exact_distances(const cli::MeshD& mesh, std::uint32_t source) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vertex(mesh.vertex_count());
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    const auto p = mesh.position(v);
    vertex[v] = sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2]));
  }
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const auto t = mesh.face_vertices(f);
    if (sm.add_face(vertex[t[0]], vertex[t[1]], vertex[t[2]]) == SurfaceMesh::null_face()) {
      std::fprintf(stderr, "geodesic_accuracy: CGAL refused face %zu\n", f);
      std::exit(1);
    }
  }
  ShortestPath paths(sm);
  paths.add_source_point(vertex[source]);
  paths.build_sequence_tree();
  std::vector<double> out(mesh.vertex_count());
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v)
    out[v] = paths.shortest_distance_to_source_points(vertex[v]).first;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t sources = 3, reps = 5;
  std::vector<std::string> paths;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--sources" && a + 1 < argc) {
      if (!cli::parse_size(argv[++a], sources) || sources == 0) return 2;
    } else if (arg == "--reps" && a + 1 < argc) {
      if (!cli::parse_size(argv[++a], reps) || reps == 0) return 2;
    } else {
      paths.push_back(arg);
    }
  }
  const std::vector<Level> levels = {{"edges", bm::Graph::edges, 0},
                                     {"unfolded", bm::Graph::unfolded, 1},
                                     {"strips 3", bm::Graph::strips, 3},
                                     {"strips 5", bm::Graph::strips, 5},
                                     {"strips 7", bm::Graph::strips, 7}};
  std::printf(
      "| mesh | graph | arcs / edges | mean | p95 | max | one Dijkstra (ms) "
      "|\n|---|---|---|---|---|---|---|\n");
  for (const auto& path : paths) {
    mesh_io::ReadResult read = mesh_io::read_mesh(path);
    if (!read.ok) {
      std::fprintf(stderr, "geodesic_accuracy: %s\n", read.error.c_str());
      return 1;
    }
    const mesh_io::MeshData& d = read.mesh;
    std::vector<cli::MeshD> meshes;
    for (const Level& level : levels) {
      bm::BuildOptions options;
      options.non_manifold = bm::NonManifoldPolicy::drop_faces;
      options.graph = level.graph;
      if (level.depth >= 2) options.strip_depth = level.depth;
      auto mesh = cli::MeshD::build_strided(d.positions.data(), d.vertex_count(), 24,
                                            d.triangles.data(), d.triangles.size(), options);
      if (!mesh) {
        std::fprintf(stderr, "geodesic_accuracy: %s: %s\n", path.c_str(),
                     mesh.status().message().c_str());
        return 1;
      }
      meshes.push_back(std::move(*mesh));
    }
    auto samples = bm::farthest_point_fields(meshes[0], sources);
    if (!samples) return 1;
    std::vector<std::vector<double>> errors(levels.size());
    for (const std::uint32_t s : samples->sources) {
      const std::vector<double> exact = exact_distances(meshes[0], s);
      for (std::size_t l = 0; l < levels.size(); ++l) {
        auto ours = bm::geodesic_distances(meshes[l], std::vector<std::uint32_t>{s});
        for (std::size_t v = 0; v < exact.size(); ++v) {
          if (!(exact[v] > 0) || !std::isfinite((*ours)[v])) continue;
          errors[l].push_back(((*ours)[v] - exact[v]) / exact[v]);
        }
      }
    }
    // Single-source Dijkstra, the levels interleaved rep by rep.
    std::vector<std::vector<double>> ms(levels.size());
    for (std::size_t r = 0; r < reps; ++r) {
      for (std::size_t l = 0; l < levels.size(); ++l) {
        bm::GeodesicSolver<double, std::uint32_t> solver(meshes[l]);
        const auto start = std::chrono::steady_clock::now();
        for (const std::uint32_t s : samples->sources) (void)solver.run(s);
        ms[l].push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count() /
            static_cast<double>(samples->size()));
      }
    }
    const std::string name = path.substr(path.find_last_of('/') + 1);
    for (std::size_t l = 0; l < levels.size(); ++l) {
      std::vector<double> e = errors[l];
      std::sort(e.begin(), e.end());
      double mean = 0;
      for (double x : e) mean += x / static_cast<double>(e.size());
      std::sort(ms[l].begin(), ms[l].end());
      const double arcs =
          static_cast<double>(meshes[l].edge_count() + meshes[l].report().unfolded_arcs) /
          static_cast<double>(meshes[l].edge_count());
      std::printf("| %s | %s | %.2f | %.2f%% | %.2f%% | %.2f%% | %.2f |\n", name.c_str(),
                  levels[l].name, arcs, 100 * mean, 100 * e[e.size() * 95 / 100], 100 * e.back(),
                  ms[l][ms[l].size() / 2]);
    }
    std::fflush(stdout);
  }
  return 0;
}
