#include "stereoguide/ball/video_stereo_source.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>

#include "stereoguide/core/error.hpp"

namespace stereoguide::ball {
namespace {

enum class SourceKind { camera, images, video };

SourceKind kind_of(const std::string& s) {
  if (!s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); }))
    return SourceKind::camera;
  if (s.find_first_of("*?") != std::string::npos) return SourceKind::images;
  std::string ext = std::filesystem::path(s).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* e : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm", ".webp"})
    if (ext == e) return SourceKind::images;
  return SourceKind::video;
}

}  // namespace

VideoStereoSource::VideoStereoSource(cv::VideoCapture left, cv::VideoCapture right, std::string left_name,
                                     std::string right_name, bool live)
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
  cv::VideoCapture left(l), right(r);
  if (!left.isOpened()) throw Error("cannot open video", l);
  if (!right.isOpened()) throw Error("cannot open video", r);
  const double nl = left.get(cv::CAP_PROP_FRAME_COUNT), nr = right.get(cv::CAP_PROP_FRAME_COUNT);
  if (nl > 0 && nr > 0 && static_cast<long>(nl) != static_cast<long>(nr))
    throw Error("videos have different lengths (" + std::to_string(static_cast<long>(nl)) + " vs " +
                    std::to_string(static_cast<long>(nr)) + " frames)",
                l + " / " + r);
  return VideoStereoSource(std::move(left), std::move(right), l, r, false);
}

VideoStereoSource VideoStereoSource::open_cameras(int li, int ri) {
  cv::VideoCapture left(li), right(ri);
  if (!left.isOpened()) throw Error("cannot open camera " + std::to_string(li), "--left");
  if (!right.isOpened()) throw Error("cannot open camera " + std::to_string(ri), "--right");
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
  if (gl != gr)
    throw Error("one video ended before the other (different lengths)",
                (gl ? right_name_ : left_name_) + " (frame " + std::to_string(next_) + ")");
  left_.retrieve(f.left);
  right_.retrieve(f.right);
  f.index = next_++;
  f.time_s = live_ ? std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count()
                   : f.index / fps_;
  f.left_name = left_name_;
  f.right_name = right_name_;
  if (f.left.empty() || f.right.empty()) throw Error("cannot decode frame", left_name_ + " / " + right_name_);
  robot::check_stereo_frame(f);
  return f;
}

std::unique_ptr<robot::StereoFrameSource> open_stereo_source(const std::string& left, const std::string& right,
                                                             double fps) {
  const SourceKind kl = kind_of(left), kr = kind_of(right);
  if (kl != kr) throw Error("--left and --right must name the same kind of source (images, video, camera)", left + " / " + right);
  switch (kl) {
    case SourceKind::camera:
      return std::make_unique<VideoStereoSource>(VideoStereoSource::open_cameras(std::stoi(left), std::stoi(right)));
    case SourceKind::images:
      return std::make_unique<robot::ImageSequenceStereoSource>(left, right, fps);
    case SourceKind::video:
      return std::make_unique<VideoStereoSource>(VideoStereoSource::open_files(left, right));
  }
  return nullptr;
}

}  // namespace stereoguide::ball
