// reference.hpp - a deliberately plain implementation of the bilateral map conventions,
// independent of the header: its own adjacency (std::map of edges), std::priority_queue
// Dijkstra with lazy deletion, and a sweep over the whole mesh for every pair. The tests
// compare the library against it; the benchmarks use it as the naive baseline.

#ifndef BILATERAL_MAP_SUPPORT_REFERENCE_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_REFERENCE_HPP_INCLUDED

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
  std::vector<double> xyz;
  std::vector<std::array<std::uint32_t, 3>> faces;  // as given: pass them oriented for sides = 2
  std::vector<double> area;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> neighbours;
};

inline Graph make_graph(const std::vector<double>& xyz, const std::vector<std::uint32_t>& tris) {
  Graph g;
  g.vertex_count = xyz.size() / 3;
  g.xyz = xyz;
  g.neighbours.resize(g.vertex_count);
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> edges;
  auto length = [&](std::uint32_t a, std::uint32_t b) {
    double s = 0;
    for (std::size_t k = 0; k < 3; ++k)
      s += (xyz[3 * std::size_t{b} + k] - xyz[3 * std::size_t{a} + k]) *
           (xyz[3 * std::size_t{b} + k] - xyz[3 * std::size_t{a} + k]);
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
    const double cx = u[1] * v[2] - u[2] * v[1], cy = u[2] * v[0] - u[0] * v[2],
                 cz = u[0] * v[1] - u[1] * v[0];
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
  std::vector<std::uint32_t> label;  // sources[i] has label i; equal distances: smaller label
};

inline Field dijkstra(const Graph& g, const std::vector<std::uint32_t>& sources) {
  const std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  Field out;
  out.distance.assign(g.vertex_count, std::numeric_limits<double>::infinity());
  out.predecessor.assign(g.vertex_count, none);
  out.label.assign(g.vertex_count, none);
  std::vector<char> done(g.vertex_count, 0);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    if (out.label[sources[i]] != none) continue;
    out.distance[sources[i]] = 0;
    out.label[sources[i]] = static_cast<std::uint32_t>(i);
    queue.push({0.0, sources[i]});
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (done[v] || d > out.distance[v]) continue;
    done[v] = 1;
    for (const auto& [u, len] : g.neighbours[v]) {
      if (d + len < out.distance[u]) {
        out.distance[u] = d + len;
        out.predecessor[u] = v;
        out.label[u] = out.label[v];
        queue.push({d + len, u});
      } else if (d + len == out.distance[u] && !done[u] && out.label[v] < out.label[u]) {
        out.label[u] = out.label[v];
      }
    }
  }
  return out;
}

using Vec = std::array<double, 3>;
inline Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Vec point(const Graph& g, std::uint32_t v) {
  return {g.xyz[3 * std::size_t{v}], g.xyz[3 * std::size_t{v} + 1], g.xyz[3 * std::size_t{v} + 2]};
}

// Side 0 (left) or 1 (right) of face f for the path (u_0 .. u_k) whose search is `to_path`
// (sources in path order, so labels are path indices): docs/conventions.md, "Oriented maps".
inline std::size_t side_of(const Graph& g, const std::vector<std::uint32_t>& path,
                           const Field& to_path, std::size_t f) {
  std::uint32_t r = g.faces[f][0];
  for (std::uint32_t c : g.faces[f]) {
    if (to_path.distance[c] < to_path.distance[r] ||
        (to_path.distance[c] == to_path.distance[r] && to_path.label[c] < to_path.label[r]))
      r = c;
  }
  const std::size_t i = to_path.label[r], k = path.size() - 1;
  const Vec t = sub(point(g, path[std::min(i + 1, k)]), point(g, path[i > 0 ? i - 1 : 0]));
  Vec n = {0, 0, 0};
  for (const auto& face : g.faces) {
    if (face[0] != path[i] && face[1] != path[i] && face[2] != path[i]) continue;
    const Vec x =
        cross(sub(point(g, face[1]), point(g, face[0])), sub(point(g, face[2]), point(g, face[0])));
    for (std::size_t a = 0; a < 3; ++a) n[a] += x[a];
  }
  const Vec left = cross(n, t), u = point(g, path[i]);
  double s = 0;
  for (std::size_t a = 0; a < 3; ++a) {
    const double centroid =
        (g.xyz[3 * std::size_t{g.faces[f][0]} + a] + g.xyz[3 * std::size_t{g.faces[f][1]} + a] +
         g.xyz[3 * std::size_t{g.faces[f][2]} + a]) /
        3;
    s += left[a] * (centroid - u[a]);
  }
  return s > 0 ? 0 : 1;
}

