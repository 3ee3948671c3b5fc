// cli.hpp - the small pieces every example tool shares: strict flag values, mesh loading
// with the build report on stderr, and one error line on failure.

#ifndef BILATERAL_MAP_SUPPORT_CLI_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_CLI_HPP_INCLUDED

#include <bilateral_map/bilateral_map.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "mesh_io.hpp"
#include "shapes.hpp"
#ifdef BILATERAL_MAP_USE_INSTANCES
#include "instances.hpp"  // the library's templates, compiled once for the whole build
#endif

namespace cli {

using MeshD = bilateral_map::Mesh<double, std::uint32_t>;

inline bool parse_size(const std::string& text, std::size_t& out) {
  long long v = 0;
  std::string why;
  if (!mesh_io::detail::parse_integer(text, v, why) || v < 0) return false;
  out = static_cast<std::size_t>(v);
  return true;
}

inline bool parse_number(const std::string& text, double& out) {
  std::string why;
  return mesh_io::detail::parse_double(text, out, why);
}

// "3,17,42" -> {3, 17, 42}
inline bool parse_list(const std::string& text, std::vector<std::uint32_t>& out) {
  out.clear();
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::size_t v = 0;
    if (!parse_size(text.substr(start, comma - start), v) || v > 0xfffffffeu) return false;
    out.push_back(static_cast<std::uint32_t>(v));
    start = comma + 1;
  }
  return !out.empty();
}

// A tool's command line, read one argument at a time. The flags several tools share are
// spelled and checked in one place:
//   cli::Arguments args(argc, argv, "tool");
//   while (args.next()) {
//     cli::Flag f = args.threads(batch);
//     if (f == cli::Flag::other) f = args.output(path);
//     if (f == cli::Flag::bad) return 2;
//     if (f == cli::Flag::taken) continue;
//     if (args.help(usage)) return 0;
//     ... the tool's own flags, with args.size_value() and args.number_value() ...
//   }
enum class Flag { other, taken, bad };

// How a tool builds its meshes: --repair drops faces on non-manifold edges, welds
// coincident vertices and makes a non-orientable surface's disagreeing edges seams;
// --graph chooses the graph distances are measured on; --bridge-holes S bridges small
// holes for distances (BuildOptions::bridge_holes).
struct Loading {
  bool repair = false;
  bilateral_map::Graph graph = bilateral_map::Graph::edges;
  std::size_t strip_depth = 3;
  double bridge_holes = 0;

  bilateral_map::BuildOptions build_options() const {
    bilateral_map::BuildOptions options;
    if (repair) {
      options.non_manifold = bilateral_map::NonManifoldPolicy::drop_faces;
      options.weld = true;
      options.non_orientable = bilateral_map::NonOrientablePolicy::seam;
    }
    options.graph = graph;
    options.strip_depth = strip_depth;
    options.bridge_holes = bridge_holes;
    return options;
  }
};

class Arguments {
 public:
  Arguments(int argc, char** argv, const char* tool) : argc_(argc), argv_(argv), tool_(tool) {}
  bool next() { return ++at_ < argc_; }
  std::string current() const { return argv_[at_]; }
  bool is(const char* name) const { return current() == name; }
  bool is_option() const { return argv_[at_][0] == '-'; }
  // The argument after the current flag; false when the command line ends there.
  bool value(std::string& out) {
    if (at_ + 1 >= argc_) return false;
    out = argv_[++at_];
    return true;
  }
  bool size_value(std::size_t& out) {
    std::string v;
    return value(v) && parse_size(v, out);
  }
  bool number_value(double& out) {
    std::string v;
    return value(v) && parse_number(v, out);
  }
  // Prints "tool: message (see --help)" on stderr; returns the usage exit code, 2.
  int usage_error(const std::string& message) const {
    std::fprintf(stderr, "%s: %s (see --help)\n", tool_, message.c_str());
    return 2;
  }

