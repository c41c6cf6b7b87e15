#include "stereoguide/stream/pair_stream.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <regex>

#include "stereoguide/core/error.hpp"
#include "stereoguide/core/file_glob.hpp"
#include "stereoguide/core/quiet_opencv_log.hpp"
#include "stereoguide/stream/euroc_recording.hpp"
#include "stereoguide/stream/stereo_split.hpp"

namespace stereoguide::stream {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string size_text(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

enum class SourceKind { camera, images, video };

bool is_image_file_name(const std::string& s) {
  std::string ext = fs::path(s).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* e : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm", ".webp"})
    if (ext == e) return true;
  return false;
}

// A camera: all digits, or /dev/videoN. Its index, or nullopt.
std::optional<int> camera_index(const std::string& s) {
  static const std::regex pattern(R"((?:/dev/video)?([0-9]{1,6}))");
  std::smatch m;
  if (!std::regex_match(s, m, pattern)) return std::nullopt;
  return std::stoi(m[1].str());
}

SourceKind kind_of(const std::string& s, const char* option) {
  if (s.empty())
    throw Error("empty argument: give an image file or quoted glob, a video file or a camera",
                option);
  if (camera_index(s)) return SourceKind::camera;
  if (fs::is_directory(s))
    throw Error("'" + s + "' is a directory: give an image glob inside it (quoted, e.g. '" +
                    (fs::path(s) / "*.png").string() +
                    "'), a video file, a camera, or --recording for a recording folder",
                option);
  if (has_wildcard(s) || is_image_file_name(s)) return SourceKind::images;
  return SourceKind::video;
}

// Reads one image as 8-bit BGR (alpha dropped, grey expanded); a failure is the pair's fault.
Result<cv::Mat, PairFault> read_image(const fs::path& path) {
  cv::Mat image;
  try {
    image = cv::imread(path.string(), cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return Failure{PairFault::unreadable, "cannot decode " + path.string() + ": " + e.what()};
  }
  if (image.empty()) {
    std::error_code ec;
    const bool exists = fs::exists(path, ec);
    return Failure{PairFault::unreadable,
                   (exists ? "cannot read or decode image " : "image not found: ") + path.string()};
  }
  return image;
}

// Checks a decoded pair's sizes; the pair's fault when they differ.
Result<robot::StereoFrame, PairFault> checked_pair(robot::StereoFrame f,
                                                   const std::optional<cv::Size>& rig_size) {
  if (f.left.size() != f.right.size())
    return Failure{PairFault::size_mismatch, "left and right images differ in size (" +
                                                 size_text(f.left.size()) + " vs " +
                                                 size_text(f.right.size()) + ")"};
  if (rig_size && f.left.size() != *rig_size)
    return Failure{PairFault::size_mismatch, "image size " + size_text(f.left.size()) +
                                                 " differs from the rig's " + size_text(*rig_size)};
  return f;
}

// Pairs of image files: globs (no timestamps) or a recording (its timestamps).
class ImageListStream final : public PairStream {
 public:
  struct Entry {
    fs::path left, right;
    std::optional<double> t_s;
  };
  ImageListStream(std::vector<Entry> entries, std::optional<cv::Size> rig_size,
                  std::vector<std::string> notes)
      : entries_(std::move(entries)), rig_size_(rig_size), notes_(std::move(notes)) {}

  std::optional<StreamPair> next() override {
    if (next_ >= entries_.size()) return std::nullopt;
    const Entry& e = entries_[next_];
    const int frame = static_cast<int>(next_++);
    const auto start = Clock::now();
    auto left = read_image(e.left);
    auto right = left ? read_image(e.right) : Result<cv::Mat, PairFault>(left.failure());
    const double decode_ms = ms_since(start);
    if (!right)
      return StreamPair{frame, e.t_s, Failure{right.reason(), right.message()}, decode_ms};
    robot::StereoFrame f;
    f.index = frame;
    f.time_s = e.t_s.value_or(0.0);
    f.left = std::move(left.value());
    f.right = std::move(right.value());
    f.left_name = e.left.string();
    f.right_name = e.right.string();
    return StreamPair{frame, e.t_s, checked_pair(std::move(f), rig_size_), decode_ms};
  }
  std::optional<int> size() const override { return static_cast<int>(entries_.size()); }
  std::vector<std::string> notes() const override { return notes_; }

 private:
  std::vector<Entry> entries_;
  std::optional<cv::Size> rig_size_;
  std::vector<std::string> notes_;
  std::size_t next_ = 0;
};

// cv::VideoCapture sources: two files, two cameras, or one combined stream to split.
class CaptureStream final : public PairStream {
 public:
  CaptureStream(std::vector<cv::VideoCapture> captures, std::vector<std::string> names, bool live,
                std::optional<StereoLayout> layout, const SourceSpec& spec,
                std::optional<int> length, std::vector<std::string> notes)
      : captures_(std::move(captures)),
        names_(std::move(names)),
        live_(live),
        layout_(layout),
        rig_size_(spec.image_size),
        length_(length),
        notes_(std::move(notes)),
        start_(Clock::now()) {
    const double fps = captures_.front().get(cv::CAP_PROP_FPS);
    if (fps > 0 && fps < 1000) fps_ = fps;
  }

  std::optional<StreamPair> next() override {
    if (length_ && next_ >= *length_) return std::nullopt;
    const auto start = Clock::now();
    // Grab every stream first, then decode: the grabs are as close in time as they can be.
    std::vector<bool> grabbed;
    for (auto& c : captures_) grabbed.push_back(c.grab());
    const auto n_grabbed = std::count(grabbed.begin(), grabbed.end(), true);
    const std::string where = layout_ ? names_.front() : names_[0] + " / " + names_[1];
    if (n_grabbed == 0 && !live_) return std::nullopt;
    if (n_grabbed < static_cast<long>(captures_.size())) {
      const std::size_t lost = grabbed[0] ? 1 : 0;
      if (live_)
        throw Error("camera stopped delivering frames after " + std::to_string(next_) +
                        " pairs (disconnected?)",
                    names_[lost]);
      // Lengths were checked when they were known; a file that ends early was truncated.
      notes_.push_back(names_[lost] + " ended after " + std::to_string(next_) +
                       " frames, the other goes on: stopped there (truncated file?)");
      length_ = next_;
      return std::nullopt;
    }
    const int frame = next_++;
    const std::optional<double> t_s =
        live_ ? std::chrono::duration<double>(Clock::now() - start_).count() : frame / fps_;
    std::vector<cv::Mat> images(captures_.size());
    for (std::size_t i = 0; i < captures_.size(); ++i) captures_[i].retrieve(images[i]);
    for (std::size_t i = 0; i < images.size(); ++i)
      if (images[i].empty())
        return StreamPair{
            frame, t_s,
            Failure{PairFault::unreadable,
                    "cannot decode frame " + std::to_string(frame) + " of " + names_[i]},
            ms_since(start)};
    robot::StereoFrame f;
    f.index = frame;
    f.time_s = t_s.value_or(0.0);
    if (layout_) {
      // A combined frame that cannot be split is the source's fault, not one frame's.
      std::tie(f.left, f.right) = split_stereo_frame(
          images[0], *layout_, rig_size_, where + " (frame " + std::to_string(frame) + ")");
      f.left_name = f.right_name = names_[0];
    } else {
      f.left = images[0];
      f.right = images[1];
      f.left_name = names_[0];
      f.right_name = names_[1];
    }
    for (cv::Mat* m : {&f.left, &f.right})
      if (m->channels() == 1) cv::cvtColor(*m, *m, cv::COLOR_GRAY2BGR);
    const double decode_ms = ms_since(start);
    return StreamPair{frame, t_s, checked_pair(std::move(f), rig_size_), decode_ms};
  }
  std::optional<int> size() const override { return live_ ? std::nullopt : length_; }
  bool live() const override { return live_; }
  std::vector<std::string> notes() const override { return notes_; }

 private:
  std::vector<cv::VideoCapture> captures_;
  std::vector<std::string> names_;
  bool live_;
  std::optional<StereoLayout> layout_;
  std::optional<cv::Size> rig_size_;
  std::optional<int> length_;
  std::vector<std::string> notes_;
  double fps_ = 30;
  int next_ = 0;
  Clock::time_point start_;
};

cv::VideoCapture open_camera(int index, const std::string& option) {
  cv::VideoCapture c;
  {
    const QuietOpenCvLog quiet;
    c.open(index);
  }
  if (!c.isOpened()) {
    std::string what = "cannot open camera " + std::to_string(index) + " (no such camera, or busy";
    if (fs::exists("/dev") && !fs::exists("/dev/video" + std::to_string(index)))
      what += ": there is no /dev/video" + std::to_string(index);
    throw Error(what + ")", option);
  }
  return c;
}

cv::VideoCapture open_video(const std::string& path) {
  if (!fs::exists(path)) throw Error("video file not found", path);
  cv::VideoCapture c;
  {
    const QuietOpenCvLog quiet;
    c.open(path);
  }
  if (!c.isOpened())
    throw Error("cannot open as a video (not a video file, or no decoder for it in this build)",
                path);
  return c;
}

std::optional<int> frame_count(const cv::VideoCapture& c) {
  const double n = c.get(cv::CAP_PROP_FRAME_COUNT);
  return n > 0 ? std::optional<int>(static_cast<int>(n)) : std::nullopt;
}

std::unique_ptr<PairStream> open_two(const SourceSpec& spec) {
  const SourceKind kl = kind_of(spec.left, "--left"), kr = kind_of(spec.right, "--right");
  if (kl != kr)
    throw Error("--left and --right must name the same kind of source (images, video, camera)",
                spec.left + " / " + spec.right);
  const auto same_source = [&] {
    throw Error("--left and --right name the same source: a stereo pair needs two", spec.left);
  };
  const auto same_file = [](const fs::path& a, const fs::path& b) {
    std::error_code ec;
    return fs::equivalent(a, b, ec);
  };
  switch (kl) {
    case SourceKind::camera: {
      const int il = *camera_index(spec.left), ir = *camera_index(spec.right);
      if (il == ir) same_source();
      std::vector<cv::VideoCapture> caps;
      caps.push_back(open_camera(il, "--left"));
      caps.push_back(open_camera(ir, "--right"));
      return std::make_unique<CaptureStream>(
          std::move(caps),
          std::vector<std::string>{"camera " + std::to_string(il), "camera " + std::to_string(ir)},
          true, std::nullopt, spec, std::nullopt, std::vector<std::string>{});
    }
    case SourceKind::images: {
      const auto left = match_files(spec.left, "--left");
      const auto right = match_files(spec.right, "--right");
      if (left.size() != right.size())
        throw Error("--left matches " + std::to_string(left.size()) + " files, --right " +
                        std::to_string(right.size()) +
                        ": pairs are formed in natural order, so "
                        "both must list the same frames",
                    spec.left + " / " + spec.right);
      if (same_file(left.front(), right.front())) same_source();
      std::vector<ImageListStream::Entry> entries;
      for (std::size_t i = 0; i < left.size(); ++i)
        entries.push_back({left[i], right[i], std::nullopt});
      return std::make_unique<ImageListStream>(std::move(entries), spec.image_size,
                                               std::vector<std::string>{});
    }
    case SourceKind::video: {
      if (spec.left == spec.right || same_file(spec.left, spec.right)) same_source();
      std::vector<cv::VideoCapture> caps;
      caps.push_back(open_video(spec.left));
      caps.push_back(open_video(spec.right));
      // Different frame rates: the n-th frames are not simultaneous, every pair would be wrong.
      const double fl = caps[0].get(cv::CAP_PROP_FPS), fr = caps[1].get(cv::CAP_PROP_FPS);
      if (fl > 0 && fr > 0 && std::abs(fl - fr) > 0.01 * std::max(fl, fr))
        throw Error("videos have different frame rates (" + std::to_string(fl) + " vs " +
                        std::to_string(fr) + " Hz): their n-th frames are not simultaneous",
                    spec.left + " / " + spec.right);
      const auto nl = frame_count(caps[0]), nr = frame_count(caps[1]);
      std::optional<int> length;
      std::vector<std::string> notes;
      if (nl && nr) {
        length = std::min(*nl, *nr);
        if (*nl != *nr)
          notes.push_back("the videos differ in length (" + std::to_string(*nl) + " vs " +
                          std::to_string(*nr) + " frames): stopped after the shorter's " +
                          std::to_string(*length));
      }
      return std::make_unique<CaptureStream>(std::move(caps),
                                             std::vector<std::string>{spec.left, spec.right}, false,
                                             std::nullopt, spec, length, std::move(notes));
    }
  }
  return nullptr;
}

std::unique_ptr<PairStream> open_combined(const SourceSpec& spec) {
  std::vector<cv::VideoCapture> caps;
  std::string name = spec.stereo;
  bool live = false;
  if (spec.stereo.empty()) throw Error("empty argument: give a video file or a camera", "--stereo");
  if (const auto index = camera_index(spec.stereo)) {
    caps.push_back(open_camera(*index, "--stereo"));
    name = "camera " + std::to_string(*index);
    live = true;
  } else {
    if (fs::is_directory(spec.stereo))
      throw Error(
          "is a directory: give a video file or a camera (a recording folder is "
          "--recording)",
          "--stereo");
    caps.push_back(open_video(spec.stereo));
  }
  const std::optional<int> length = live ? std::nullopt : frame_count(caps[0]);
  return std::make_unique<CaptureStream>(std::move(caps), std::vector<std::string>{name}, live,
                                         spec.layout, spec, length, std::vector<std::string>{});
}

std::unique_ptr<PairStream> open_recording(const SourceSpec& spec) {
  const fs::path dir(spec.recording);
  if (!fs::is_directory(dir))
    throw Error("not a folder (a recording holds cam0/data.csv and cam1/data.csv)", spec.recording);
  if (!(spec.pair_tolerance_s >= 0 && spec.pair_tolerance_s < 1))
    throw Error("the pairing tolerance must be in [0, 1) s", "--pair-tolerance-ms");
  const auto left = read_euroc_camera(dir / "cam0");
  const auto right = read_euroc_camera(dir / "cam1");
  std::vector<std::int64_t> tl, tr;
  for (const auto& i : left) tl.push_back(i.t_ns);
  for (const auto& i : right) tr.push_back(i.t_ns);
  const auto pairing = pair_by_timestamp(
      tl, tr, static_cast<std::int64_t>(std::llround(spec.pair_tolerance_s * 1e9)));
  std::vector<ImageListStream::Entry> entries;
  for (const auto& [i, j] : pairing.pairs)
    entries.push_back({left[i].path, right[j].path, static_cast<double>(left[i].t_ns) / 1e9});
  std::vector<std::string> notes;
  if (pairing.unmatched_left || pairing.unmatched_right)
    notes.push_back(std::to_string(pairing.unmatched_left) + " left and " +
                    std::to_string(pairing.unmatched_right) +
                    " right frames have no partner within " +
                    std::to_string(spec.pair_tolerance_s * 1e3) + " ms and were skipped (" +
                    std::to_string(pairing.pairs.size()) + " pairs)");
  if (entries.empty())
    throw Error("no left and right timestamps pair up within the tolerance", spec.recording);
  return std::make_unique<ImageListStream>(std::move(entries), spec.image_size, std::move(notes));
}

}  // namespace

StereoLayout parse_stereo_layout(const std::string& text, const std::string& option) {
  if (text == "side-by-side") return StereoLayout::side_by_side;
  if (text == "top-bottom") return StereoLayout::top_bottom;
  throw Error("unknown layout '" + text + "' (side-by-side, top-bottom)", option);
}

bool is_single_pair(const SourceSpec& spec) {
  return spec.stereo.empty() && spec.recording.empty() && !spec.left.empty() &&
         !spec.right.empty() && !has_wildcard(spec.left) && !has_wildcard(spec.right) &&
         is_image_file_name(spec.left) && is_image_file_name(spec.right);
}

std::unique_ptr<PairStream> open_pair_stream(const SourceSpec& spec) {
  const bool two = !spec.left.empty() || !spec.right.empty();
  const int given =
      (two ? 1 : 0) + (spec.stereo.empty() ? 0 : 1) + (spec.recording.empty() ? 0 : 1);
  if (given == 0)
    throw Error("no source: give --left and --right, --stereo, or --recording", "source");
  if (given > 1)
    throw Error("give one source: --left/--right, --stereo or --recording, not several", "source");
  if (two && (spec.left.empty() || spec.right.empty()))
    throw Error("--left and --right go together (one combined stream is --stereo)",
                spec.left.empty() ? "--left" : "--right");
  if (two) return open_two(spec);
  if (!spec.stereo.empty()) return open_combined(spec);
  return open_recording(spec);
}

}  // namespace stereoguide::stream
