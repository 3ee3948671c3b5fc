// helpers.hpp - mesh construction shortcuts shared by the test files.

#ifndef BILATERAL_MAP_TESTS_HELPERS_HPP_INCLUDED
#define BILATERAL_MAP_TESTS_HELPERS_HPP_INCLUDED

#include <bilateral_map/bilateral_map.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../tools/shapes.hpp"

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

inline double l1(const double* a, const double* b, std::size_t n) {
  double s = 0;
  for (std::size_t k = 0; k < n; ++k) s += std::abs(a[k] - b[k]);
  return s;
}

#endif  // BILATERAL_MAP_TESTS_HELPERS_HPP_INCLUDED
