// bench: the performance figures of docs/performance.md. Medians over repetitions; every ratio
// compares measurements interleaved rep by rep in the same run, because these machines are
// noisy.
//
//   bench [--data ../shared/data] [--reps 5] [--max-faces 640000] [--skip-memory] [--skip-threads]
//         [--only-layout] [--only-graphs] [--only-scaling] [--only-order]
//
// 1. single-source Dijkstra, ours against Boost Graph's dijkstra_shortest_paths on the same
//    graph and weights (adjacency_list and compressed_sparse_row_graph);
// 2. all 2,450 maps of 50 farthest-point samples (sampling included), path and fuzzy regions,
//    on TOSCA cat0 subdivided 1->4 up to --max-faces and on SCAPE mesh000 (25K faces), with
//    the fitted exponent of time against faces, the naive whole-mesh-per-pair baseline
//    (support/reference.hpp), sampling and maps timed apart, and the speed-up of 2 threads;
// 3. voting for 2,450 x 2,450 maps and one retrieval distance (380 x 380 maps);
// 4. peak memory of 100 features on the largest mesh, in a child process;
// 5. the oriented layout (MapOptions::oriented()) against the paper's on SCAPE: all
//    pairs, the maps alone and voting, interleaved (--only-layout runs just this);
// 6. the graphs (BuildOptions::graph: edges, unfolded, strips) on SCAPE: one Dijkstra and all
//    pairs, path and fuzzy regions, interleaved (--only-graphs runs just this);
// 7. time against faces on exact and on jittered subdivisions (--only-scaling runs just this);
// 8. the path job in the meshes' own vertex order and in breadth-first order (--only-order).

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/property_map/property_map.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "cli.hpp"
#include "partial.hpp"
#include "shapes.hpp"
#include "stats.hpp"
#include "reference.hpp"

namespace bm = bilateral_map;

namespace {

using Job = std::function<void()>;

// Runs the jobs in turn, rep by rep (a, b, c, a, b, c, ...), and returns each one's median.
// The speed of these shared machines drifts by a quarter within minutes; interleaving lets
// the drift slow every job alike, so ratios between them stay fair.
std::vector<double> interleaved_medians(int reps, const std::vector<Job>& jobs) {
  std::vector<std::vector<double>> times(jobs.size());
  for (int r = 0; r < reps; ++r) {
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      const auto start = std::chrono::steady_clock::now();
      jobs[k]();
      times[k].push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count());
    }
  }
  std::vector<double> medians;
  for (auto& t : times) {
    std::sort(t.begin(), t.end());
    medians.push_back(t[t.size() / 2]);
  }
  return medians;
}

double median_ms(int reps, const Job& work) { return interleaved_medians(reps, {work})[0]; }

cli::MeshD build(const mesh_io::MeshData& d, bm::Graph graph = bm::Graph::edges) {
  bm::BuildOptions options = partial::build_options();
  options.graph = graph;
  auto m = cli::MeshD::build_strided(d.positions.data(), d.vertex_count(), 24, d.triangles.data(),
                                     d.triangles.size(), options);
  if (!m) {
    std::fprintf(stderr, "bench: %s\n", m.status().message().c_str());
    std::exit(1);
  }
  return std::move(*m);
}

struct Sized {
  std::string name;
  mesh_io::MeshData data;
  cli::MeshD mesh;
};

