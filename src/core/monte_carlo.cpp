#include "stereoguide/core/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

namespace stereoguide {

int trial_thread_count(int requested, int jobs) {
  const int wanted = requested > 0
                         ? requested
                         : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min(wanted, std::max(jobs, 1)));
}

bool run_indexed(int count, int threads, const std::function<void(int)>& job,
                 const TrialHooks& hooks) {
  SG_EXPECTS(count >= 0);
  std::atomic<int> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  auto work = [&] {
    for (int i = next++; i < count; i = next++) {
      if (failed || hooks.stop.stop_requested()) return;
      try {
        job(i);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
        return;
      }
      const int finished = ++done;
      if (hooks.progress) hooks.progress(finished, count);
    }
  };
  const int workers = trial_thread_count(threads, count);
  if (workers == 1) {
    work();  // no thread for a serial run: the caller's own stack, as a debugger expects
  } else {
    std::vector<std::jthread> pool;
    pool.reserve(static_cast<std::size_t>(workers));
    for (int w = 0; w < workers; ++w) pool.emplace_back(work);
  }  // the jthreads join here
  if (first_error) std::rethrow_exception(first_error);
  return done == count;
}

}  // namespace stereoguide
