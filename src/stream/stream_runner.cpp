#include "stereoguide/stream/stream_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace stereoguide::stream {
using Clock = std::chrono::steady_clock;

double StreamSummary::pairs_per_s() const { return wall_s > 0 ? processed / wall_s : 0.0; }

StreamSummary run_stream(PairStream& stream, const RunOptions& options,
                         const std::function<PairOutcome(const StreamPair&)>& process) {
  SG_EXPECTS(options.every >= 1);
  StreamSummary s;
  const auto start = Clock::now();
  const auto stop_requested = [&] { return options.stop && options.stop->load(); };
  while (!stop_requested() && !(options.max_frames && s.processed >= *options.max_frames)) {
    auto pair = stream.next();
    if (!pair) break;
    ++s.read;
    if (pair->frame % options.every != 0) continue;
    ++s.processed;
    const auto t0 = Clock::now();
    const PairOutcome outcome = process(*pair);
    const double processing_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (pair->images) {
      ++s.used;
      s.with_detection += outcome.detection ? 1 : 0;
    } else {
      ++s.errors;
    }
    s.decode_ms.push_back(pair->decode_ms);
    s.processing_ms.push_back(processing_ms);
    s.latency_ms.push_back(pair->decode_ms + processing_ms);
  }
  s.stopped = stop_requested();
  s.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return s;
}

std::optional<double> percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const double rank = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

std::string summary_text(const StreamSummary& s) {
  char line[512];
  std::snprintf(line, sizeof line,
                "stream: %d pairs read, %d processed, %d used, %d with a detection, %d errors%s; "
                "%.1f pairs/s",
                s.read, s.processed, s.used, s.with_detection, s.errors,
                s.stopped ? " (stopped on request)" : "", s.pairs_per_s());
  std::string text = line;
  if (!s.latency_ms.empty()) {
    std::snprintf(line, sizeof line,
                  "; latency p50 %.1f ms, p95 %.1f ms, max %.1f ms (median decode %.1f ms, "
                  "processing %.1f ms)",
                  *percentile(s.latency_ms, 50), *percentile(s.latency_ms, 95),
                  *percentile(s.latency_ms, 100), *percentile(s.decode_ms, 50),
                  *percentile(s.processing_ms, 50));
    text += line;
  }
  return text;
}

}  // namespace stereoguide::stream
