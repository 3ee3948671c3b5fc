// remesh.hpp - partial shapes re-tessellated, as scanners and benchmarks make them: the part's
// triangles are not the whole shape's, so the part's edge graph is not a subset of the whole's.
//
// A part (partial.hpp) is subdivided once, each edge split at a jittered point, and simplified
// back to about its face count by meshoptimizer's meshopt_simplify (Debian:
// libmeshoptimizer-dev), which keeps a subset of the subdivided vertices. So every vertex of
// the result lies at a known point of an edge (or at a vertex) of the original mesh, and the
// ground truth carries over as that edge and a weight. Optional: built without meshoptimizer
// (BILATERAL_MAP_HAVE_MESHOPTIMIZER undefined), available() is false.

#ifndef BILATERAL_MAP_SUPPORT_REMESH_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_REMESH_HPP_INCLUDED

#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "cli.hpp"
#include "mesh_io.hpp"
#include "partial.hpp"

#ifdef BILATERAL_MAP_HAVE_MESHOPTIMIZER
#include <meshoptimizer.h>
#endif

namespace remesh {

// A point of the original mesh: (1 - t) from + t to, on the edge between original vertices
// `from` and `to` (from == to, t == 0: at the vertex).
struct Point {
  std::uint32_t from = 0, to = 0;
  double t = 0;
};

struct Part {
  mesh_io::MeshData mesh;
  std::vector<Point> original;       // per vertex of `mesh`
  double removed_area_fraction = 0;  // of the original surface (the part's, before remeshing)
};

// How remeshed parts are built: as the tools' --repair builds what a scanner gives. The
// simplifier can leave an edge with more than two faces, coincident vertices, or a few
// triangles flipped against their neighbours (on SCAPE's holed parts, a non-orientable strip).
inline bilateral_map::BuildOptions build_options() {
  cli::Loading repair;
  repair.repair = true;
  return repair.build_options();
}

// A part that keeps the shape's vertices and triangles, as it is: each vertex at its own
// vertex of the shape.
inline std::vector<Point> at_vertices(const std::vector<std::uint32_t>& original_vertex) {
  std::vector<Point> out;
  out.reserve(original_vertex.size());
  for (const std::uint32_t v : original_vertex) out.push_back({v, v, 0});
  return out;
}

inline Part as_is(const partial::Partial& part) {
  return {part.mesh, at_vertices(part.original_vertex), part.removed_area_fraction};
}

// The remeshed sets of the evaluations (bilateral_dense_eval and bilateral_eval --remeshed):
// a plane cut keeping a third of the area, a geodesic ball of a fifth, and 24 holes removing
// half; set_part gives set s's part of a shape, before it is re-tessellated.
inline constexpr std::size_t set_count = 3;
inline constexpr const char* set_names[set_count] = {"part33", "ball20", "holes50"};

inline partial::Partial set_part(const mesh_io::MeshData& shape, std::size_t s) {
  if (s == 0) return partial::cut_by_plane(shape, 2.0 / 3.0);
  if (s == 1) return partial::keep_ball(shape, 0.2);
  return partial::punch_holes(shape, 24, 0.5);
}

inline bool available() {
#ifdef BILATERAL_MAP_HAVE_MESHOPTIMIZER
  return true;
#else
  return false;
#endif
}

namespace detail {

// A number in [0, 1) fixed by a key (splitmix64), so a part is remeshed the same way on every
// run.
inline double uniform(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) / static_cast<double>(1ull << 53);
}

// The weight of an edge's split point, in [0.25, 0.75], fixed by its two original vertices.
inline double jitter(std::uint32_t u, std::uint32_t v) {
  return 0.25 + 0.5 * uniform((std::uint64_t{std::min(u, v)} << 32) | std::max(u, v));
}

// The positions the simplifier sees: each vertex moved by up to `amount` along each axis. On
// the true positions the split points lie flat in the original triangles, and a quadric
// simplifier removes exactly them and gives the original tessellation back; moved, the original
// vertices are no longer the only corners, and what it keeps is a mix (the kept vertices'
// true positions are used).
inline std::vector<float> shaken(const mesh_io::MeshData& m, double amount) {
  std::vector<float> out(m.positions.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = static_cast<float>(m.positions[i] + amount * (2 * uniform(i) - 1));
  return out;
}

inline double mean_edge_length(const mesh_io::MeshData& m) {
  double sum = 0;
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const std::size_t a = m.triangles[f], b = m.triangles[f % 3 == 2 ? f - 2 : f + 1];
    double squared = 0;
    for (std::size_t c = 0; c < 3; ++c)
      squared += (m.positions[3 * a + c] - m.positions[3 * b + c]) *
                 (m.positions[3 * a + c] - m.positions[3 * b + c]);
    sum += std::sqrt(squared);
  }
  return m.triangles.empty() ? 0 : sum / static_cast<double>(m.triangles.size());
}

// The part split 1 -> 4: every edge at its jittered point, each triangle into its three
// corners and its middle.
inline Part subdivide(const partial::Partial& part) {
  Part out;
  out.removed_area_fraction = part.removed_area_fraction;
  const mesh_io::MeshData& m = part.mesh;
  out.mesh.positions = m.positions;
  for (std::size_t v = 0; v < m.vertex_count(); ++v)
    out.original.push_back({part.original_vertex[v], part.original_vertex[v], 0});
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> split;
  auto edge_point = [&](std::uint32_t a, std::uint32_t b) {
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    const auto found = split.find(key);
    if (found != split.end()) return found->second;
    const std::uint32_t from = part.original_vertex[key.first],
                        to = part.original_vertex[key.second];
    const double t = jitter(from, to);
    for (std::size_t c = 0; c < 3; ++c)
      out.mesh.positions.push_back((1 - t) * m.positions[3 * std::size_t{key.first} + c] +
                                   t * m.positions[3 * std::size_t{key.second} + c]);
    const auto id = static_cast<std::uint32_t>(out.original.size());
    out.original.push_back({from, to, t});
    split.emplace(key, id);
    return id;
  };
  for (std::size_t f = 0; f < m.triangles.size(); f += 3) {
    const std::uint32_t a = m.triangles[f], b = m.triangles[f + 1], c = m.triangles[f + 2];
    const std::uint32_t ab = edge_point(a, b), bc = edge_point(b, c), ca = edge_point(c, a);
    for (const std::uint32_t v : {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca})
      out.mesh.triangles.push_back(v);
  }
  return out;
}

}  // namespace detail

