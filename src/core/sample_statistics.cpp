#include "stereoguide/core/sample_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace stereoguide {

std::optional<double> percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const double pos = p * (static_cast<double>(v.size()) - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::optional<SampleSummary> summarize_sample(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  SampleSummary s;
  s.count = static_cast<int>(v.size());
  s.min = s.max = v.front();
  double sum = 0;
  for (double x : v) {
    sum += x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
  }
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(ss / static_cast<double>(v.size()));
  return s;
}

std::optional<double> success_rate(int successes, int trials) {
  if (trials <= 0) return std::nullopt;
  return static_cast<double>(successes) / static_cast<double>(trials);
}

}  // namespace stereoguide