void dijkstra_vs_boost(const Sized& s, int reps) {
  using Weight = boost::property<boost::edge_weight_t, double>;
  using List = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS,
                                     boost::no_property, Weight>;
  using Csr = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, Weight>;
  const cli::MeshD& mesh = s.mesh;
  const std::size_t n = mesh.vertex_count();
  List list(n);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> arcs;
  std::vector<double> arc_weights;
  for (std::uint32_t v = 0; v < n; ++v) {
    for (auto* a = mesh.arcs_begin(v); a != mesh.arcs_end(v); ++a) {
      if (v < a->to) boost::add_edge(v, a->to, a->length, list);
      arcs.push_back({v, a->to});
      arc_weights.push_back(a->length);
    }
  }
  Csr csr(boost::edges_are_sorted, arcs.begin(), arcs.end(), arc_weights.begin(), n);
  std::vector<double> dist(n);
  std::vector<std::size_t> pred(n);
  const std::uint32_t sources[] = {0, static_cast<std::uint32_t>(n / 3),
                                   static_cast<std::uint32_t>(2 * n / 3)};
  bm::GeodesicSolver<double, std::uint32_t> solver(mesh);
  std::size_t round = 0;
  auto ours = [&] { solver.run_ids(&sources[round++ % 3], 1, bm::detail::infinity<double>()); };
  auto list_dist =
      boost::make_iterator_property_map(dist.begin(), boost::get(boost::vertex_index, list));
  auto list_pred =
      boost::make_iterator_property_map(pred.begin(), boost::get(boost::vertex_index, list));
  auto csr_dist =
      boost::make_iterator_property_map(dist.begin(), boost::get(boost::vertex_index, csr));
  auto csr_pred =
      boost::make_iterator_property_map(pred.begin(), boost::get(boost::vertex_index, csr));
  auto with_list = [&] {
    boost::dijkstra_shortest_paths(list, sources[round++ % 3],
                                   boost::predecessor_map(list_pred).distance_map(list_dist));
  };
  auto with_csr = [&] {
    boost::dijkstra_shortest_paths(csr, sources[round++ % 3],
                                   boost::predecessor_map(csr_pred).distance_map(csr_dist));
  };
  // Interleaved, so that both see the same machine state.
  std::vector<double> t_ours, t_list, t_csr;
  for (int r = 0; r < reps; ++r) {
    t_ours.push_back(median_ms(3, ours));
    t_list.push_back(median_ms(3, with_list));
    t_csr.push_back(median_ms(3, with_csr));
  }
  for (auto* t : {&t_ours, &t_list, &t_csr}) std::sort(t->begin(), t->end());
  const double a = t_ours[t_ours.size() / 2], b = t_list[t_list.size() / 2],
               c = t_csr[t_csr.size() / 2];
  // Same distances?
  solver.run_ids(&sources[0], 1, bm::detail::infinity<double>());
  boost::dijkstra_shortest_paths(csr, sources[0],
                                 boost::predecessor_map(csr_pred).distance_map(csr_dist));
  double worst = 0;
  for (std::uint32_t v = 0; v < n; ++v)
    worst = std::max(worst, std::abs(solver.distance_id(v) - dist[v]));
  std::printf("| %s | %zu | %.2f | %.2f | %.2f | %.2f | %.2f | %.1g |\n", s.name.c_str(),
              mesh.face_count(), a, b, c, a / b, a / c, worst);
}

bm::MapOptions region_options(bm::Region region) {
  bm::MapOptions options;
  options.region = region;
  return options;
}

// The whole job: 50 farthest-point samples with their fields, then all 2,450 maps.
Job all_pairs(const cli::MeshD& mesh, const bm::MapOptions& options, unsigned threads = 1) {
  return [&mesh, options, threads] {
    const bm::Execution batch{threads, {}};
    auto fields = bm::farthest_point_fields(mesh, 50, bm::SamplingOptions{}, batch);
    if (!fields || !bm::bilateral_maps(mesh, *fields, options, nullptr, batch)) std::exit(1);
  };
}
Job all_pairs(const cli::MeshD& mesh, bm::Region region, unsigned threads = 1) {
  return all_pairs(mesh, region_options(region), threads);
}

// The two stages apart. Sampling is sequential by nature: each sample needs the previous
// fields; the maps of all pairs run from fixed fields.
Job sampling(const cli::MeshD& mesh) {
  return [&mesh] {
    if (!bm::farthest_point_fields(mesh, 50)) std::exit(1);
  };
}

Job maps_only(const cli::MeshD& mesh, const cli::Fields& fields, const bm::MapOptions& options,
              unsigned threads = 1) {
  return [&mesh, &fields, options, threads] {
    if (!bm::bilateral_maps(mesh, fields, options, nullptr, bm::Execution{threads, {}}))
      std::exit(1);
  };
}
Job maps_only(const cli::MeshD& mesh, const cli::Fields& fields, bm::Region region,
              unsigned threads = 1) {
  return maps_only(mesh, fields, region_options(region), threads);
}