inline double face_mean(const Graph& g, const std::vector<double>& field, std::size_t f) {
  return (field[g.faces[f][0]] + field[g.faces[f][1]] + field[g.faces[f][2]]) / 3.0;
}

// The region search of (p, q): the path u_0 = p .. u_k = q from p's tree, and the search
// from its vertices (labels are path indices).
struct PathSearch {
  std::vector<std::uint32_t> path;
  Field to_path;
};

inline PathSearch path_search(const Graph& g, const Field& fp, std::uint32_t q) {
  PathSearch out;
  for (std::uint32_t v = q; v != std::numeric_limits<std::uint32_t>::max(); v = fp.predecessor[v])
    out.path.push_back(v);
  std::reverse(out.path.begin(), out.path.end());
  out.to_path = dijkstra(g, out.path);
  return out;
}

struct Layout {
  std::size_t bins = 20;
  double theta = 0.3;
  bool fuzzy = false;
  double tau = 0.3;
  std::size_t sides = 1, across = 1;
};

// The map of the pair whose first point's field is fp and second's fq; `search` is the
// path search it uses (none for the fuzzy region), `swap_sides` when it is the search of the
// reverse pair. Empty when undefined.
inline std::vector<double> histogram(const Graph& g, const Field& fp, const Field& fq, double delta,
                                     const Layout& layout, const PathSearch* search,
                                     bool swap_sides) {
  std::vector<double> h(layout.bins * layout.sides * layout.across, 0.0);
  for (std::size_t f = 0; f < g.faces.size(); ++f) {
    const double dp = face_mean(g, fp.distance, f), dq = face_mean(g, fq.distance, f);
    if (!(dp <= delta && dq <= delta)) continue;
    const double dpath = layout.fuzzy ? 0.0 : face_mean(g, search->to_path.distance, f);
    const bool in_region = layout.fuzzy ? std::abs(dp + dq - delta) / delta < layout.tau
                                        : dpath <= layout.theta * delta;
    if (!in_region) continue;
    const std::size_t along = std::min(
        static_cast<std::size_t>(dp / delta * static_cast<double>(layout.bins)), layout.bins - 1);
    const double spread = static_cast<double>(layout.across) *
                          (layout.fuzzy ? dp + dq - delta : dpath) /
                          ((layout.fuzzy ? layout.tau : layout.theta) * delta);
    const std::size_t a = static_cast<std::size_t>(
        std::max(0.0, std::min(spread, static_cast<double>(layout.across - 1))));
    std::size_t side = layout.sides == 2 ? side_of(g, search->path, search->to_path, f) : 0;
    if (layout.sides == 2 && swap_sides) side = 1 - side;
    h[(along * layout.sides + side) * layout.across + a] += g.area[f];
  }
  double total = 0;
  for (double x : h) total += x;
  if (!(total > 0)) return {};
  for (double& x : h) x /= total;
  return h;
}

// The bilateral map of (p, q) by the conventions of docs/conventions.md, with its own search; empty
// when undefined.
inline std::vector<double> pair_map(const Graph& g, const Field& fp, const Field& fq,
                                    std::uint32_t p, std::uint32_t q, const Layout& layout) {
  const double delta = fp.distance[q];
  if (p == q || !(delta > 0) || !std::isfinite(delta)) return {};
  const PathSearch search = layout.fuzzy ? PathSearch{} : path_search(g, fp, q);
  return histogram(g, fp, fq, delta, layout, &search, false);
}

// (p, q) and (q, p) as the library's batch computes the pair of features p before q: when q's
// tree gives the same path reversed, (q, p) takes (p, q)'s search with its sides swapped.
inline std::pair<std::vector<double>, std::vector<double>> bilateral_pair(
    const Graph& g, const Field& fp, const Field& fq, std::uint32_t p, std::uint32_t q,
    const Layout& layout) {
  std::pair<std::vector<double>, std::vector<double>> out;
  out.first = pair_map(g, fp, fq, p, q, layout);
  out.second = pair_map(g, fq, fp, q, p, layout);
  const double delta_qp = fq.distance[p];
  if (layout.fuzzy || layout.sides == 1 || out.first.empty() || out.second.empty()) return out;
  const PathSearch forward = path_search(g, fp, q), backward = path_search(g, fq, p);
  if (std::equal(forward.path.begin(), forward.path.end(), backward.path.rbegin(),
                 backward.path.rend())) {
    out.second = histogram(g, fq, fp, delta_qp, layout, &forward, true);
  }
  return out;
}

}  // namespace reference

#endif  // BILATERAL_MAP_SUPPORT_REFERENCE_HPP_INCLUDED
