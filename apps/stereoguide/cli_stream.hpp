#pragma once
// The source and stream options every perception command shares (docs/cli.md "Sources"), and
// the loop that turns a stream into JSON Lines: one record per pair with `frame`, `t_s` and the
// command's keys, or `error` for a pair that cannot be used; the summary on stderr at the end.
#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/core/output_files.hpp"
#include "stereoguide/robot/stereo_frame_source.hpp"
#include "stereoguide/stream/pair_stream.hpp"

namespace stereoguide::cli {

struct SourceArgs {
  std::string left, right, stereo, layout = "side-by-side", recording;
  double pair_tolerance_ms = 5;
  int every = 1;
  int max_frames = 0;  // 0: all
  std::string json, json_lines;
};

// Registers --left, --right, --stereo, --layout, --recording, --pair-tolerance-ms, --every,
// --max-frames, --json and --json-lines on `cmd`.
void add_source_options(CLI::App& cmd, SourceArgs& args);

// The library's source spec for these options (validated by stream::open_pair_stream); the rig's
// image size is set by run_stream_command.
stream::SourceSpec source_spec(const SourceArgs& args);

// One pair in, one JSON object out, as before streams: two image files and no --json-lines.
bool is_single_pair(const SourceArgs& args);

// Declares the inputs the source options name.
void add_source_inputs(OutputFiles& outputs, const SourceArgs& args);

// The JSON Lines output: --json-lines FILE streamed, --json FILE staged (atomic at commit), else
// stdout. Throws UsageError when both are given.
Output& add_stream_output(OutputFiles& outputs, const SourceArgs& args);

// Every file a perception command on any source touches, declared before any work: the rig and
// the source's inputs, the overlay (one pair only: a stream has none, a UsageError) and the JSON —
// one object for a single pair, JSON Lines for a stream.
struct PerceptionFiles {
  bool single_pair;
  Output* overlay;  // null when not asked for
  Output& json;
};
PerceptionFiles add_perception_files(OutputFiles& outputs, const std::string& rig_spec,
                                     const SourceArgs& source, const std::string& overlay_path);

// What a command does with one usable pair: its JSON keys, and whether it found something.
struct Measurement {
  nlohmann::json record;
  bool detection = false;
};
using MeasurePair = std::function<Measurement(const robot::StereoFrame&)>;

// Opens the source, runs every pair through `measure`, writes one record per line to `out`, ends
// at the stream's end, --max-frames, SIGINT or SIGTERM (the record being written is finished
// first), and prints the notes and summary on stderr. A Error or cv::Exception on one pair is
// that pair's `error` record; a source that fails as a whole throws after the last record.
void run_stream_command(const SourceArgs& args, const StereoRig& rig, Output& out,
                        const MeasurePair& measure);

}  // namespace stereoguide::cli