// The straightforward implementation: for every ordered pair, a full multi-source Dijkstra
// from the path (path region) and a sweep over every face. Sampling is the library's.
Job naive_all_pairs(const Sized& s, const reference::Graph& graph, bm::Region region) {
  return [&s, &graph, region] {
    const bool fuzzy = region == bm::Region::fuzzy;
    auto fields = bm::farthest_point_fields(s.mesh, 50);
    std::vector<reference::Field> f(fields->size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::size_t nv = s.mesh.vertex_count();
      f[i].distance.assign(fields->distances(i), fields->distances(i) + nv);
      f[i].predecessor.assign(
          fields->predecessor.begin() + static_cast<std::ptrdiff_t>(i * nv),
          fields->predecessor.begin() + static_cast<std::ptrdiff_t>((i + 1) * nv));
    }
    reference::Layout layout;
    layout.fuzzy = fuzzy;
    double sink = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      for (std::size_t j = 0; j < f.size(); ++j) {
        if (i == j) continue;
        const auto h =
            reference::pair_map(graph, f[i], f[j], fields->sources[i], fields->sources[j], layout);
        if (!h.empty()) sink += h[0];
      }
    if (sink < 0) std::exit(1);
  };
}

// The oriented layout's cost against the paper's, every figure interleaved with its peers:
// the preset (theta 0.5), and the same split at the paper's theta 0.3.
void layout_costs(const Sized& s, const cli::MeshD& other, int reps) {
  const bm::MapOptions paper = bm::MapOptions::paper(), oriented = bm::MapOptions::oriented();
  bm::MapOptions narrow = oriented;
  narrow.theta = paper.theta;
  std::printf(
      "\n## Oriented layout (20 x 2 x 2) against the paper's (20 bins), %s, path region (ms, "
      "median of %d, interleaved)\n\n",
      s.name.c_str(), reps);
  const auto fields = bm::farthest_point_fields(s.mesh, 50);
  const auto other_fields = bm::farthest_point_fields(other, 50);
  const auto t = interleaved_medians(
      reps, {all_pairs(s.mesh, paper), all_pairs(s.mesh, narrow), all_pairs(s.mesh, oriented),
             maps_only(s.mesh, *fields, paper), maps_only(s.mesh, *fields, narrow),
             maps_only(s.mesh, *fields, oriented)});
  const auto pa = bm::bilateral_maps(s.mesh, *fields, paper),
             pb = bm::bilateral_maps(other, *other_fields, paper);
  const auto oa = bm::bilateral_maps(s.mesh, *fields, oriented),
             ob = bm::bilateral_maps(other, *other_fields, oriented);
  const auto v = interleaved_medians(reps, {[&] { (void)bm::vote_correspondence(*pa, *pb); },
                                            [&] { (void)bm::vote_correspondence(*oa, *ob); }});
  std::printf(
      "| what | paper (theta 0.3) | oriented, theta 0.3 | ratio | oriented() (theta 0.5) | ratio "
      "|\n|---|---|---|---|---|---|\n");
  std::printf("| all 2,450 maps, sampling included | %.0f | %.0f | %.2f | %.0f | %.2f |\n", t[0],
              t[1], t[1] / t[0], t[2], t[2] / t[0]);
  std::printf("| the maps alone | %.0f | %.0f | %.2f | %.0f | %.2f |\n", t[3], t[4], t[4] / t[3],
              t[5], t[5] / t[3]);
  std::printf("| voting, 2,450 x 2,450 maps (against mesh001) | %.1f | | | %.1f | %.2f |\n", v[0],
              v[1], v[1] / v[0]);
}

