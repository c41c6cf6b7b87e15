// Statistics of a sample, against values computed by hand, and the empty sample as nullopt.
#include "stereoguide/core/sample_statistics.hpp"

#include <gtest/gtest.h>

namespace stereoguide {
namespace {

TEST(SampleStatistics, PercentileInterpolatesLikeNumpy) {
  const std::vector<double> v{4, 1, 3, 2};  // sorted 1 2 3 4
  EXPECT_DOUBLE_EQ(*percentile(v, 0), 1);
  EXPECT_DOUBLE_EQ(*percentile(v, 1), 4);
  EXPECT_DOUBLE_EQ(*percentile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(*percentile(v, 0.95), 3.85);  // numpy.percentile([1,2,3,4], 95)
  EXPECT_DOUBLE_EQ(*percentile({7}, 0.95), 7);
}

TEST(SampleStatistics, EmptySampleHasNoStatistic) {
  EXPECT_FALSE(percentile({}, 0.5).has_value());
  EXPECT_FALSE(summarize_sample({}).has_value());
  EXPECT_FALSE(success_rate(0, 0).has_value());
}

TEST(SampleStatistics, SummaryOfASample) {
  const auto s = summarize_sample({2, 4, 4, 4, 5, 5, 7, 9});
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->count, 8);
  EXPECT_DOUBLE_EQ(s->mean, 5);
  EXPECT_DOUBLE_EQ(s->std, 2);  // the textbook population σ example
  EXPECT_DOUBLE_EQ(s->min, 2);
  EXPECT_DOUBLE_EQ(s->max, 9);
  // Two-pass σ: no cancellation for a large mean with a small spread.
  const auto t = summarize_sample({1e9 + 1, 1e9 + 2, 1e9 + 3});
  EXPECT_NEAR(t->std, std::sqrt(2.0 / 3.0), 1e-6);
}

TEST(SampleStatistics, SuccessRate) {
  EXPECT_DOUBLE_EQ(*success_rate(3, 4), 0.75);
  EXPECT_DOUBLE_EQ(*success_rate(0, 5), 0);
}

}  // namespace
}  // namespace stereoguide
