// partial.hpp - deterministic partial versions of a mesh, with the map back to the original.
//
// The evaluation cuts shapes by a plane or punches holes in them, keeps the largest connected
// piece, and carries the ground truth over through `original_vertex`.

#ifndef BILATERAL_MAP_SUPPORT_PARTIAL_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_PARTIAL_HPP_INCLUDED

#include <bilateral_map/bilateral_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "mesh_io.hpp"

namespace partial {

// How partial shapes are built: a cut can leave an edge with more than two faces.
inline bilateral_map::BuildOptions build_options() {
  bilateral_map::BuildOptions options;
  options.non_manifold = bilateral_map::NonManifoldPolicy::drop_faces;
  return options;
}

struct Partial {
  mesh_io::MeshData mesh;
  std::vector<std::uint32_t> original_vertex;  // per vertex of `mesh`
  double removed_area_fraction = 0;  // of the original surface, after keeping the largest piece
};

namespace detail {

inline std::array<double, 3> face_centroid(const mesh_io::MeshData& m, std::size_t f) {
  std::array<double, 3> c{0, 0, 0};
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t a = 0; a < 3; ++a)
      c[a] += m.positions[3 * std::size_t{m.triangles[3 * f + k]} + a] / 3;
  return c;
}

inline double face_area(const mesh_io::MeshData& m, std::size_t f) {
  const double* a = &m.positions[3 * std::size_t{m.triangles[3 * f]}];
  const double* b = &m.positions[3 * std::size_t{m.triangles[3 * f + 1]}];
  const double* c = &m.positions[3 * std::size_t{m.triangles[3 * f + 2]}];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
               v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2],
               z = u[0] * v[1] - u[1] * v[0];
  return 0.5 * std::sqrt(x * x + y * y + z * z);
}

// The axis of largest spread of the vertices (power iteration on the covariance).
inline std::array<double, 3> principal_axis(const mesh_io::MeshData& m) {
  const std::size_t n = m.vertex_count();
  double mean[3] = {0, 0, 0};
  for (std::size_t v = 0; v < n; ++v)
    for (std::size_t a = 0; a < 3; ++a) mean[a] += m.positions[3 * v + a] / static_cast<double>(n);
  double cov[3][3] = {{0}};
  for (std::size_t v = 0; v < n; ++v)
    for (std::size_t a = 0; a < 3; ++a)
      for (std::size_t b = 0; b < 3; ++b)
        cov[a][b] += (m.positions[3 * v + a] - mean[a]) * (m.positions[3 * v + b] - mean[b]);
  std::array<double, 3> axis{1, 0.5, 0.25};
  for (int it = 0; it < 100; ++it) {
    std::array<double, 3> next{0, 0, 0};
    for (std::size_t a = 0; a < 3; ++a)
      for (std::size_t b = 0; b < 3; ++b) next[a] += cov[a][b] * axis[b];
    const double len = std::sqrt(next[0] * next[0] + next[1] * next[1] + next[2] * next[2]);
    if (!(len > 0)) break;
    for (std::size_t a = 0; a < 3; ++a) axis[a] = next[a] / len;
  }
  // A fixed sign: the component of largest magnitude is positive.
  std::size_t big = 0;
  for (std::size_t a = 1; a < 3; ++a)
    if (std::abs(axis[a]) > std::abs(axis[big])) big = a;
  if (axis[big] < 0)
    for (double& c : axis) c = -c;
  return axis;
}

}  // namespace detail

// The faces kept, reduced to the largest connected piece (by area), with vertices renumbered.
inline Partial keep_faces(const mesh_io::MeshData& original, const std::vector<char>& keep) {
  mesh_io::MeshData sub;
  sub.positions = original.positions;
  for (std::size_t f = 0; f < keep.size(); ++f) {
    if (keep[f])
      sub.triangles.insert(sub.triangles.end(),
                           original.triangles.begin() + static_cast<std::ptrdiff_t>(3 * f),
                           original.triangles.begin() + static_cast<std::ptrdiff_t>(3 * f + 3));
  }
  Partial out;
  double total_area = 0;
  for (std::size_t f = 0; f < original.triangles.size() / 3; ++f)
    total_area += detail::face_area(original, f);
  bilateral_map::BuildOptions options;
  options.non_manifold = bilateral_map::NonManifoldPolicy::drop_faces;
  auto mesh = bilateral_map::Mesh<double, std::uint32_t>::build_strided(
      sub.positions.data(), sub.vertex_count(), 24, sub.triangles.data(), sub.triangles.size(),
      options);
  if (!mesh) return out;
  std::vector<double> area(mesh->component_count(), 0.0);
  for (std::size_t f = 0; f < mesh->face_count(); ++f)
    area[mesh->face_component(f)] += mesh->face_area(f);
  const std::size_t best =
      static_cast<std::size_t>(std::max_element(area.begin(), area.end()) - area.begin());
  std::vector<std::uint32_t> renumber(original.vertex_count(), 0xffffffffu);
  double kept_area = 0;
  for (std::size_t f = 0; f < mesh->face_count(); ++f) {
    const auto t = mesh->face_vertices(f);
    if (mesh->face_component(f) != best) continue;
    kept_area += mesh->face_area(f);
    for (std::uint32_t v : t) {
      if (renumber[v] == 0xffffffffu) {
        renumber[v] = static_cast<std::uint32_t>(out.original_vertex.size());
        out.original_vertex.push_back(v);
        out.mesh.positions.insert(out.mesh.positions.end(), &original.positions[3 * std::size_t{v}],
                                  &original.positions[3 * std::size_t{v}] + 3);
      }
      out.mesh.triangles.push_back(renumber[v]);
    }
  }
  out.removed_area_fraction = 1 - kept_area / total_area;
  return out;
}

