// helpers.hpp - mesh construction shortcuts shared by the test files.

#ifndef BILATERAL_MAP_TESTS_HELPERS_HPP_INCLUDED
#define BILATERAL_MAP_TESTS_HELPERS_HPP_INCLUDED

#include <bilateral_map/bilateral_map.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "shapes.hpp"
#ifdef BILATERAL_MAP_USE_INSTANCES
#include "instances.hpp"  // the library's templates, compiled once for the whole build
#endif

namespace bm = bilateral_map;
using MeshD = bm::Mesh<double, std::uint32_t>;

template <class Scalar = double, class Index = std::uint32_t>
bm::Result<bm::Mesh<Scalar, Index>> build(const mesh_io::MeshData& data,
                                          const bm::BuildOptions& options = {}) {
  std::vector<Index> indices(data.triangles.begin(), data.triangles.end());
  return bm::Mesh<Scalar, Index>::build_strided(data.positions.data(), data.vertex_count(),
                                                3 * sizeof(double), indices.data(), indices.size(),
                                                options);
}

inline MeshD build_ok(const mesh_io::MeshData& data, const bm::BuildOptions& options = {}) {
  auto mesh = build(data, options);
  REQUIRE_MESSAGE(mesh.ok(), mesh.status().message());
  return std::move(*mesh);
}

// Graph distance on shapes::grid (spacing h) from vertex (0, 0) to offset (a, b): with every
// square cut by its (+1, +1) diagonal, steps along the diagonal cost sqrt 2 and help only
// when a and b have the same sign.
inline double grid_distance(int a, int b, double h = 1.0) {
  const int x = std::abs(a), y = std::abs(b);
  if ((a >= 0) == (b >= 0) || a == 0 || b == 0)
    return h * (std::abs(x - y) + std::sqrt(2.0) * std::min(x, y));
  return h * (x + y);
}

// The blob most tests describe: level 3, jittered.
inline mesh_io::MeshData test_blob() { return shapes::jittered(shapes::blob(3), 0.004, 11); }

inline double l1(const double* a, const double* b, std::size_t n) {
  double s = 0;
  for (std::size_t k = 0; k < n; ++k) s += std::abs(a[k] - b[k]);
  return s;
}

#endif  // BILATERAL_MAP_TESTS_HELPERS_HPP_INCLUDED