  // -h, --help: prints the tool's usage on stdout; the tool then exits with 0.
  bool help(const char* usage) const {
    if (!is("-h") && !is("--help")) return false;
    std::fputs(usage, stdout);
    return true;
  }
  // --features N, at least `least` farthest-point samples.
  Flag features(std::size_t& count, std::size_t least = 2) {
    if (!is("--features")) return Flag::other;
    if (size_value(count) && count >= least) return Flag::taken;
    return bad("--features needs an integer >= " + std::to_string(least));
  }
  // --top F: the share of the matches kept, in (0, 1].
  Flag top(double& share) {
    if (!is("--top")) return Flag::other;
    if (number_value(share) && share > 0 && share <= 1) return Flag::taken;
    return bad("--top needs a fraction in (0, 1]");
  }
  // --threads N (0: all hardware threads).
  Flag threads(bilateral_map::Execution& batch) {
    if (!is("--threads")) return Flag::other;
    std::size_t t = 0;
    if (!size_value(t) || t > 1024) return bad("--threads needs an integer from 0 to 1024");
    batch.threads = static_cast<unsigned>(t);
    return Flag::taken;
  }
  // --repair, --graph edges|unfolded|strips, --bridge-holes S.
  Flag loading(Loading& how) {
    if (is("--repair")) {
      how.repair = true;
      return Flag::taken;
    }
    if (is("--bridge-holes")) {
      if (number_value(how.bridge_holes) && how.bridge_holes >= 0) return Flag::taken;
      return bad("--bridge-holes needs a number >= 0 (a share of sqrt(area); 0: none)");
    }
    if (!is("--graph")) return Flag::other;
    std::string v;
    if (!value(v) || (v != "edges" && v != "unfolded" && v != "strips"))
      return bad("--graph is edges, unfolded or strips");
    how.graph = v == "edges"      ? bilateral_map::Graph::edges
                : v == "unfolded" ? bilateral_map::Graph::unfolded
                                  : bilateral_map::Graph::strips;
    return Flag::taken;
  }
  // -o/--output FILE.
  Flag output(std::string& path) {
    if (!is("-o") && !is("--output")) return Flag::other;
    return value(path) ? Flag::taken : bad("-o needs a file name");
  }
  // --region path|fuzzy.
  Flag region(bilateral_map::MapOptions& options) {
    if (!is("--region")) return Flag::other;
    std::string v;
    if (!value(v) || (v != "path" && v != "fuzzy")) return bad("--region is path or fuzzy");
    options.region = v == "path" ? bilateral_map::Region::path : bilateral_map::Region::fuzzy;
    return Flag::taken;
  }
  // --bins B, --theta T, --tau T, --region R, --sides S, --across A.
  Flag map_layout(bilateral_map::MapOptions& options) {
    if (is("--bins"))
      return size_value(options.bins) && options.bins >= 1 ? Flag::taken
                                                           : bad("--bins needs an integer >= 1");
    if (is("--sides")) {
      return size_value(options.sides) && (options.sides == 1 || options.sides == 2)
                 ? Flag::taken
                 : bad("--sides is 1 or 2");
    }
    if (is("--across")) {
      return size_value(options.across) && options.across >= 1 && options.across <= 1024
                 ? Flag::taken
                 : bad("--across needs an integer from 1 to 1024");
    }
    if (is("--theta"))
      return number_value(options.theta) && options.theta > 0 ? Flag::taken
                                                              : bad("--theta needs a number > 0");
    if (is("--tau"))
      return number_value(options.tau) && options.tau > 0 ? Flag::taken
                                                          : bad("--tau needs a number > 0");
    return region(options);
  }

 private:
  Flag bad(const std::string& message) const {
    usage_error(message);
    return Flag::bad;
  }
  int argc_;
  char** argv_;
  const char* tool_;
  int at_ = 0;
};

// How many vertices sit at exactly the point of an earlier one: a mesh saved as separate
// triangles (STL, a triangle soup) has most of them, and without welding each triangle is a
// piece of its own, which no map crosses.
inline std::size_t coincident_vertices(const mesh_io::MeshData& data) {
  std::vector<std::size_t> order(data.vertex_count());
  for (std::size_t v = 0; v < order.size(); ++v) order[v] = v;
  auto at = [&](std::size_t v) {
    const double* p = data.positions.data() + 3 * v;
    return std::array<double, 3>{p[0], p[1], p[2]};
  };
  std::sort(order.begin(), order.end(),
            [&](std::size_t x, std::size_t y) { return at(x) < at(y); });
  std::size_t count = 0;
  for (std::size_t k = 1; k < order.size(); ++k) count += at(order[k]) == at(order[k - 1]);
  return count;
}

// Reads a mesh file (or makes the built-in shape when path is empty) and builds it as `how`
// says; what the build changed goes to stderr.
inline bool load_mesh(const std::string& path, const Loading& how, const char* tool, MeshD& mesh,
                      mesh_io::MeshData* data_out = nullptr) {
  mesh_io::MeshData data;
  if (path.empty()) {
    data = shapes::blob();
  } else {
    mesh_io::ReadResult read = mesh_io::read_mesh(path);
    if (!read.ok) {
      std::fprintf(stderr, "%s: %s\n", tool, read.error.c_str());
      return false;
    }
    data = std::move(read.mesh);
    if (data.polygons_triangulated > 0) {
      std::fprintf(stderr, "%s: %s: %zu polygons were split into triangles\n", tool, path.c_str(),
                   data.polygons_triangulated);
    }
  }
  auto built =
      MeshD::build_strided(data.positions.data(), data.vertex_count(), 3 * sizeof(double),
                           data.triangles.data(), data.triangles.size(), how.build_options());
  const std::string name = path.empty() ? std::string("built-in shape") : path;
  if (!built) {
    std::fprintf(stderr, "%s: %s: %s%s\n", tool, name.c_str(), built.status().message().c_str(),
                 built.status().code() == bilateral_map::Error::non_manifold_edge
                     ? " (--repair drops such faces)"
                 : built.status().code() == bilateral_map::Error::non_orientable
                     ? " (--repair makes such edges seams)"
                     : "");
    return false;
  }
  const auto& r = built->report();
  auto note = [&](std::size_t count, const char* what) {
    if (count > 0) std::fprintf(stderr, "%s: %s: %zu %s\n", tool, name.c_str(), count, what);
  };
  note(r.degenerate_faces_dropped, "faces listing a vertex twice were dropped");
  note(r.duplicate_faces_dropped, "duplicate faces were dropped");
  note(r.non_manifold_faces_dropped, "faces on non-manifold edges were dropped (--repair)");
  note(r.vertices_welded, "coincident vertices were welded (--repair)");
  note(r.faces_reoriented, "faces were reoriented to agree with their neighbours");
  note(r.components_turned_outward, "components were turned over to face outward");
  note(r.orientation_seams,
       "edges are orientation seams: the surface is not orientable (--repair); bilateral_match "
       "gives both shapes one-sided maps, other tools refuse oriented maps");
  if (!how.repair && r.components > 1) {
    const std::size_t coincident = coincident_vertices(data);
    if (coincident > 0) {
      std::fprintf(stderr,
                   "%s: %s: %zu pieces, and %zu vertices at the point of another, which join no "
                   "piece to another (--repair welds them)\n",
                   tool, name.c_str(), r.components, coincident);
    }
  }
  mesh = std::move(*built);
  if (data_out) *data_out = std::move(data);
  return true;
}