// Removes faces in the given order (face ids, first removed first) until `fraction` of
// `total_area` is gone, then keeps the largest piece.
inline Partial remove_in_order(const mesh_io::MeshData& m,
                               const std::vector<std::pair<double, std::size_t>>& order,
                               double fraction, double total_area) {
  std::vector<char> keep(m.triangles.size() / 3, 1);
  double removed = 0;
  for (const auto& entry : order) {
    if (removed >= fraction * total_area) break;
    keep[entry.second] = 0;
    removed += detail::face_area(m, entry.second);
  }
  return keep_faces(m, keep);
}

// Removes the end of the shape along its principal axis: the faces whose centroids lie
// beyond the plane that leaves `fraction` of the area on the far side.
inline Partial cut_by_plane(const mesh_io::MeshData& m, double fraction) {
  const auto axis = detail::principal_axis(m);
  const std::size_t nf = m.triangles.size() / 3;
  std::vector<std::pair<double, std::size_t>> height(nf);
  double total = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const auto c = detail::face_centroid(m, f);
    height[f] = {c[0] * axis[0] + c[1] * axis[1] + c[2] * axis[2], f};
    total += detail::face_area(m, f);
  }
  std::sort(height.rbegin(), height.rend());
  return remove_in_order(m, height, fraction, total);
}

// The faces (input ids) by geodesic distance to the nearest of farthest-point samples
// [first, last) (sample 0 is the arbitrary seed), nearest first, with the total area; empty
// when the mesh or its samples cannot be made.
inline std::vector<std::pair<double, std::size_t>> faces_by_distance(const mesh_io::MeshData& m,
                                                                     std::size_t first,
                                                                     std::size_t last,
                                                                     double& total) {
  using MeshD = bilateral_map::Mesh<double, std::uint32_t>;
  std::vector<std::pair<double, std::size_t>> order;
  total = 0;
  auto mesh = MeshD::build_strided(m.positions.data(), m.vertex_count(), 24, m.triangles.data(),
                                   m.triangles.size(), build_options());
  if (!mesh) return order;
  auto samples = bilateral_map::farthest_point_fields(*mesh, last);
  if (!samples) return order;
  const std::vector<std::uint32_t> centres(samples->sources.begin() + static_cast<long>(first),
                                           samples->sources.end());
  auto distance = bilateral_map::geodesic_distances(*mesh, centres);
  const auto face_distance = *bilateral_map::face_values(*mesh, *distance);
  for (std::size_t f = 0; f < mesh->face_count(); ++f) {
    order.push_back({face_distance[f], mesh->input_face(f)});
    total += mesh->face_area(f);
  }
  std::sort(order.begin(), order.end());
  return order;
}

// Removes `holes` geodesic balls centred at farthest-point samples 1..holes (sample 0 is the
// arbitrary seed), with one radius chosen so that they remove `fraction` of the area.
inline Partial punch_holes(const mesh_io::MeshData& m, std::size_t holes, double fraction) {
  double total = 0;
  const auto order = faces_by_distance(m, 1, holes + 1, total);
  if (order.empty()) return {};
  return remove_in_order(m, order, fraction, total);
}

// Keeps a geodesic ball of `fraction` of the area: the faces nearest to a centre (the
// farthest-point sample number `centre`, 1 the first after the arbitrary seed), then the
// largest piece.
inline Partial keep_ball(const mesh_io::MeshData& m, double fraction, std::size_t centre = 1) {
  double total = 0;
  auto order = faces_by_distance(m, centre, centre + 1, total);
  if (order.empty()) return {};
  std::reverse(order.begin(), order.end());  // farthest first: removed first
  return remove_in_order(m, order, 1 - fraction, total);
}

}  // namespace partial

#endif  // BILATERAL_MAP_SUPPORT_PARTIAL_HPP_INCLUDED