namespace detail {

#ifdef BILATERAL_MAP_HAVE_MESHOPTIMIZER
// The fine mesh simplified to `faces` faces on `positions`, unused vertices dropped and the
// rest renumbered in order.
inline Part simplified(const Part& fine, const std::vector<float>& positions, std::size_t faces) {
  std::vector<unsigned int> kept(fine.mesh.triangles.size());
  // A target error of 1 (the whole extent) lets the face count decide where to stop.
  const std::size_t count = meshopt_simplify(
      kept.data(), fine.mesh.triangles.data(), fine.mesh.triangles.size(), positions.data(),
      fine.mesh.vertex_count(), 3 * sizeof(float), faces, 1.0f, 0, nullptr);
  kept.resize(count);
  std::vector<std::uint32_t> renumber(fine.mesh.vertex_count(), 0xffffffffu);
  for (const unsigned int v : kept) renumber[v] = 0;
  Part out;
  out.removed_area_fraction = fine.removed_area_fraction;
  for (std::size_t v = 0; v < renumber.size(); ++v) {
    if (renumber[v] != 0) continue;
    renumber[v] = static_cast<std::uint32_t>(out.original.size());
    out.original.push_back(fine.original[v]);
    const double* at = fine.mesh.positions.data() + 3 * v;
    out.mesh.positions.insert(out.mesh.positions.end(), at, at + 3);
  }
  for (const unsigned int v : kept) out.mesh.triangles.push_back(renumber[v]);
  return out;
}
#endif

// Whether the part builds as an orientable surface (with non-manifold faces dropped and
// coincident vertices welded, as build_options() does).
inline bool orientable(const Part& part) {
  bilateral_map::BuildOptions options = build_options();
  options.non_orientable = bilateral_map::NonOrientablePolicy::reject;
  return bilateral_map::Mesh<double, std::uint32_t>::build_strided(
             part.mesh.positions.data(), part.mesh.vertex_count(), 3 * sizeof(double),
             part.mesh.triangles.data(), part.mesh.triangles.size(), options)
      .ok();
}

}  // namespace detail

// The part re-tessellated at about its own density: subdivided once at jittered edge points,
// then simplified back to its face count on shaken positions (detail::shaken; the simplifier's
// borders move only along themselves, so cuts and holes keep their outline). The shake is a
// sixth of the part's mean edge, halved while the result is not orientable (a fold the
// simplifier made: on SCAPE, one holed part in a few at a sixth). False without meshoptimizer.
inline bool retessellate(const partial::Partial& part, Part& out) {
#ifdef BILATERAL_MAP_HAVE_MESHOPTIMIZER
  const Part fine = detail::subdivide(part);
  double shake = detail::mean_edge_length(part.mesh) / 6;
  for (int attempt = 0; attempt < 4; ++attempt, shake /= 2) {
    out = detail::simplified(fine, detail::shaken(fine.mesh, shake), part.mesh.triangles.size());
    if (detail::orientable(out)) break;
  }
  return true;
#else
  (void)part, (void)out;
  return false;
#endif
}

}  // namespace remesh

#endif  // BILATERAL_MAP_SUPPORT_REMESH_HPP_INCLUDED
