#pragma once
// Robot-facing interface of an active stereo head (DESIGN.md "robot"): two cameras, each on its
// own pan/tilt unit, with a motorised zoom (METHODS B3, paper B Fig. 1 "general stereo
// configuration"). Implemented by sim::ActiveHead and by real heads; used by handeye.
//
// Conventions: docs/conventions.md. Pixels (u, v), (0, 0) the centre of the top-left pixel.
// Joint angles: pan positive turns the optical axis to the left (counter-clockwise seen from
// above), tilt positive turns it up. The head reports only what a real head knows without
// calibration: joint readings, the zoom lens' nominal focal length (its lens model) and the sensor
// specification — never camera poses.
#include <opencv2/core.hpp>
#include <optional>
#include <utility>
#include <vector>

namespace stereoguide::robot {

enum class HeadCamera { left, right };

struct PanTilt {
  double pan_rad = 0;
  double tilt_rad = 0;
};

// The sensor as its data sheet states it.
struct SensorSpec {
  double width_mm = 8.8;  // 2/3" format
  double height_mm = 6.6;
  int width_px = 768;
  int height_px = 576;
  double pixel_pitch_x_mm() const { return width_mm / width_px; }
  double pixel_pitch_y_mm() const { return height_mm / height_px; }
  // Image centre: the uncalibrated stand-in for the principal point (METHODS B1).
  double centre_u_px() const { return 0.5 * (width_px - 1); }
  double centre_v_px() const { return 0.5 * (height_px - 1); }
};

struct ZoomRange {
  double min_focal_mm = 25;
  double max_focal_mm = 45;
};

// A region of one image: `image` (CV_8UC3 BGR) covers `rect` of the full image (full-image pixel
// coordinates: image pixel (0, 0) is full-image pixel rect.tl()).
struct ImagePatch {
  cv::Rect rect;
  cv::Mat image;
};

// Patches captured at one instant from both cameras, in the order requested.
struct StereoPatches {
  std::vector<ImagePatch> left;
  std::vector<ImagePatch> right;
};

class ActiveStereoHead {
 public:
  virtual ~ActiveStereoHead() = default;

  // One synchronised full-size image pair (BGR).
  virtual std::pair<cv::Mat, cv::Mat> capture() = 0;

  // Only the requested regions (clipped to the image), from one synchronised exposure. A camera
  // that can read out areas of interest implements it directly; the default crops capture().
  virtual StereoPatches capture_patches(const std::vector<cv::Rect>& left_rects,
                                        const std::vector<cv::Rect>& right_rects);

  // Absolute joint command for one camera's pan/tilt unit; takes effect before the next capture.
  virtual void set_pan_tilt(HeadCamera camera, const PanTilt& command) = 0;
  // Joint readings (encoders).
  [[nodiscard]] virtual PanTilt pan_tilt(HeadCamera camera) const = 0;

  // Zoom both lenses to `focal_mm` (clamped to zoom_range()).
  virtual void set_focal_mm(double focal_mm) = 0;
  // The lens model's focal length for the current zoom position (nominal, not calibrated).
  [[nodiscard]] virtual double focal_mm() const = 0;
  [[nodiscard]] virtual ZoomRange zoom_range() const = 0;
  [[nodiscard]] virtual SensorSpec sensor() const = 0;
};

}  // namespace stereoguide::robot
