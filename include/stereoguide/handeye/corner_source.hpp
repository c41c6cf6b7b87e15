#pragma once
// Where the servo loop gets its image measurements: the reference corner F and target corner T in
// both images, plus auxiliary points (the plates' other corners) for the shared magnification
// ratio (relative_disparity.hpp) and the image-size zoom factor. A measurement is all-or-nothing:
// if F or T is missing in either image there is no measurement (never half of one).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/handeye/relative_disparity.hpp"

namespace stereoguide::handeye {

struct StereoMeasurement {
  StereoPixel target;
  StereoPixel reference;
  // Other corners seen in both images; `auxiliary_ids` names them (stable across frames).
  std::vector<StereoPixel> auxiliary;
  std::vector<int> auxiliary_ids;
  std::vector<char> auxiliary_moving;  // 1: on the reference plate (moves with the arm)
};

enum class MeasurementFailure { lost_in_left, lost_in_right, lost_in_both };

struct MeasurementOutcome {
  std::optional<StereoMeasurement> value;
  std::optional<MeasurementFailure> failure;
  std::string detail;
  explicit operator bool() const { return value.has_value(); }
};

// Expected image motion of tracked points: q′ = centre + scale (q − centre) + shift (pixels).
struct ImageMotion {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  double scale = 1.0;
  Eigen::Vector2d shift_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d apply(const Eigen::Vector2d& q) const {
    return centre_px + scale * (q - centre_px) + shift_px;
  }
};

enum class PointGroup { reference, all };

// What a measurement must contain: F and T only, or also the auxiliary corners. The auxiliary
// corners cost as much image work as F and T but are only needed for the image-size zoom factor
// and the common_fit ratio, so the loop asks for them only then.
enum class PointSet { key, with_auxiliary };

class StereoCornerSource {
 public:
  virtual ~StereoCornerSource() = default;
  virtual MeasurementOutcome measure(PointSet points) = 0;
  // A hint from the controller about how points will have moved by the next measurement (after an
  // arm move: the reference plate's corners; after pan/tilt/zoom: everything). Optional to use.
  virtual void expect_motion(PointGroup, const ImageMotion& /*left*/,
                             const ImageMotion& /*right*/) {}
};

const char* to_string(MeasurementFailure failure);

}  // namespace stereoguide::handeye
