// dataset.hpp - the evaluation datasets with ground truth, in either of two layouts, read into
// one form: shapes with, per shape, ground-truth points `truth` (point i of A corresponds to
// point i of B) and `symmetric` (point i's left-right mirror), and the test pairs.
//
//   TOSCA layout (../shared/data/tosca5k): NAME.off, corres/NAME.vts and corres/NAME.sym.vts
//     (1-based vertex per common point), test_pairs.txt.
//   SCAPE layout (../shared/data/scape): meshNNN.off with the same vertex numbering on every
//     mesh, so every vertex is a ground-truth point; pairs.txt; landmarks.pid (36 landmark
//     vertices) and landmarks_sym_pairs.txt (each landmark with its mirror, a lone index for
//     one on the symmetry plane). The mirror of a vertex is derived as the paper derives its
//     features' ground truth (Section 4.1): each vertex is its vector of geodesic distances to
//     the landmarks; the mirror of v is the vertex whose vector is nearest (L1) to v's vector
//     with the landmarks replaced by their mirrors. Vertex ids are shared, so the mirror is
//     computed once, on the first mesh by name (mesh000, the rest pose), and holds on every
//     mesh: on 8 poses the mirror of a landmark lands 0.010-0.011 sqrt(area) from the true
//     one on average (max 0.064); computed on each pose instead, bent limbs distort the
//     distances and the mean grows to 0.034.

#ifndef BILATERAL_MAP_SUPPORT_DATASET_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_DATASET_HPP_INCLUDED

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli.hpp"

