#include "stereoguide/core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace stereoguide {

namespace {
constexpr int kBarWidth = 28;
// Redrawing more often than this only costs terminal bandwidth.
constexpr auto kMinRedraw = std::chrono::milliseconds(100);
}  // namespace

bool ProgressBar::stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::string label, int total, bool enabled, std::ostream* out)
    : label_(std::move(label)),
      total_(std::max(total, 0)),
      enabled_(enabled),
      out_(out ? out : &std::cerr),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::tick(int n) {
  std::lock_guard lock(mutex_);
  done_ = std::min(total_, done_ + n);
  draw_locked();
}

void ProgressBar::set(int done) {
  std::lock_guard lock(mutex_);
  done_ =
      std::clamp(done, done_, total_);  // callbacks from several threads may arrive out of order
  draw_locked();
}

ProgressCallback ProgressBar::callback() {
  return [this](int done, int /*total*/) { set(done); };
}

void ProgressBar::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (enabled_ && drawn_) {
    last_draw_ = {};
    *out_ << '\r' << line_locked() << '\n' << std::flush;
  }
}

std::string ProgressBar::line() const {
  std::lock_guard lock(mutex_);
  return line_locked();
}

std::string ProgressBar::line_locked() const {
  const double fraction = total_ > 0 ? static_cast<double>(done_) / total_ : 1.0;
  const int filled = static_cast<int>(std::lround(fraction * kBarWidth));
  std::string s = label_;
  s += " [";
  s.append(static_cast<std::size_t>(filled), '#');
  s.append(static_cast<std::size_t>(kBarWidth - filled), '.');
  s += "] ";
  s += std::to_string(done_);
  s += '/';
  s += std::to_string(total_);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (done_ >= total_) {
    s += "  done in ";
    s += format_duration(elapsed);
  } else if (done_ > 0) {
    s += "  ETA ";
    s += format_duration(elapsed / done_ * (total_ - done_));
  }
  return s;
}

void ProgressBar::draw_locked() {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && done_ < total_ && now - last_draw_ < kMinRedraw) return;
  last_draw_ = now;
  drawn_ = true;
  // Pad so a shorter line fully overwrites a longer previous one.
  *out_ << '\r' << line_locked() << "    " << std::flush;
}

std::string format_duration(double seconds) {
  char buffer[64];
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 10) {
    std::snprintf(buffer, sizeof buffer, "%.1f s", seconds);
  } else if (seconds < 60) {
    std::snprintf(buffer, sizeof buffer, "%.0f s", seconds);
  } else {
    const long total = std::lround(seconds);
    std::snprintf(buffer, sizeof buffer, "%ld min %02ld s", total / 60, total % 60);
  }
  return buffer;
}

}  // namespace stereoguide
