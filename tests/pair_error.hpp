// pair_error.hpp - the error of a dense map against ground truth, for the checks run beside the
// datasets (tosca_match, scape_match).

#ifndef BILATERAL_MAP_TESTS_PAIR_ERROR_HPP_INCLUDED
#define BILATERAL_MAP_TESTS_PAIR_ERROR_HPP_INCLUDED

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "cli.hpp"

// The mean normalised geodesic error of `map` at every `step`-th common point: vertex on_a[i]
// of A is vertex on_b[i] of B; unmatched counts 1; by the edge graph's distances on B over
// sqrt(area(B)), each at most 1.
inline double pair_error(const cli::MeshD& b,
                         const bilateral_map::DenseCorrespondence<double, std::uint32_t>& map,
                         const std::vector<std::uint32_t>& on_a,
                         const std::vector<std::uint32_t>& on_b, std::size_t step) {
  const double unit = std::sqrt(static_cast<double>(b.total_area()));
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < std::min(on_a.size(), on_b.size()); i += step, ++count) {
    if (on_a[i] >= map.image.size() || map.image[on_a[i]] == map.unmatched) {
      sum += 1;
      continue;
    }
    auto d = bilateral_map::geodesic_distances(b, std::vector<std::uint32_t>{on_b[i]});
    if (!d) std::fprintf(stderr, "%s\n", d.status().message().c_str()), std::exit(2);
    sum += std::min(1.0, static_cast<double>((*d)[map.image[on_a[i]]]) / unit);
  }
  return count ? sum / static_cast<double>(count) : 1.0;
}

#endif  // BILATERAL_MAP_TESTS_PAIR_ERROR_HPP_INCLUDED