// What each graph costs: single-source Dijkstra (3 sources in turn) and the whole all-pairs
// job, path and fuzzy, every figure interleaved with the same figure on the other graphs.
void graph_costs(const Sized& s, int reps) {
  const bm::Graph graphs[] = {bm::Graph::edges, bm::Graph::unfolded, bm::Graph::strips};
  const char* names[] = {"edges", "unfolded", "strips (depth 3)"};
  std::vector<cli::MeshD> meshes;
  for (const bm::Graph graph : graphs) meshes.push_back(build(s.data, graph));
  std::vector<bm::GeodesicSolver<double, std::uint32_t>> solvers;
  for (const auto& m : meshes) solvers.emplace_back(m);
  const std::uint32_t n = static_cast<std::uint32_t>(s.mesh.vertex_count());
  const std::uint32_t sources[] = {0, n / 3, 2 * n / 3};
  std::vector<Job> dijkstra, path_jobs, fuzzy_jobs;
  for (auto& solver : solvers) {
    dijkstra.push_back([&solver, &sources] {
      for (const std::uint32_t source : sources) {
        solver.run_ids(&source, 1, std::numeric_limits<double>::infinity());
      }
    });
  }
  for (const auto& m : meshes) path_jobs.push_back(all_pairs(m, bm::Region::path));
  for (const auto& m : meshes) fuzzy_jobs.push_back(all_pairs(m, bm::Region::fuzzy));
  const auto d = interleaved_medians(reps * 3, dijkstra);
  const auto p = interleaved_medians(reps, path_jobs);
  const auto f = interleaved_medians(reps, fuzzy_jobs);
  std::printf(
      "\n## Graphs, %s (ms, medians, each column interleaved across the graphs)\n\n"
      "| graph | arcs | 3 single-source Dijkstra runs | all pairs, path region | ratio | all "
      "pairs, fuzzy region | ratio |\n|---|---|---|---|---|---|---|\n",
      s.name.c_str());
  for (std::size_t g = 0; g < meshes.size(); ++g) {
    const std::size_t arcs =
        static_cast<std::size_t>(meshes[g].arcs_end(n - 1) - meshes[g].arcs_begin(0));
    std::printf("| %s | %zu | %.2f | %.0f | %.2f | %.0f | %.2f |\n", names[g], arcs, d[g], p[g],
                p[g] / p[0], f[g], f[g] / f[0]);
  }
}

// Time against faces on two families of cat0 subdivided 1 -> 4 (exact midpoints, and
// midpoints jittered by 2% of their edge), with the fitted exponent of each, and how many
// vertices the path job settles per pair (sampling included) relative to the vertex count.
void scaling(const mesh_io::MeshData& cat0, std::size_t max_faces, int reps) {
  std::printf(
      "\n## Time against faces: exact and jittered midpoints (ms, median of %d, interleaved)\n\n"
      "| faces | exact: path | exact: fuzzy | jittered: path | jittered: fuzzy |\n"
      "|---|---|---|---|---|\n",
      reps);
  mesh_io::MeshData exact = cat0, jittered = cat0;
  std::vector<double> faces, t[4];
  while (exact.triangles.size() / 3 <= max_faces) {
    const cli::MeshD a = build(exact), b = build(jittered);
    const auto m = interleaved_medians(
        reps, {all_pairs(a, bm::Region::path), all_pairs(a, bm::Region::fuzzy),
               all_pairs(b, bm::Region::path), all_pairs(b, bm::Region::fuzzy)});
    faces.push_back(static_cast<double>(a.face_count()));
    for (int k = 0; k < 4; ++k) t[k].push_back(m[static_cast<std::size_t>(k)]);
    std::printf("| %zu | %.0f | %.0f | %.0f | %.0f |\n", a.face_count(), m[0], m[1], m[2], m[3]);
    std::fflush(stdout);
    exact = shapes::subdivide(exact);
    jittered = shapes::subdivide(jittered, 0.02);
  }
  std::printf("| fitted exponent | %.2f | %.2f | %.2f | %.2f |\n",
              stats::fitted_exponent(faces, t[0]), stats::fitted_exponent(faces, t[1]),
              stats::fitted_exponent(faces, t[2]), stats::fitted_exponent(faces, t[3]));
}

