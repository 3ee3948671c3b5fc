// stats.hpp - the benchmarks' summaries: medians and the fitted exponent of a power law.

#ifndef BILATERAL_MAP_BENCH_STATS_HPP_INCLUDED
#define BILATERAL_MAP_BENCH_STATS_HPP_INCLUDED

#include <algorithm>
#include <cmath>
#include <vector>

namespace stats {

// The upper median (0 for none).
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// The least-squares slope of log y against log x: time ~ size^exponent.
inline double fitted_exponent(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double lx = std::log(x[k]), ly = std::log(y[k]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace stats

#endif  // BILATERAL_MAP_BENCH_STATS_HPP_INCLUDED
