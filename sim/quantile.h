// The q-quantile of a sample, linearly interpolated between order statistics (q = 0.5 the median,
// 0.9 the p90); 0 for an empty sample. Shared by the figures that report medians and p90s
// (policy/probe, eval/versus_expert).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace tudp::sim {

inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace tudp::sim
