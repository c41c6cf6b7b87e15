#include "stereoguide/ball/video_stereo_source.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <utility>

#include "stereoguide/core/error.hpp"
#include "stereoguide/core/quiet_opencv_log.hpp"

namespace stereoguide::ball {
namespace {

enum class SourceKind { camera, images, video };

SourceKind kind_of(const std::string& s, const char* option) {
  if (s.empty())
    throw Error("empty argument: give an image glob, a video file or a camera index", option);
  if (std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); }))
    return SourceKind::camera;
  if (std::filesystem::is_directory(s))
    throw Error("'" + s + "' is a directory: give an image glob inside it (quoted, e.g. '" +
                    (std::filesystem::path(s) / "*.png").string() +
                    "'), a video file or a camera index",
                option);
  if (s.find_first_of("*?") != std::string::npos) return SourceKind::images;
  std::string ext = std::filesystem::path(s).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* e : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm", ".webp"})
    if (ext == e) return SourceKind::images;
  return SourceKind::video;
}

}  // namespace

VideoStereoSource::VideoStereoSource(cv::VideoCapture left, cv::VideoCapture right,
                                     std::string left_name, std::string right_name, bool live)
    : left_(std::move(left)),
      right_(std::move(right)),
      left_name_(std::move(left_name)),
      right_name_(std::move(right_name)),
      live_(live),
      start_(std::chrono::steady_clock::now()) {
  const double fps = left_.get(cv::CAP_PROP_FPS);
  if (fps > 0 && fps < 1000) fps_ = fps;
}

VideoStereoSource VideoStereoSource::open_files(const std::string& l, const std::string& r) {
  for (const auto* p : {&l, &r})
    if (!std::filesystem::exists(*p)) throw Error("video file not found", *p);
  cv::VideoCapture left, right;
  {
    const QuietOpenCvLog quiet;
    left.open(l);
    right.open(r);
  }
  for (const auto& [cap, path] : {std::pair{&left, &l}, std::pair{&right, &r}})
    if (!cap->isOpened())
      throw Error(
          "cannot open as a video (not a video file, or no decoder for it in this OpenCV build)",
          *path);
  const double nl = left.get(cv::CAP_PROP_FRAME_COUNT), nr = right.get(cv::CAP_PROP_FRAME_COUNT);
  if (nl > 0 && nr > 0 && static_cast<long>(nl) != static_cast<long>(nr))
    throw Error("videos have different lengths (" + std::to_string(static_cast<long>(nl)) + " vs " +
                    std::to_string(static_cast<long>(nr)) + " frames)",
                l + " / " + r);
  // Different frame rates: the n-th frames are not simultaneous, every pair would be mismatched.
  const double fl = left.get(cv::CAP_PROP_FPS), fr = right.get(cv::CAP_PROP_FPS);
  if (fl > 0 && fr > 0 && std::abs(fl - fr) > 0.01 * std::max(fl, fr))
    throw Error("videos have different frame rates (" + std::to_string(fl) + " vs " +
                    std::to_string(fr) + " Hz)",
                l + " / " + r);
  return VideoStereoSource(std::move(left), std::move(right), l, r, false);
}

VideoStereoSource VideoStereoSource::open_cameras(int li, int ri) {
  cv::VideoCapture left, right;
  auto no_camera = [](int index) {
    std::string what = "cannot open camera " + std::to_string(index);
    what += " (no such camera, or it is busy";
    if (!std::filesystem::exists("/dev/video" + std::to_string(index)) &&
        std::filesystem::exists("/dev"))
      what += ": there is no /dev/video" + std::to_string(index);
    what += ")";
    return what;
  };
  {
    const QuietOpenCvLog quiet;
    left.open(li);
  }
  if (!left.isOpened()) throw Error(no_camera(li), "--left");
  {
    const QuietOpenCvLog quiet;
    right.open(ri);
  }
  if (!right.isOpened()) throw Error(no_camera(ri), "--right");
  return VideoStereoSource(std::move(left), std::move(right), "camera " + std::to_string(li),
                           "camera " + std::to_string(ri), true);
}

std::optional<int> VideoStereoSource::size() const {
  if (live_) return std::nullopt;
  const double n = left_.get(cv::CAP_PROP_FRAME_COUNT);
  return n > 0 ? std::optional<int>(static_cast<int>(n)) : std::nullopt;
}

std::optional<robot::StereoFrame> VideoStereoSource::next() {
  robot::StereoFrame f;
  const bool gl = left_.grab(), gr = right_.grab();  // grab both first: closest in time
  if (!gl && !gr) return std::nullopt;
  if (gl != gr) {
    // Typically a truncated file or a corrupt frame the decoder dropped (both report the same
    // count): every pair after the lost frame was then mismatched in time.
    std::string what =
        "one video ended after " + std::to_string(next_) + " frames, the other goes on";
    if (const auto n = size()) what += " (the left reports " + std::to_string(*n) + ")";
    what +=
        ": different lengths, or a truncated or corrupt file (a frame the decoder drops shifts "
        "every later pair)";
    throw Error(what, gl ? right_name_ : left_name_);
  }
  left_.retrieve(f.left);
  right_.retrieve(f.right);
  f.index = next_++;
  f.time_s = live_
                 ? std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count()
                 : f.index / fps_;
  f.left_name = left_name_;
  f.right_name = right_name_;
  if (f.left.empty() || f.right.empty())
    throw Error("cannot decode frame", left_name_ + " / " + right_name_);
  robot::check_stereo_frame(f);
  return f;
}

std::unique_ptr<robot::StereoFrameSource> open_stereo_source(const std::string& left,
                                                             const std::string& right, double fps) {
  const SourceKind kl = kind_of(left, "--left"), kr = kind_of(right, "--right");
  if (kl != kr)
    throw Error("--left and --right must name the same kind of source (images, video, camera)",
                left + " / " + right);
  const auto same_source = [&] {
    throw Error(
        "--left and --right name the same source: a stereo pair needs two different cameras/files",
        left);
  };
  // The same source spelt two ways ('0' / '00', 'seq/L_*' / './seq/L_*') is still one camera.
  const auto same_file = [](const std::filesystem::path& a, const std::filesystem::path& b) {
    std::error_code ec;
    return std::filesystem::equivalent(a, b, ec);
  };
  switch (kl) {
    case SourceKind::camera: {
      auto index = [](const std::string& s, const char* option) {
        if (s.size() > 6) throw Error("camera index out of range: " + s, option);
        return std::stoi(s);
      };
      const int il = index(left, "--left"), ir = index(right, "--right");
      if (il == ir) same_source();
      return std::make_unique<VideoStereoSource>(VideoStereoSource::open_cameras(il, ir));
    }
    case SourceKind::images: {
      auto source = std::make_unique<robot::ImageSequenceStereoSource>(left, right, fps);
      if (same_file(source->left_files().front(), source->right_files().front())) same_source();
      return source;
    }
    case SourceKind::video:
      if (left == right || same_file(left, right)) same_source();
      return std::make_unique<VideoStereoSource>(VideoStereoSource::open_files(left, right));
  }
  return nullptr;
}

}  // namespace stereoguide::ball
