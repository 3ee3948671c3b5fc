// shapes.hpp - procedural triangle meshes for the tools, examples and tests (no files needed).
//
// Each shape's geometry is known in closed form, so tests can compare distances and areas
// with analytic values.

#ifndef BILATERAL_MAP_SUPPORT_SHAPES_HPP_INCLUDED
#define BILATERAL_MAP_SUPPORT_SHAPES_HPP_INCLUDED

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "mesh_io.hpp"

namespace shapes {

using mesh_io::MeshData;

// A flat (columns x rows)-square grid in the z = 0 plane with spacing h, vertex (i, j) at
// (i h, j h), id j (columns + 1) + i. Every square is split by its (+1, +1) diagonal, so
// graph distances have a closed form (see tests).
inline MeshData grid(int columns, int rows, double h = 1.0) {
  MeshData m;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= columns; ++i) m.positions.insert(m.positions.end(), {i * h, j * h, 0.0});
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (columns + 1) + i); };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.insert(m.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

inline std::uint32_t grid_vertex(int columns, int i, int j) {
  return static_cast<std::uint32_t>(j * (columns + 1) + i);
}

// An icosahedron subdivided `levels` times and projected to the sphere of `radius`.
inline MeshData icosphere(int levels, double radius = 1.0) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<std::array<double, 3>> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                          {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                          {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<std::uint32_t, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto middle = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back({(v[a][0] + v[b][0]) / 2, (v[a][1] + v[b][1]) / 2, (v[a][2] + v[b][2]) / 2});
      return midpoint[key] = static_cast<std::uint32_t>(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    for (const auto& tri : f) {
      const std::uint32_t a = middle(tri[0], tri[1]), b = middle(tri[1], tri[2]),
                          c = middle(tri[2], tri[0]);
      next.insert(next.end(), {{tri[0], a, c}, {tri[1], b, a}, {tri[2], c, b}, {a, b, c}});
    }
    f = std::move(next);
  }
  MeshData m;
  for (const auto& p : v) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    m.positions.insert(m.positions.end(),
                       {radius * p[0] / n, radius * p[1] / n, radius * p[2] / n});
  }
  for (const auto& tri : f) m.triangles.insert(m.triangles.end(), tri.begin(), tri.end());
  return m;
}

// An open cylinder of `radius` along z, `segments` around and `rings` bands of height h.
inline MeshData cylinder(int segments, int rings, double radius, double h) {
  MeshData m;
  const double pi = 3.14159265358979323846;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * pi * s / segments;
      m.positions.insert(m.positions.end(), {radius * std::cos(a), radius * std::sin(a), r * h});
    }
  auto id = [&](int s, int r) { return static_cast<std::uint32_t>(r * segments + (s % segments)); };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      m.triangles.insert(m.triangles.end(), {id(s, r), id(s + 1, r), id(s + 1, r + 1)});
      m.triangles.insert(m.triangles.end(), {id(s, r), id(s + 1, r + 1), id(s, r + 1)});
    }
  return m;
}

// A lumpy closed surface: an icosphere whose radius varies with direction, so that its
// bilateral maps differ from pair to pair (the built-in shape of bilateral_descriptors).
inline MeshData blob(int levels = 4) {
  MeshData m = icosphere(levels);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    double* p = &m.positions[3 * v];
    const double r =
        1.0 + 0.35 * std::sin(3 * p[0]) * std::cos(2 * p[1]) + 0.25 * p[2] * p[2] * p[2];
    p[0] *= 1.6 * r;
    p[1] *= r;
    p[2] *= 0.8 * r;
  }
  return m;
}

// Each triangle into four, new vertices at edge midpoints. With jitter > 0 each new vertex
// moves by up to jitter / 2 of its edge's length along each axis (a fixed pseudo-random
// sequence): exact midpoints make many shortest paths tie, so that the trees of p and q pick
// different ones and (p, q) and (q, p) stop sharing their search; real meshes have no such
// ties.
inline MeshData subdivide(const MeshData& m, double jitter = 0) {
  std::uint32_t state = 12345;
  auto unit = [&state] {  // uniform in [-0.5, 0.5]
    state = state * 1103515245u + 12345u;
    return static_cast<double>((state >> 8) & 0xffffu) / 65535.0 - 0.5;
  };
  MeshData out;
  out.positions = m.positions;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> middle;
  auto mid = [&](std::uint32_t a, std::uint32_t b) {
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    auto it = middle.find(key);
    if (it != middle.end()) return it->second;
    const std::uint32_t id = static_cast<std::uint32_t>(out.positions.size() / 3);
    double length = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const double d = m.positions[3 * std::size_t{a} + k] - m.positions[3 * std::size_t{b} + k];
      length += d * d;
    }
    length = std::sqrt(length);
    for (std::size_t k = 0; k < 3; ++k)
      out.positions.push_back(
          (m.positions[3 * std::size_t{a} + k] + m.positions[3 * std::size_t{b} + k]) / 2 +
          (jitter > 0 ? jitter * length * unit() : 0.0));
    middle[key] = id;
    return id;
  };
  for (std::size_t f = 0; f < m.triangles.size(); f += 3) {
    const std::uint32_t a = m.triangles[f], b = m.triangles[f + 1], c = m.triangles[f + 2];
    const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.triangles.insert(out.triangles.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
  }
  return out;
}

// Moves every vertex by a deterministic pseudo-random offset in [-amount, amount], so that
// shortest paths are unique (regular grids are full of ties).
inline MeshData jittered(MeshData data, double amount, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  for (double& c : data.positions) c += u(rng);
  return data;
}

}  // namespace shapes

#endif  // BILATERAL_MAP_SUPPORT_SHAPES_HPP_INCLUDED
