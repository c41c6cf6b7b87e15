#pragma once
// Progress of long runs on stderr (DESIGN.md: logs and progress go to stderr), as a bar with a
// count and an ETA, redrawn in place. Quiet when stderr is not a terminal, so logs and CI output
// stay clean. Thread-safe: Monte-Carlo trials finishing on worker threads may call tick().
#include <chrono>
#include <functional>
#include <mutex>
#include <ostream>
#include <string>

namespace stereoguide {

// What experiments accept: called once per finished unit of work with (done, total). Empty means
// nobody listens. Implementations must be thread-safe (ProgressBar::callback() is).
using ProgressCallback = std::function<void(int done, int total)>;

class ProgressBar {
 public:
  // enabled: draw at all; by default only when stderr is a terminal.
  ProgressBar(std::string label, int total, bool enabled = stderr_is_terminal(),
              std::ostream* out = nullptr);
  ~ProgressBar();  // finishes the line if it was drawn
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void tick(int n = 1);
  void set(int done);  // absolute count (from a ProgressCallback)
  void finish();
  // A callback that forwards (done, total) to set(); the bar must outlive its use.
  ProgressCallback callback();

  // The line as drawn (without the carriage return), for tests.
  std::string line() const;

  static bool stderr_is_terminal();

 private:
  void draw_locked();
  std::string line_locked() const;

  std::string label_;
  int total_ = 0;
  int done_ = 0;
  bool enabled_ = false;
  bool drawn_ = false;
  bool finished_ = false;
  std::ostream* out_ = nullptr;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
  mutable std::mutex mutex_;
};

// "1 min 05 s", "12 s", "0.4 s": durations for people.
std::string format_duration(double seconds);

}  // namespace stereoguide
