#pragma once
// The one trial runner of every Monte-Carlo study (DESIGN.md "Randomness", "Scale"): trials run in
// parallel on a pool the runner owns for the duration of the call, trial i gets a seed derived
// from (seed, i) only, and its result lands in slot i. So a run is bit-identical whatever the
// thread count and whatever order the trials finish in. No experiment owns a thread.
//
// It lives in core, not experiments, because calib's hand-eye study (below experiments in the
// layering) runs on it too.
//
//   auto run = run_trials(trials, threads, seed, [&](const Trial& t) { return one_trial(t.seed); },
//                         {.progress = bar.callback(), .stop = {}});
//   if (!run) return ...;           // only with a stop token: the run was cancelled
//   summarize(run.value());
#include <cstdint>
#include <exception>
#include <functional>
#include <optional>
#include <stop_token>
#include <type_traits>
#include <utility>
#include <vector>

#include "stereoguide/core/progress.hpp"
#include "stereoguide/core/result.hpp"

namespace stereoguide {

// SplitMix64's output function (Steele, Lea & Flood 2014): a bijection of 64-bit integers whose
// outputs of consecutive inputs are statistically independent; used to seed trial generators.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The seed of trial `index` of a run seeded with `seed`: depends on (seed, index) only.
constexpr std::uint64_t trial_seed(std::uint64_t seed, std::uint64_t index) {
  return splitmix64(seed ^ splitmix64(index + 1));
}

// What a trial function is given.
struct Trial {
  int index = 0;           // 0 .. count - 1
  std::uint64_t seed = 0;  // trial_seed(run seed, index)
};

// Optional listeners of a run.
struct TrialHooks {
  ProgressCallback progress;  // (done, count) after each finished trial; called from workers
  std::stop_token stop;       // a requested stop ends the run after the trials under way
};

enum class TrialRunStop { cancelled };

// The number of worker threads for `jobs` trials when `requested` were asked for (0 or less: one
// per core), at least 1 and at most max(jobs, 1).
int trial_thread_count(int requested, int jobs);

// Runs job(i) for i in [0, count) on trial_thread_count(threads, count) threads. Returns false if
// hooks.stop was requested before every job ran. The first exception a job throws stops the
// others from starting and is rethrown here, after every worker has joined.
bool run_indexed(int count, int threads, const std::function<void(int)>& job,
                 const TrialHooks& hooks = {});

// Runs trial_fn(Trial{i, trial_seed(seed, i)}) for i in [0, count) and returns the results in
// trial order; a Failure (TrialRunStop::cancelled) when hooks.stop ended the run early.
// Precondition: count >= 0.
template <class F>
auto run_trials(int count, int threads, std::uint64_t seed, F&& trial_fn,
                const TrialHooks& hooks = {})
    -> Result<std::vector<std::invoke_result_t<F&, const Trial&>>, TrialRunStop> {
  using T = std::invoke_result_t<F&, const Trial&>;
  SG_EXPECTS(count >= 0);
  std::vector<std::optional<T>> slots(static_cast<std::size_t>(count));
  const bool complete = run_indexed(
      count, threads,
      [&](int i) {
        slots[static_cast<std::size_t>(i)].emplace(
            trial_fn(Trial{.index = i, .seed = trial_seed(seed, static_cast<std::uint64_t>(i))}));
      },
      hooks);
  if (!complete) return Failure<TrialRunStop>{TrialRunStop::cancelled, "the run was cancelled"};
  std::vector<T> out;
  out.reserve(slots.size());
  for (auto& s : slots) out.push_back(std::move(*s));
  return out;
}

}  // namespace stereoguide
