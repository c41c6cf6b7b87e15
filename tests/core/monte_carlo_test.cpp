// The trial runner: results in trial order and bit-identical whatever the thread count, seeds from
// (seed, index) only, progress once per trial, cancellation, and an exception carried to the
// caller.
#include "stereoguide/core/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>

namespace stereoguide {
namespace {

// A trial whose result depends on its seed through a long random computation, so any seed mix-up
// or slot mix-up shows in the bits.
double noisy_trial(const Trial& t) {
  std::mt19937_64 rng(t.seed);
  std::normal_distribution<double> n(0, 1);
  double acc = 0;
  for (int k = 0; k < 1000; ++k) acc += n(rng) * (k + 1) / (1.0 + acc * acc);
  return acc + 1e-3 * t.index;
}

TEST(MonteCarlo, BitIdenticalWhateverTheThreadCount) {
  const auto one = run_trials(200, 1, 42, noisy_trial);
  ASSERT_TRUE(one.ok());
  for (int threads : {2, 3, 8, 0}) {
    const auto many = run_trials(200, threads, 42, noisy_trial);
    ASSERT_TRUE(many.ok());
    ASSERT_EQ(many->size(), one->size());
    for (std::size_t i = 0; i < one->size(); ++i)
      EXPECT_EQ(std::memcmp(&(*one)[i], &(*many)[i], sizeof(double)), 0)
          << "trial " << i << " with " << threads << " threads";
  }
}

TEST(MonteCarlo, TrialSeedDependsOnSeedAndIndexOnly) {
  const auto run = run_trials(50, 4, 7, [](const Trial& t) { return t; });
  ASSERT_TRUE(run.ok());
  std::set<std::uint64_t> seeds;
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ((*run)[static_cast<std::size_t>(i)].index, i);
    EXPECT_EQ((*run)[static_cast<std::size_t>(i)].seed,
              trial_seed(7, static_cast<std::uint64_t>(i)));
    seeds.insert((*run)[static_cast<std::size_t>(i)].seed);
  }
  EXPECT_EQ(seeds.size(), 50u);  // distinct seeds
  EXPECT_NE(trial_seed(7, 0), trial_seed(8, 0));
  // The definition the experiments were seeded with before the runner existed.
  EXPECT_EQ(trial_seed(1, 0), splitmix64(1 ^ splitmix64(1)));
  EXPECT_EQ(splitmix64(0), 0xe220a8397b1dcdafULL);  // SplitMix64's first output from state 0
}

TEST(MonteCarlo, ReportsProgressOncePerTrial) {
  std::mutex m;
  std::vector<int> seen;
  const auto run = run_trials(30, 3, 1, [](const Trial& t) { return t.index; },
                              {.progress =
                                   [&](int done, int total) {
                                     const std::lock_guard lock(m);
                                     EXPECT_EQ(total, 30);
                                     seen.push_back(done);
                                   },
                               .stop = {}});
  ASSERT_TRUE(run.ok());
  std::sort(seen.begin(), seen.end());
  ASSERT_EQ(seen.size(), 30u);
  for (int i = 0; i < 30; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)], i + 1);
}

TEST(MonteCarlo, AStopRequestCancelsTheRun) {
  std::stop_source stop;
  std::atomic<int> ran{0};
  const auto run = run_trials(1000, 2, 1,
                              [&](const Trial& t) {
                                if (++ran == 10) stop.request_stop();
                                return t.index;
                              },
                              {.progress = {}, .stop = stop.get_token()});
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.reason(), TrialRunStop::cancelled);
  EXPECT_LT(ran.load(), 1000);
  EXPECT_GE(ran.load(), 10);
}

TEST(MonteCarlo, AnExceptionInATrialReachesTheCaller) {
  for (int threads : {1, 3}) {
    EXPECT_THROW((void)run_trials(100, threads, 1,
                                  [](const Trial& t) {
                                    if (t.index == 17) throw std::runtime_error("trial 17");
                                    return t.index;
                                  }),
                 std::runtime_error);
  }
}

TEST(MonteCarlo, ZeroTrialsIsAnEmptyRun) {
  const auto run = run_trials(0, 4, 1, [](const Trial& t) { return t.index; });
  ASSERT_TRUE(run.ok());
  EXPECT_TRUE(run->empty());
}

TEST(MonteCarlo, ThreadCountIsBoundedByTheWork) {
  EXPECT_EQ(trial_thread_count(8, 3), 3);
  EXPECT_EQ(trial_thread_count(2, 100), 2);
  EXPECT_EQ(trial_thread_count(4, 0), 1);
  EXPECT_GE(trial_thread_count(0, 100), 1);
}

}  // namespace
}  // namespace stereoguide
