// reference.hpp - a deliberately plain implementation of the bilateral map conventions,
// independent of the header: its own adjacency (std::map of edges), std::priority_queue
// Dijkstra with lazy deletion, and a sweep over the whole mesh for every pair. The tests
// compare the library against it; the benchmarks use it as the naive baseline.

#ifndef BILATERAL_MAP_TESTS_REFERENCE_HPP_INCLUDED
#define BILATERAL_MAP_TESTS_REFERENCE_HPP_INCLUDED

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <utility>
#include <vector>

namespace reference {

struct Graph {
  std::size_t vertex_count = 0;
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<double> area;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> neighbours;
};

inline Graph make_graph(const std::vector<double>& xyz, const std::vector<std::uint32_t>& tris) {
  Graph g;
  g.vertex_count = xyz.size() / 3;
  g.neighbours.resize(g.vertex_count);
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> edges;
  auto length = [&](std::uint32_t a, std::uint32_t b) {
    double s = 0;
    for (std::size_t k = 0; k < 3; ++k) s += (xyz[3 * std::size_t{b} + k] - xyz[3 * std::size_t{a} + k]) * (xyz[3 * std::size_t{b} + k] - xyz[3 * std::size_t{a} + k]);
    return std::sqrt(s);
  };
  for (std::size_t f = 0; f + 2 < tris.size(); f += 3) {
    const std::array<std::uint32_t, 3> t = {tris[f], tris[f + 1], tris[f + 2]};
    g.faces.push_back(t);
    double u[3], v[3];
    for (std::size_t k = 0; k < 3; ++k) {
      u[k] = xyz[3 * std::size_t{t[1]} + k] - xyz[3 * std::size_t{t[0]} + k];
      v[k] = xyz[3 * std::size_t{t[2]} + k] - xyz[3 * std::size_t{t[0]} + k];
    }
    const double cx = u[1] * v[2] - u[2] * v[1], cy = u[2] * v[0] - u[0] * v[2], cz = u[0] * v[1] - u[1] * v[0];
    g.area.push_back(0.5 * std::sqrt(cx * cx + cy * cy + cz * cz));
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t a = std::min(t[k], t[(k + 1) % 3]), b = std::max(t[k], t[(k + 1) % 3]);
      edges[{a, b}] = length(a, b);
    }
  }
  for (const auto& [e, len] : edges) {
    g.neighbours[e.first].push_back({e.second, len});
    g.neighbours[e.second].push_back({e.first, len});
  }
  return g;
}

struct Field {
  std::vector<double> distance;
  std::vector<std::uint32_t> predecessor;
};

inline Field dijkstra(const Graph& g, const std::vector<std::uint32_t>& sources) {
  Field out;
  out.distance.assign(g.vertex_count, std::numeric_limits<double>::infinity());
  out.predecessor.assign(g.vertex_count, std::numeric_limits<std::uint32_t>::max());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (auto s : sources) {
    out.distance[s] = 0;
    queue.push({0.0, s});
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > out.distance[v]) continue;
    for (const auto& [u, len] : g.neighbours[v]) {
      if (d + len < out.distance[u]) {
        out.distance[u] = d + len;
        out.predecessor[u] = v;
        queue.push({d + len, u});
      }
    }
  }
  return out;
}

inline double face_mean(const Graph& g, const std::vector<double>& field, std::size_t f) {
  return (field[g.faces[f][0]] + field[g.faces[f][1]] + field[g.faces[f][2]]) / 3.0;
}

// The bilateral map of (p, q) by the conventions of the README; empty when undefined.
inline std::vector<double> bilateral_map(const Graph& g, const Field& fp, const Field& fq, std::uint32_t p,
                                         std::uint32_t q, std::size_t bins, double theta, bool fuzzy,
                                         double tau) {
  const double delta = fp.distance[q];
  if (p == q || !(delta > 0) || !std::isfinite(delta)) return {};
  std::vector<double> to_path;
  if (!fuzzy) {
    std::vector<std::uint32_t> path;
    for (std::uint32_t v = q; v != std::numeric_limits<std::uint32_t>::max(); v = fp.predecessor[v]) path.push_back(v);
    to_path = dijkstra(g, path).distance;
  }
  std::vector<double> h(bins, 0.0);
  for (std::size_t f = 0; f < g.faces.size(); ++f) {
    const double dp = face_mean(g, fp.distance, f), dq = face_mean(g, fq.distance, f);
    if (!(dp <= delta && dq <= delta)) continue;
    const bool in_region = fuzzy ? std::abs(dp + dq - delta) / delta < tau : face_mean(g, to_path, f) <= theta * delta;
    if (!in_region) continue;
    h[std::min(static_cast<std::size_t>(dp / delta * static_cast<double>(bins)), bins - 1)] += g.area[f];
  }
  double total = 0;
  for (double x : h) total += x;
  if (!(total > 0)) return {};
  for (double& x : h) x /= total;
  return h;
}

}  // namespace reference

#endif  // BILATERAL_MAP_TESTS_REFERENCE_HPP_INCLUDED
