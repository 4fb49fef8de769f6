// Statistics the benchmark commands share.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace mrmp::cli {

// The q-quantile of `v` (0 <= q <= 1), linearly interpolated between the two
// nearest order statistics; 0 for an empty sample.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace mrmp::cli