namespace dataset {

struct Shape {
  std::string name, category;  // category: the name without its digits ("cat" for cat3)
  mesh_io::MeshData data;
  cli::MeshD mesh;  // built with --repair's options, edge graph
  std::vector<std::uint32_t> truth, symmetric;
  double sqrt_area = 0;
};

struct Dataset {
  std::string name;           // the directory's name: tosca5k, scape
  bool every_vertex = false;  // SCAPE layout: truth[v] == v
  std::vector<std::pair<std::string, std::string>> pairs;
  std::map<std::string, Shape> shapes;
};

namespace detail {

// 1-based vertex indices, one per line, into 0-based ones.
inline bool read_indices(const std::string& path, std::vector<std::uint32_t>& out,
                         std::size_t vertex_count) {
  std::ifstream in(path);
  long long v = 0;
  while (in >> v) {
    if (v < 1 || static_cast<std::size_t>(v) > vertex_count) return false;
    out.push_back(static_cast<std::uint32_t>(v - 1));
  }
  return !out.empty() && in.eof();
}

inline bool read_pairs(const std::string& path, std::size_t every,
                       std::vector<std::pair<std::string, std::string>>& out) {
  std::ifstream in(path);
  if (!in) return false;
  std::string a, b;
  for (std::size_t k = 0; in >> a >> b; ++k) {
    if (k % every == 0) out.push_back({a, b});
  }
  return !out.empty();
}

// landmarks.pid: the first number of each line; landmarks_sym_pairs.txt: "i j" or "i".
inline bool read_landmarks(const std::string& dir, std::vector<std::uint32_t>& landmarks,
                           std::vector<std::size_t>& mirror) {
  std::ifstream pid(dir + "/landmarks.pid");
  for (std::string line; std::getline(pid, line);) {
    std::istringstream fields(line);
    long long v = -1;
    if (fields >> v) {
      if (v < 0) return false;
      landmarks.push_back(static_cast<std::uint32_t>(v));
    }
  }
  mirror.assign(landmarks.size(), landmarks.size());
  std::ifstream sym(dir + "/landmarks_sym_pairs.txt");
  for (std::string line; std::getline(sym, line);) {
    std::istringstream fields(line);
    std::vector<long long> ids;
    for (long long i; fields >> i;) ids.push_back(i);
    if (ids.empty()) continue;
    if (ids.size() > 2) return false;
    const long long i = ids[0], j = ids.back();
    if (i < 0 || j < 0 || static_cast<std::size_t>(i) >= landmarks.size() ||
        static_cast<std::size_t>(j) >= landmarks.size())
      return false;
    mirror[static_cast<std::size_t>(i)] = static_cast<std::size_t>(j);
    mirror[static_cast<std::size_t>(j)] = static_cast<std::size_t>(i);
  }
  for (std::size_t m : mirror)
    if (m == landmarks.size()) return false;  // a landmark the pairs file does not name
  return !landmarks.empty();
}

// The mirror of every vertex (see the top of this file); false when a landmark is not a vertex
// of the mesh.
inline bool mirror_vertices(const cli::MeshD& mesh, const std::vector<std::uint32_t>& landmarks,
                            const std::vector<std::size_t>& mirror,
                            std::vector<std::uint32_t>& out) {
  const std::size_t n = mesh.vertex_count(), l = landmarks.size();
  for (std::uint32_t v : landmarks)
    if (v >= n) return false;
  auto fields = bilateral_map::geodesic_fields(mesh, landmarks);
  if (!fields) return false;
  // Each vertex's vector as a single-point map set, so the pruned nearest search finds the
  // nearest vector exactly.
  cli::Maps vectors;
  vectors.recipe.kind = bilateral_map::MapKind::single_point;
  vectors.recipe.layout.bins = l;
  for (std::size_t v = 0; v < n; ++v) {
    vectors.points.push_back(static_cast<std::uint32_t>(v));
    bool finite = true;
    for (std::size_t k = 0; k < l; ++k) {
      const double d = fields->distances(k)[v];
      finite = finite && std::isfinite(d);
      vectors.values.push_back(std::isfinite(d) ? d : 0.0);
    }
    vectors.states.push_back(finite ? bilateral_map::MapState::defined
                                    : bilateral_map::MapState::unreachable);
  }
  const bilateral_map::NearestMap<double> index(vectors);
  out.assign(n, 0);
  std::vector<double> mirrored(l);
  for (std::size_t v = 0; v < n; ++v) {
    for (std::size_t k = 0; k < l; ++k) mirrored[k] = vectors.values[v * l + mirror[k]];
    const std::size_t nearest = vectors.states[v] == bilateral_map::MapState::defined
                                    ? index.nearest(mirrored.data()).first
                                    : static_cast<std::size_t>(-1);
    out[v] = nearest == static_cast<std::size_t>(-1) ? static_cast<std::uint32_t>(v)
                                                     : static_cast<std::uint32_t>(nearest);
  }
  return true;
}

}  // namespace detail

// Reads the dataset in `dir` (either layout), every `every`-th pair; the shapes load on
// `threads` threads. Errors go to stderr as "tool: what".
inline bool load(const std::string& dir, std::size_t every, unsigned threads, const char* tool,
                 Dataset& out) {
  namespace fs = std::filesystem;
  out.name = fs::path(dir).lexically_normal().filename().string();
  if (out.name.empty())
    out.name = fs::path(dir).lexically_normal().parent_path().filename().string();
  out.every_vertex = !fs::exists(dir + "/test_pairs.txt") && fs::exists(dir + "/pairs.txt");
  std::vector<std::uint32_t> landmarks;
  std::vector<std::size_t> mirror;
  if (!detail::read_pairs(dir + (out.every_vertex ? "/pairs.txt" : "/test_pairs.txt"), every,
                          out.pairs)) {
    std::fprintf(stderr, "%s: %s: no test_pairs.txt or pairs.txt with pairs\n", tool, dir.c_str());
    return false;
  }
  if (out.every_vertex && !detail::read_landmarks(dir, landmarks, mirror)) {
    std::fprintf(stderr, "%s: %s: missing or bad landmarks.pid / landmarks_sym_pairs.txt\n", tool,
                 dir.c_str());
    return false;
  }
  std::set<std::string> name_set;
  for (const auto& [a, b] : out.pairs) name_set.insert({a, b});
  const std::vector<std::string> names(name_set.begin(), name_set.end());
  for (const auto& name : names) out.shapes[name].name = name;
  std::atomic<bool> failed{false};
  cli::parallel_each(names.size(), threads, [&](std::size_t i) {
    Shape& s = out.shapes.at(names[i]);
    s.category = s.name.substr(0, s.name.find_first_of("0123456789"));
    if (!cli::load_mesh(dir + "/" + s.name + ".off",
                        cli::Loading{true, bilateral_map::Graph::edges}, tool, s.mesh, &s.data)) {
      failed = true;
      return;
    }
    s.sqrt_area = std::sqrt(static_cast<double>(s.mesh.total_area()));
    bool ok = true;
    if (out.every_vertex) {
      s.truth.resize(s.mesh.vertex_count());
      for (std::size_t v = 0; v < s.truth.size(); ++v) s.truth[v] = static_cast<std::uint32_t>(v);
    } else {
      ok = detail::read_indices(dir + "/corres/" + s.name + ".vts", s.truth,
                                s.mesh.vertex_count()) &&
           detail::read_indices(dir + "/corres/" + s.name + ".sym.vts", s.symmetric,
                                s.mesh.vertex_count()) &&
           s.truth.size() == s.symmetric.size();
    }
    if (!ok) {
      std::fprintf(stderr, "%s: %s: missing or bad ground truth\n", tool, s.name.c_str());
      failed = true;
    }
  });
  if (failed || !out.every_vertex) return !failed;
  // One vertex numbering: the mirror of the first mesh holds on every mesh.
  std::vector<std::uint32_t> mirrored;
  const Shape& first = out.shapes.begin()->second;
  if (!detail::mirror_vertices(first.mesh, landmarks, mirror, mirrored)) {
    std::fprintf(stderr, "%s: %s: a landmark is not a vertex of the mesh\n", tool,
                 first.name.c_str());
    return false;
  }
  for (auto& [name, s] : out.shapes) {
    if (s.mesh.vertex_count() != first.mesh.vertex_count()) {
      std::fprintf(
          stderr, "%s: %s: %zu vertices, %s has %zu: the SCAPE layout needs one vertex numbering\n",
          tool, name.c_str(), s.mesh.vertex_count(), first.name.c_str(), first.mesh.vertex_count());
      return false;
    }
    s.symmetric = mirrored;
  }
  return true;
}

}  // namespace dataset

#endif  // BILATERAL_MAP_SUPPORT_DATASET_HPP_INCLUDED