// The same mesh with its vertices renumbered breadth-first (neighbours get near numbers) and
// its faces sorted by their lowest new vertex: what a locality renumbering inside the library
// would give the searches.
mesh_io::MeshData breadth_first_order(const mesh_io::MeshData& m) {
  const std::size_t n = m.vertex_count();
  std::vector<std::vector<std::uint32_t>> neighbours(n);
  for (std::size_t f = 0; f < m.triangles.size(); f += 3) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t a = m.triangles[f + k], b = m.triangles[f + (k + 1) % 3];
      neighbours[a].push_back(b);
      neighbours[b].push_back(a);
    }
  }
  const std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> rank(n, none), order;
  for (std::uint32_t start = 0; start < n; ++start) {
    if (rank[start] != none) continue;
    rank[start] = static_cast<std::uint32_t>(order.size());
    order.push_back(start);
    for (std::size_t head = order.size() - 1; head < order.size(); ++head) {
      for (const std::uint32_t u : neighbours[order[head]]) {
        if (rank[u] != none) continue;
        rank[u] = static_cast<std::uint32_t>(order.size());
        order.push_back(u);
      }
    }
  }
  mesh_io::MeshData out = m;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < 3; ++k) out.positions[3 * i + k] = m.positions[3 * order[i] + k];
  std::vector<std::size_t> faces(m.triangles.size() / 3);
  std::iota(faces.begin(), faces.end(), std::size_t{0});
  auto lowest = [&](std::size_t f) {
    return std::min(
        {rank[m.triangles[3 * f]], rank[m.triangles[3 * f + 1]], rank[m.triangles[3 * f + 2]]});
  };
  std::stable_sort(faces.begin(), faces.end(),
                   [&](std::size_t a, std::size_t b) { return lowest(a) < lowest(b); });
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k)
      out.triangles[3 * i + k] = rank[m.triangles[3 * faces[i] + k]];
  return out;
}

// The path job on each subdivision level in its own order and in breadth-first order.
void locality(const std::vector<Sized>& sizes, int reps) {
  std::printf(
      "\n## Vertex order: own against breadth-first (ms, all pairs, path region, median of %d, "
      "interleaved)\n\n| faces | own order | breadth-first | ratio |\n|---|---|---|---|\n",
      reps);
  for (const Sized& s : sizes) {
    const cli::MeshD renumbered = build(breadth_first_order(s.data));
    const auto m = interleaved_medians(
        reps, {all_pairs(s.mesh, bm::Region::path), all_pairs(renumbered, bm::Region::path)});
    std::printf("| %zu | %.0f | %.0f | %.2f |\n", s.mesh.face_count(), m[0], m[1], m[1] / m[0]);
    std::fflush(stdout);
  }
}

