#include "cli_stream.hpp"

#include <atomic>
#include <csignal>
#include <iostream>

#include "cli_outputs.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/usage_error.hpp"
#include "stereoguide/stream/stream_runner.hpp"

namespace stereoguide::cli {
namespace {

std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

extern "C" void request_stop(int) { stop_requested.store(true); }

// SIGINT/SIGTERM end the run after the pair in hand (its record complete) for as long as this
// object lives; the default handlers come back afterwards.
class StopOnSignal {
 public:
  StopOnSignal() {
    stop_requested.store(false);
    previous_int_ = std::signal(SIGINT, request_stop);
    previous_term_ = std::signal(SIGTERM, request_stop);
  }
  ~StopOnSignal() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

 private:
  void (*previous_int_)(int) = SIG_DFL;
  void (*previous_term_)(int) = SIG_DFL;
};

nlohmann::json timestamp_json(const std::optional<double>& t_s) {
  return t_s ? nlohmann::json(*t_s) : nlohmann::json(nullptr);
}

}  // namespace

void add_source_options(CLI::App& cmd, SourceArgs& a) {
  cmd.add_option("--left", a.left,
                 "Left image, quoted glob ('l_*.png', natural order), video file, or camera "
                 "(index or /dev/videoN)");
  cmd.add_option("--right", a.right, "Right image, glob, video or camera, as --left");
  cmd.add_option("--stereo", a.stereo,
                 "One stream holding both views (video file or camera), split by --layout");
  cmd.add_option("--layout", a.layout,
                 "Layout of --stereo: side-by-side (left|right) or "
                 "top-bottom (left above right)")
      ->capture_default_str();
  cmd.add_option("--recording", a.recording,
                 "Recording folder in the EuRoC/ASL layout (cam0/data.csv, cam0/data/<ns>.png, "
                 "cam1/...): pairs matched by timestamp");
  cmd.add_option("--pair-tolerance-ms", a.pair_tolerance_ms,
                 "--recording: left and right timestamps at most this far apart form a pair; "
                 "frames without a partner are skipped and counted, never shifted")
      ->check(CLI::Range(0.0, 999.0))
      ->capture_default_str();
  cmd.add_option("--every", a.every, "Stream: process every N-th pair")
      ->check(CLI::Range(1, 1 << 30))
      ->capture_default_str();
  cmd.add_option("--max-frames", a.max_frames, "Stream: stop after N processed pairs (0: all)")
      ->check(CLI::Range(0, 1 << 30))
      ->capture_default_str();
  cmd.add_option("--json", a.json,
                 "Write the JSON here instead of stdout; for a stream, the JSON Lines are "
                 "written atomically when the run ends");
  cmd.add_option("--json-lines", a.json_lines,
                 "Stream: write the JSON Lines here as they come, one complete record per line "
                 "(a reader can follow the file)");
}

stream::SourceSpec source_spec(const SourceArgs& a) {
  return {.left = a.left,
          .right = a.right,
          .stereo = a.stereo,
          .layout = stream::parse_stereo_layout(a.layout),
          .recording = a.recording,
          .pair_tolerance_s = a.pair_tolerance_ms * 1e-3};
}

bool is_single_pair(const SourceArgs& a) {
  return a.json_lines.empty() && stream::is_single_pair(source_spec(a));
}

void add_source_inputs(OutputFiles& outputs, const SourceArgs& a) {
  if (a.left.empty() && a.right.empty() && a.stereo.empty() && a.recording.empty())
    throw UsageError("no source: give --left and --right, --stereo, or --recording", "--left");
  if (!a.left.empty()) outputs.add_input(a.left, "--left");
  if (!a.right.empty()) outputs.add_input(a.right, "--right");
  if (!a.stereo.empty()) outputs.add_input(a.stereo, "--stereo");
  if (!a.recording.empty()) {
    const std::filesystem::path dir(a.recording);
    outputs.add_input(dir / "cam0" / "data.csv", "--recording");
    outputs.add_input(dir / "cam1" / "data.csv", "--recording");
  }
}

Output& add_stream_output(OutputFiles& outputs, const SourceArgs& a) {
  if (!a.json.empty() && !a.json_lines.empty())
    throw UsageError(
        "give --json FILE (written at the end) or --json-lines FILE (streamed), "
        "not both",
        "--json/--json-lines");
  if (!a.json_lines.empty()) return outputs.add(a.json_lines, "--json-lines", {.streamed = true});
  return outputs.add(a.json.empty() ? "-" : a.json, "--json");
}

PerceptionFiles add_perception_files(OutputFiles& outputs, const std::string& rig_spec,
                                     const SourceArgs& src, const std::string& overlay_path) {
  const bool single = is_single_pair(src);
  if (single) {
    add_stereo_inputs(outputs, rig_spec, src.left, src.right);
  } else {
    add_rig_input(outputs, rig_spec);
    add_source_inputs(outputs, src);
    if (!overlay_path.empty())
      throw UsageError("takes one pair (two image files); a stream has no single overlay",
                       "--overlay");
  }
  Output* overlay = add_image_output(outputs, overlay_path, "--overlay");
  Output& json = single ? add_json_output(outputs, src.json) : add_stream_output(outputs, src);
  return {.single_pair = single, .overlay = overlay, .json = json};
}

void run_stream_command(const SourceArgs& a, const StereoRig& rig, Output& out,
                        const MeasurePair& measure) {
  stream::SourceSpec spec = source_spec(a);
  spec.image_size = rig.image_size();
  auto source = stream::open_pair_stream(spec);
  const StopOnSignal stop_on_signal;
  const stream::RunOptions options{
      .every = a.every,
      .max_frames = a.max_frames > 0 ? std::optional<int>(a.max_frames) : std::nullopt,
      .stop = &stop_requested};
  const auto write_notes = [&] {
    for (const std::string& note : source->notes()) std::cerr << "note: " << note << "\n";
  };
  stream::StreamSummary summary;
  try {
    summary = stream::run_stream(*source, options, [&](const stream::StreamPair& pair) {
      nlohmann::json record;
      bool detection = false;
      if (!pair.images) {
        record["error"] = pair.images.message();
      } else {
        try {
          Measurement m = measure(*pair.images);
          record = std::move(m.record);
          detection = m.detection;
        } catch (const Error& e) {
          record = {{"error", e.what()}};
        } catch (const cv::Exception& e) {
          record = {{"error", std::string("OpenCV: ") + e.what()}};
        }
      }
      record["frame"] = pair.frame;
      record["t_s"] = timestamp_json(pair.t_s);
      out.write(record.dump() + "\n");
      return stream::PairOutcome{.detection = detection};
    });
  } catch (const Error&) {
    write_notes();  // what was written stays complete; the error follows on stderr
    throw;
  }
  if (!out.written()) out.write("");  // an empty stream still gives its (empty) file
  write_notes();
  std::cerr << stream::summary_text(summary) << "\n";
}

}  // namespace stereoguide::cli
