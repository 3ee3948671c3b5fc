// figure.hpp - a procedural articulated figure for the demo: torso, head, arms and legs as
// one closed manifold surface, posable by bending its joints without changing connectivity.
//
// The surface is the zero level of a smooth union of capsules, polygonised by marching
// tetrahedra (which, unlike marching cubes, has no ambiguous cases: the result is a closed
// 2-manifold). Posing rotates each limb about its joint, blended smoothly across the joint,
// so the deformation is nearly isometric and vertex i of every pose is the same point.

#ifndef BILATERAL_MAP_SUPPORT_FIGURE_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_FIGURE_HPP_INCLUDED

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "mesh_io.hpp"

namespace figure {

using Vec = std::array<double, 3>;

inline Vec operator+(Vec a, Vec b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec operator-(Vec a, Vec b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec operator*(double s, Vec a) { return {s * a[0], s * a[1], s * a[2]}; }
inline double dot(Vec a, Vec b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec cross(Vec a, Vec b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

struct Capsule {
  Vec a, b;
  double radius;
};

// A limb rotates about `joint` around `axis`; vertices beyond the joint along `direction`
// follow fully, those behind it not at all, with a smooth blend of half-width `blend`.
struct Limb {
  Vec joint, direction, axis;
  double blend;
};

// Body parts, y up, about 2 units tall. Limbs: 0 left arm, 1 right arm, 2 left leg, 3 right leg.
inline std::vector<Capsule> body() {
  return {{{0, 0.95, 0}, {0, 1.45, 0}, 0.22},           // torso
          {{0, 1.55, 0}, {0, 1.62, 0}, 0.09},           // neck
          {{0, 1.82, 0}, {0, 1.86, 0}, 0.16},           // head
          {{0.2, 1.42, 0}, {0.95, 1.15, 0}, 0.08},      // left arm
          {{-0.2, 1.42, 0}, {-0.95, 1.15, 0}, 0.08},    // right arm
          {{0.11, 0.95, 0}, {0.2, 0.06, 0}, 0.095},     // left leg
          {{-0.11, 0.95, 0}, {-0.2, 0.06, 0}, 0.095}};  // right leg
}

inline std::vector<Limb> limbs() {
  return {{{0.22, 1.42, 0}, {1, -0.36, 0}, {0, 0, 1}, 0.12},
          {{-0.22, 1.42, 0}, {-1, -0.36, 0}, {0, 0, 1}, 0.12},
          {{0.11, 0.9, 0}, {0.1, -1, 0}, {1, 0, 0}, 0.12},
          {{-0.11, 0.9, 0}, {-0.1, -1, 0}, {1, 0, 0}, 0.12}};
}

inline double capsule_distance(const Capsule& c, const Vec& p) {
  const Vec ab = c.b - c.a;
  const double t = std::clamp(dot(p - c.a, ab) / std::max(dot(ab, ab), 1e-12), 0.0, 1.0);
  const Vec d = p - (c.a + t * ab);
  return std::sqrt(dot(d, d)) - c.radius;
}

// Smooth union: a polynomial soft minimum that rounds the joints.
inline double soft_min(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1 - h);
}

inline double body_distance(const Vec& p) {
  double d = 1e9;
  for (const auto& c : body()) d = soft_min(d, capsule_distance(c, p), 0.06);
  return d;
}

// Marching tetrahedra on a grid of spacing h; triangles face outwards.
inline mesh_io::MeshData make(double h = 0.055) {
  const Vec low = {-1.15, -0.12, -0.3}, high = {1.15, 2.1, 0.3};
  const int nx = static_cast<int>((high[0] - low[0]) / h) + 2,
            ny = static_cast<int>((high[1] - low[1]) / h) + 2,
            nz = static_cast<int>((high[2] - low[2]) / h) + 2;
  auto index = [&](int i, int j, int k) {
    return (static_cast<std::int64_t>(k) * ny + j) * nx + i;
  };
  std::vector<double> value(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) *
                            static_cast<std::size_t>(nz));
  auto point = [&](std::int64_t g) {
    const int i = static_cast<int>(g % nx), j = static_cast<int>((g / nx) % ny),
              k = static_cast<int>(g / (static_cast<std::int64_t>(nx) * ny));
    return Vec{low[0] + i * h, low[1] + j * h, low[2] + k * h};
  };
  for (std::int64_t g = 0; g < static_cast<std::int64_t>(value.size()); ++g) {
    double v = body_distance(point(g));
    if (v == 0) v = 1e-12;  // no vertex exactly on the surface: every crossing is proper
    value[static_cast<std::size_t>(g)] = v;
  }
  mesh_io::MeshData m;
  std::unordered_map<std::uint64_t, std::uint32_t> crossing;  // grid edge -> surface vertex
  auto vertex_on = [&](std::int64_t a, std::int64_t b) {
    const std::uint64_t key = static_cast<std::uint64_t>(std::min(a, b)) * 0x100000000ull +
                              static_cast<std::uint64_t>(std::max(a, b));
    const auto it = crossing.find(key);
    if (it != crossing.end()) return it->second;
    const double va = value[static_cast<std::size_t>(a)], vb = value[static_cast<std::size_t>(b)];
    const Vec p = point(a) + (va / (va - vb)) * (point(b) - point(a));
    m.positions.insert(m.positions.end(), p.begin(), p.end());
    const std::uint32_t id = static_cast<std::uint32_t>(m.positions.size() / 3 - 1);
    crossing.emplace(key, id);
    return id;
  };
  auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, const Vec& outward) {
    const Vec pa = {m.positions[3 * a], m.positions[3 * a + 1], m.positions[3 * a + 2]};
    const Vec pb = {m.positions[3 * b], m.positions[3 * b + 1], m.positions[3 * b + 2]};
    const Vec pc = {m.positions[3 * c], m.positions[3 * c + 1], m.positions[3 * c + 2]};
    if (dot(cross(pb - pa, pc - pa), outward) < 0) std::swap(b, c);
    m.triangles.insert(m.triangles.end(), {a, b, c});
  };
  // The six tetrahedra of a cube around its main diagonal (corner 0 to corner 6).
  static const int tets[6][4] = {{0, 5, 1, 6}, {0, 1, 2, 6}, {0, 2, 3, 6},
                                 {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}};
  static const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                   {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        std::int64_t g[8];
        for (int c = 0; c < 8; ++c)
          g[c] = index(i + corner[c][0], j + corner[c][1], k + corner[c][2]);
        for (const auto& t : tets) {
          std::int64_t in[4], out[4];
          int n_in = 0, n_out = 0;
          for (int c = 0; c < 4; ++c) {
            const std::int64_t v = g[t[c]];
            if (value[static_cast<std::size_t>(v)] < 0)
              in[n_in++] = v;
            else
              out[n_out++] = v;
          }
          if (n_in == 0 || n_in == 4) continue;
          // Outward = from the inside corners towards the outside ones.
          Vec centre_in{0, 0, 0}, centre_out{0, 0, 0};
          for (int c = 0; c < n_in; ++c) centre_in = centre_in + (1.0 / n_in) * point(in[c]);
          for (int c = 0; c < n_out; ++c) centre_out = centre_out + (1.0 / n_out) * point(out[c]);
          const Vec outward = centre_out - centre_in;
          if (n_in == 1 || n_in == 3) {
            const std::int64_t apex = n_in == 1 ? in[0] : out[0];
            const std::int64_t* others = n_in == 1 ? out : in;
            emit(vertex_on(apex, others[0]), vertex_on(apex, others[1]), vertex_on(apex, others[2]),
                 outward);
          } else {
            const std::uint32_t a = vertex_on(in[0], out[0]), b = vertex_on(in[0], out[1]),
                                c = vertex_on(in[1], out[1]), d = vertex_on(in[1], out[0]);
            emit(a, b, c, outward);
            emit(a, c, d, outward);
          }
        }
      }
  return m;
}

// Rotates p about the unit axis through the origin by angle (Rodrigues).
inline Vec rotate(const Vec& p, const Vec& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return c * p + s * cross(axis, p) + (dot(axis, p) * (1 - c)) * axis;
}

// The figure with limb l bent by angles[l] radians about its joint. A limb moves the vertices
// whose nearest body part is that limb, with a weight that rises smoothly from 0 at the joint
// to 1 at 2 * blend along the limb, so nothing tears where parts meet.
inline mesh_io::MeshData pose(const mesh_io::MeshData& rest, const std::array<double, 4>& angles) {
  mesh_io::MeshData out = rest;
  const auto parts = limbs();
  const auto capsules = body();
  for (std::size_t v = 0; v < rest.vertex_count(); ++v) {
    const Vec p = {rest.positions[3 * v], rest.positions[3 * v + 1], rest.positions[3 * v + 2]};
    std::size_t nearest = 0;
    for (std::size_t c = 1; c < capsules.size(); ++c)
      if (capsule_distance(capsules[c], p) < capsule_distance(capsules[nearest], p)) nearest = c;
    if (nearest < 3) continue;  // torso, neck, head stay
    const Limb& limb = parts[nearest - 3];
    const Vec dir = (1 / std::sqrt(dot(limb.direction, limb.direction))) * limb.direction;
    const double w = std::clamp(dot(p - limb.joint, dir) / (2 * limb.blend), 0.0, 1.0);
    const Vec moved =
        limb.joint + rotate(p - limb.joint, limb.axis, w * w * (3 - 2 * w) * angles[nearest - 3]);
    for (std::size_t k = 0; k < 3; ++k) out.positions[3 * v + k] = moved[k];
  }
  return out;
}

}  // namespace figure

#endif  // BILATERAL_MAP_SUPPORT_FIGURE_HPP_INCLUDED
