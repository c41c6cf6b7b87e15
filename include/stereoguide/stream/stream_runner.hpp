#pragma once
// The loop every streaming command runs: read pairs, hand each used one to the command, time
// decode and processing, stop at the end, at --max-frames or when asked (SIGINT/SIGTERM), and
// summarise the run for stderr.
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/stream/pair_stream.hpp"

namespace stereoguide::stream {

struct RunOptions {
  int every = 1;                                 // process every N-th pair read (frame % N == 0)
  std::optional<int> max_frames = std::nullopt;  // stop after this many pairs processed
  const std::atomic<bool>* stop = nullptr;       // set (by a signal handler) to end after this pair
};

// What the command did with one pair: whether it found what it looks for.
struct PairOutcome {
  bool detection = false;
};

struct StreamSummary {
  int read = 0;            // pairs read from the source
  int processed = 0;       // handed to the command (after --every, before --max-frames)
  int used = 0;            // processed and readable
  int with_detection = 0;  // used, and the command found something
  int errors = 0;          // processed but unusable (error records)
  bool stopped = false;    // ended by a stop request
  double wall_s = 0;       // from the first read to the end
  std::vector<double> decode_ms, processing_ms, latency_ms;  // per processed pair
  double pairs_per_s() const;
};

// Runs `stream` through `process` (called for every processed pair, an error item included: the
// command writes its record). The command's Error on one pair is its own to catch.
StreamSummary run_stream(PairStream& stream, const RunOptions& options,
                         const std::function<PairOutcome(const StreamPair&)>& process);

// The p-th percentile (0..100, linear between order statistics); nullopt for no values.
std::optional<double> percentile(std::vector<double> values, double p);

// "stream: 20 pairs read, 20 used, 19 with a detection, 0 errors; 58.1 pairs/s; latency p50 … ms"
std::string summary_text(const StreamSummary& summary);

}  // namespace stereoguide::stream
