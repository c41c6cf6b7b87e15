#pragma once
// Internal to experiments: summary statistics shared by the Monte-Carlo runners.
#include <algorithm>
#include <cmath>
#include <vector>

namespace stereoguide::experiments::detail {

// p-quantile (p in [0, 1]) by linear interpolation between order statistics (numpy's default);
// 0 for an empty sample.
inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = p * (static_cast<double>(v.size()) - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace stereoguide::experiments::detail
