#pragma once
// Summary statistics of Monte-Carlo samples, one definition for every study. A statistic of an
// empty sample is not a number: it is std::nullopt (JSON null, "—" in a table), never 0 or NaN,
// which a reader could take for a measurement (STYLE.md §6).
#include <optional>
#include <vector>

namespace stereoguide {

// p-quantile (p in [0, 1]) by linear interpolation between order statistics (numpy's default);
// nullopt for an empty sample.
std::optional<double> percentile(std::vector<double> sample, double p);

struct SampleSummary {
  int count = 0;
  double mean = 0;
  double std = 0;  // population standard deviation (divides by count)
  double min = 0;
  double max = 0;
};

// Mean, population σ, min and max; nullopt for an empty sample.
std::optional<SampleSummary> summarize_sample(const std::vector<double>& sample);

// successes / trials; nullopt when there were no trials.
std::optional<double> success_rate(int successes, int trials);

}  // namespace stereoguide