// A progress line on stderr ("label: 42%"), only when stderr is a terminal; the batch
// functions call it from the caller's thread. Returns true: never cancels.
inline std::function<bool(std::size_t, std::size_t)> progress_line(const std::string& label) {
  if (!isatty(2)) return {};
  return [label, last = -1](std::size_t done, std::size_t total) mutable {
    const int percent = total ? static_cast<int>(100 * done / total) : 100;
    if (percent != last) {
      std::fprintf(stderr, "\r%s: %3d%%%s", label.c_str(), percent, done == total ? "\n" : "");
      last = percent;
    }
    return true;
  };
}

// Seconds since `start`, for the tools' progress lines.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Runs work(i) for every i < count on `threads` threads (the caller's among them).
template <class Work>
void parallel_each(std::size_t count, unsigned threads, Work&& work) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < count;) work(i);
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

// Standard output, or the file named by -o/--output.
inline std::FILE* open_output(const std::string& path, const char* tool) {
  if (path.empty()) return stdout;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) std::fprintf(stderr, "%s: %s: cannot open for writing\n", tool, path.c_str());
  return f;
}

// How a tool describes the feature points of a shape: bilateral maps (path or fuzzy
// region), or one of the paper's single-point baselines: geodesic maps at one scale, or the
// scale-invariant heat kernel signature (sihks.hpp; it needs the mesh's eigenpairs, so the
// tools that offer it compute it there, not in describe()).
enum class Family { bilateral, geodesic, sihks };

struct Method {
  Family family = Family::bilateral;
  double scale = 0.6;  // geodesic maps: radius as a fraction of the largest distance
  bilateral_map::MapOptions options;
  // Bilateral maps: matched by consistent correspondence (eq. 2-3) instead of voting.
  bool consistent = false;
  bilateral_map::ConsistentOptions consistency;
};

using Maps = bilateral_map::MapSet<double, std::uint32_t>;
using Fields = bilateral_map::GeodesicFields<double, std::uint32_t>;

inline bilateral_map::Result<Maps> describe(const MeshD& mesh, const Fields& fields,
                                            const Method& method,
                                            const bilateral_map::Execution& batch) {
  if (method.family == Family::sihks) {
    return bilateral_map::Status(bilateral_map::Error::invalid_argument,
                                 "SI-HKS maps come from sihks::feature_maps (sihks.hpp)");
  }
  if (method.family == Family::geodesic)
    return bilateral_map::geodesic_maps(
        mesh, fields, bilateral_map::GeodesicMapOptions{method.scale, method.options.bins}, nullptr,
        batch);
  return bilateral_map::bilateral_maps(mesh, fields, method.options, nullptr, batch);
}

// Matches of A to B, best first: voting or consistent correspondence for bilateral maps,
// nearest descriptor (L1) for the single-point baselines.
inline bilateral_map::Result<bilateral_map::Matches<double, std::uint32_t>> correspond(
    const Maps& a, const Fields& fields_a, const Maps& b, const Fields& fields_b,
    const Method& method, const bilateral_map::Execution& batch) {
  if (method.family != Family::bilateral) return bilateral_map::nearest_correspondence(a, b, batch);
  if (!method.consistent) return bilateral_map::vote_correspondence(a, b, batch);
  return bilateral_map::consistent_correspondence(a, fields_a, b, fields_b, method.consistency,
                                                  batch);
}

// The first ceil(fraction * n) matches.
inline std::size_t top_count(std::size_t n, double fraction) {
  return std::min(n, static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(n) - 1e-9)));
}

}  // namespace cli

#endif  // BILATERAL_MAP_SUPPORT_CLI_HPP_INCLUDED
