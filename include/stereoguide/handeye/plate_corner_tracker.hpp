#pragma once
// Tracks the corners of the two plates (reference plate held by the arm, target plate) in both
// cameras of an active head: small patches around the predicted corners (ActiveStereoHead::
// capture_patches), sub-pixel corners by refine_corner (corner_refiner.hpp: a plate's silhouette
// corner) or refine_xcorner (xcorner_refiner.hpp: a printed X-corner), per point. Predictions are
// the last measured positions moved by the controller's hints (expect_motion). A corner whose
// refinement fails is retried once with a larger patch; if F or T still fails in a camera the
// measurement fails (the loop stops or re-acquires; it never moves on half a measurement).
// Auxiliary corners not asked for (PointSet::key) are not rendered; those on the reference plate
// then follow F's measured image motion, those on the target plate the controller's hints.
#include <array>
#include <optional>
#include <vector>

#include "stereoguide/handeye/corner_refiner.hpp"
#include "stereoguide/handeye/corner_source.hpp"
#include "stereoguide/handeye/xcorner_refiner.hpp"
#include "stereoguide/robot/active_stereo_head.hpp"

namespace stereoguide::handeye {

// What a tracked point is in the image, and so which refiner finds it.
enum class CornerKind { plate_corner, x_corner };

struct TrackedCorner {
  int id = 0;                                         // stable name
  bool reference_plate = false;                       // moves with the arm
  Eigen::Vector2d left_px = Eigen::Vector2d::Zero();  // current prediction / last measurement
  Eigen::Vector2d right_px = Eigen::Vector2d::Zero();
  CornerKind kind = CornerKind::plate_corner;
};

struct PlateTrackerOptions {
  int half_size_px = 14;  // patch = (2·half + 1)² around the prediction
  int retry_half_size_px = 22;
  CornerRefineOptions refine;
  XCornerRefineOptions refine_xcorner;
};

class PlateCornerTracker final : public StereoCornerSource {
 public:
  // `corners` holds the initial (acquired) positions; `reference_id` and `target_id` name F and T.
  PlateCornerTracker(robot::ActiveStereoHead& head, std::vector<TrackedCorner> corners,
                     int reference_id, int target_id, const PlateTrackerOptions& options = {});

  MeasurementOutcome measure(PointSet points) override;
  void expect_motion(PointGroup group, const ImageMotion& left, const ImageMotion& right) override;

  const std::vector<TrackedCorner>& corners() const { return corners_; }
  // Formal 1σ (px) of the last F and T refinements (mean of the four; plate corners only).
  double last_sigma_px() const { return last_sigma_px_; }

 private:
  robot::ActiveStereoHead& head_;
  std::vector<TrackedCorner> corners_;
  int reference_id_, target_id_;
  // One point in one patch by its kind's refiner (`wide`: the retry patch); nullopt if it fails.
  // An X-corner's estimate has no formal σ (sigma_px 0).
  std::optional<CornerEstimate> refine(const TrackedCorner& c, const robot::ImagePatch& patch,
                                       const Eigen::Vector2d& guess_px, bool wide) const;

  PlateTrackerOptions options_;
  double last_sigma_px_ = 0;
};

}  // namespace stereoguide::handeye