long peak_rss_kb_of_child(const std::function<void()>& work) {
  const pid_t pid = fork();
  if (pid == 0) {
    work();
    _exit(0);
  }
  int status = 0;
  struct rusage usage {};
  wait4(pid, &status, 0, &usage);
  return usage.ru_maxrss;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = "../shared/data";
  int reps = 5;
  std::size_t max_faces = 640000;
  bool memory = true, threads = true, only_threads_memory = false, only_layout = false,
       only_graphs = false, only_scaling = false, only_order = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    std::size_t v = 0;
    if (arg == "--data" && a + 1 < argc)
      data = argv[++a];
    else if (arg == "--reps" && a + 1 < argc && cli::parse_size(argv[++a], v) && v > 0)
      reps = static_cast<int>(v);
    else if (arg == "--max-faces" && a + 1 < argc && cli::parse_size(argv[++a], v))
      max_faces = v;
    else if (arg == "--skip-memory")
      memory = false;
    else if (arg == "--skip-threads")
      threads = false;
    else if (arg == "--only-threads-memory")
      only_threads_memory = true;
    else if (arg == "--only-layout")
      only_layout = true;
    else if (arg == "--only-graphs")
      only_graphs = true;
    else if (arg == "--only-scaling")
      only_scaling = true;
    else if (arg == "--only-order")
      only_order = true;
    else {
      std::fprintf(stderr,
                   "usage: bench [--data DIR] [--reps N] [--max-faces N] [--skip-memory] "
                   "[--skip-threads] [--only-threads-memory]"
                   " [--only-layout] [--only-graphs] [--only-scaling] [--only-order]\n");
      return 2;
    }
  }
  std::vector<Sized> sizes;
  {
    auto read = mesh_io::read_mesh(data + "/tosca5k/cat0.off");
    if (!read.ok) {
      std::fprintf(stderr, "bench: %s\n", read.error.c_str());
      return 1;
    }
    mesh_io::MeshData d = read.mesh;
    while (d.triangles.size() / 3 <= max_faces) {
      sizes.push_back({"cat0 x" + std::to_string(d.triangles.size() / 3 / 9996), d, build(d)});
      d = shapes::subdivide(d);
    }
  }
  auto scape = mesh_io::read_mesh(data + "/scape/mesh000.off");
  auto scape1 = mesh_io::read_mesh(data + "/scape/mesh001.off");
  if (!scape.ok || !scape1.ok) {
    std::fprintf(stderr, "bench: SCAPE meshes not found under %s/scape\n", data.c_str());
    return 1;
  }
  const Sized twenty_k{"SCAPE mesh000", scape.mesh, build(scape.mesh)};
  constexpr bm::Region path = bm::Region::path, fuzzy = bm::Region::fuzzy;
  if (only_layout) {
    layout_costs(twenty_k, build(scape1.mesh), reps);
    return 0;
  }
  if (only_graphs) {
    graph_costs(twenty_k, reps);
    return 0;
  }
  if (only_scaling) {
    scaling(sizes.front().data, max_faces, reps);
    return 0;
  }
  if (only_order) {
    locality(sizes, reps);
    return 0;
  }

  if (!only_threads_memory) {
    std::printf("## Single-source Dijkstra (ms, median of %d x 3 runs)\n\n", reps);
    std::printf(
        "| mesh | faces | ours | Boost adjacency_list | Boost CSR graph | ours / list | ours / CSR "
        "| max |distance difference| |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    dijkstra_vs_boost(twenty_k, reps);
    for (const auto& s : sizes) dijkstra_vs_boost(s, s.mesh.face_count() > 200000 ? 3 : reps);

    std::printf(
        "\n## All 2,450 maps of 50 farthest-point samples, sampling included (ms, median of %d, "
        "path and fuzzy interleaved)\n\n",
        reps);
    std::printf("| mesh | faces | path | fuzzy |\n|---|---|---|---|\n");
    const auto t20 = interleaved_medians(
        reps, {all_pairs(twenty_k.mesh, path), all_pairs(twenty_k.mesh, fuzzy)});
    std::printf("| %s | %zu | %.0f | %.0f |\n", twenty_k.name.c_str(), twenty_k.mesh.face_count(),
                t20[0], t20[1]);
    std::vector<double> faces, path_ms, fuzzy_ms;
    for (const auto& s : sizes) {
      const auto t = interleaved_medians(s.mesh.face_count() > 200000 ? 3 : reps,
                                         {all_pairs(s.mesh, path), all_pairs(s.mesh, fuzzy)});
      std::printf("| %s | %zu | %.0f | %.0f |\n", s.name.c_str(), s.mesh.face_count(), t[0], t[1]);
      faces.push_back(static_cast<double>(s.mesh.face_count()));
      path_ms.push_back(t[0]);
      fuzzy_ms.push_back(t[1]);
    }
    std::printf(
        "\nFitted exponent of time against faces, %zu to %zu faces: path %.2f, fuzzy %.2f\n",
        sizes.front().mesh.face_count(), sizes.back().mesh.face_count(),
        stats::fitted_exponent(faces, path_ms), stats::fitted_exponent(faces, fuzzy_ms));
    {
      const auto fields = bm::farthest_point_fields(twenty_k.mesh, 50);
      const auto st = interleaved_medians(
          reps, {sampling(twenty_k.mesh), maps_only(twenty_k.mesh, *fields, path),
                 maps_only(twenty_k.mesh, *fields, fuzzy)});
      std::printf(
          "\nStages on %s (ms, median of %d, interleaved): sampling %.0f, path maps %.0f, fuzzy "
          "maps %.0f\n",
          twenty_k.name.c_str(), reps, st[0], st[1], st[2]);
    }

    std::printf(
        "\n## Against the naive whole-mesh sweep per pair (support/reference.hpp), interleaved in "
        "the same run\n\n");
    std::printf(
        "| mesh | faces | naive path | ours path | ratio | naive fuzzy | ours fuzzy | ratio "
        "|\n|---|---|---|---|---|---|---|---|\n");
    for (const Sized* s : std::vector<const Sized*>{&sizes.front(), &twenty_k}) {
      const reference::Graph graph = reference::make_graph(s->data.positions, s->data.triangles);
      const auto t = interleaved_medians(
          std::max(3, reps / 2), {naive_all_pairs(*s, graph, path), all_pairs(s->mesh, path),
                                  naive_all_pairs(*s, graph, fuzzy), all_pairs(s->mesh, fuzzy)});
      std::printf("| %s | %zu | %.0f | %.0f | %.1fx | %.0f | %.0f | %.1fx |\n", s->name.c_str(),
                  s->mesh.face_count(), t[0], t[1], t[0] / t[1], t[2], t[3], t[2] / t[3]);
    }
  }
  if (threads) {
    std::printf("\n## Threads (all pairs on %s, ms, median of %d, interleaved)\n\n",
                twenty_k.name.c_str(), reps);
    std::printf(
        "| threads | path, sampling included | fuzzy, sampling included | path maps | fuzzy maps "
        "|\n|---|---|---|---|---|\n");
    const auto fields = bm::farthest_point_fields(twenty_k.mesh, 50);
    const cli::MeshD& m = twenty_k.mesh;
    const auto t = interleaved_medians(
        reps,
        {all_pairs(m, path, 1), all_pairs(m, path, 2), all_pairs(m, fuzzy, 1),
         all_pairs(m, fuzzy, 2), maps_only(m, *fields, path, 1), maps_only(m, *fields, path, 2),
         maps_only(m, *fields, fuzzy, 1), maps_only(m, *fields, fuzzy, 2)});
    std::printf("| 1 | %.0f | %.0f | %.0f | %.0f |\n| 2 | %.0f | %.0f | %.0f | %.0f |\n\n", t[0],
                t[2], t[4], t[6], t[1], t[3], t[5], t[7]);
    std::printf(
        "Speed-up with 2 threads: path %.2fx, fuzzy %.2fx with sampling (which is sequential); the "
        "maps alone: path %.2fx, fuzzy %.2fx\n",
        t[0] / t[1], t[2] / t[3], t[4] / t[5], t[6] / t[7]);
  }
  if (!only_threads_memory) {
    std::printf("\n## Matching and retrieval (ms, median of %d)\n\n", reps);
    {
      const cli::MeshD other = build(scape1.mesh);
      auto fa = bm::farthest_point_fields(twenty_k.mesh, 50);
      auto fb = bm::farthest_point_fields(other, 50);
      auto ma = bm::bilateral_maps(twenty_k.mesh, *fa);
      auto mb = bm::bilateral_maps(other, *fb);
      const double vote = median_ms(reps, [&] { (void)bm::vote_correspondence(*ma, *mb); });
      auto sa = bm::retrieval_signature(twenty_k.mesh, 20);
      auto sb = bm::retrieval_signature(other, 20);
      const double retrieval = median_ms(reps * 4, [&] { (void)bm::set_distance(*sa, *sb); });
      std::printf(
          "| what | ms |\n|---|---|\n| voting, 2,450 x 2,450 maps (SCAPE mesh000 vs mesh001) | "
          "%.1f |\n"
          "| retrieval distance, 380 x 380 maps | %.2f |\n",
          vote, retrieval);
    }
  }

  if (!only_threads_memory) layout_costs(twenty_k, build(scape1.mesh), reps);
  if (!only_threads_memory) graph_costs(twenty_k, reps);

  if (memory) {
    const Sized& largest = sizes.back();
    const long base = peak_rss_kb_of_child([&] { (void)build(largest.data); });
    const long peak = peak_rss_kb_of_child([&] {
      const cli::MeshD mesh = build(largest.data);
      auto fields = bm::farthest_point_fields(mesh, 100);
      bm::MapOptions fuzzy;  // the fields dominate memory; the fuzzy region keeps the run short
      fuzzy.region = bm::Region::fuzzy;
      auto maps = bm::bilateral_maps(mesh, *fields, fuzzy, nullptr, bm::Execution{2, {}});
      if (!maps) _exit(1);
    });
    const double n = 100, v = static_cast<double>(largest.mesh.vertex_count()),
                 f = static_cast<double>(largest.mesh.face_count());
    std::printf(
        "\n## Peak memory, 100 features on %s (%zu faces, fuzzy region)\n\nmesh alone: %.0f MB; "
        "with fields and 9,900 maps: %.0f MB;"
        " fields by formula n x (12 V + 8 F): %.0f MB\n",
        largest.name.c_str(), largest.mesh.face_count(), static_cast<double>(base) / 1024,
        static_cast<double>(peak) / 1024, n * (12 * v + 8 * f) / 1e6);
  }
  return 0;
}
