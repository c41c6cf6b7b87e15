#pragma once
// The stereo ball tracker (METHODS A7, paper A §III.G; issue 5): one call per stereo frame.
//
//   1. left image: CamShift from the window the filter predicts (mean-shift keeps the ball
//      despite colour noise); if that fails or is rejected, re-detection over the whole image
//      (colour blobs, largest first);
//   2. sub-pixel silhouette edge and ellipse fit (blob_tracker.hpp);
//   3. right image: blobs inside the epipolar band of the left centre (the left ray between
//      min_depth_m and max_depth_m projected into the right camera, widened by the ball's radius),
//      nearest to the band (and to the predicted disparity when tracking) first;
//   4. sphere fit to both silhouettes (sphere_fit.hpp): centre and radius in metres, exact for
//      off-axis balls and distorted lenses;
//   5. acceptance: tangency RMS ≤ max_fit_rms_px (a red box or two merged blobs is not a sphere),
//      radius and depth in range, radius within radius_gate_ratio of the track's, and the Kalman
//      gate (ball_filter.hpp) — a second red object is rejected here;
//   6. Kalman update (or a new track); without a measurement the filter coasts for at most
//      max_coast_frames and the frame reports found = false — never an invented position.
// Frames: left camera (docs/conventions.md); pixels are the real (distorted) image's.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/ball/ball_filter.hpp"
#include "stereoguide/ball/blob_tracker.hpp"
#include "stereoguide/ball/color_model.hpp"
#include "stereoguide/ball/sphere_fit.hpp"
#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide::ball {

struct BallTrackerOptions {
  ColorModel color;
  BlobSearchOptions blobs;
  EdgeOptions edges;
  SphereFitOptions sphere;
  // Bounces and pushes: a sphere outside the gate is accepted as a manoeuvre when a velocity
  // change of ~1 m/s (1σ) since the last fix explains it (BallFilterOptions); a second red object
  // decimetres away is still rejected.
  BallFilterOptions filter = [] {
    BallFilterOptions f;
    f.manoeuvre_velocity_sigma_mps = 1.0;
    return f;
  }();
  double min_depth_m = 0.3, max_depth_m = 8.0;
  double min_radius_m = 0.01, max_radius_m = 0.4;
  double max_fit_rms_px = 0.6;
  double min_coverage = 0.35;  // fraction of silhouette rays with an edge, each image
  // Right-image candidates given a sphere fit, best first: a second ball at the same height shares
  // the epipolar band and can rank first. Each fit costs about a tracking step's edge work.
  int max_right_fits = 3;
  double epipolar_band_px = 3.0;    // half-width of the band, plus 0.2 × radius
  double radius_gate_ratio = 0.25;  // |R − R_track| / R_track
  int max_coast_frames = 10;
  // When set (bins, e.g. 30): the first accepted measurement's left silhouette teaches a hue
  // histogram (ColorModel::learn_hue_histogram_from_disc with `color`'s saturation/value floor),
  // which replaces `color` from the next frame on — the back-projected model of issue 5 without
  // a hand-made sample.
  std::optional<int> learn_hue_histogram_bins;
};

enum class BallStatus {
  found,
  no_candidate,     // no colour blob compact enough in the left image
  no_stereo_match,  // nothing in the right image's epipolar band
  rejected_shape,  // silhouettes do not fit one sphere (edge coverage, tangency RMS, radius, depth)
  rejected_gate,   // a sphere, but inconsistent with the track (second red object)
};
const char* to_string(BallStatus status);

struct BallMeasurement {
  BlobObservation left, right;
  SphereEstimate sphere;
  Eigen::Vector2d center_left_px;  // projection of the fitted sphere centre into the left image
};

struct BallFrame {
  int frame = 0;
  double time_s = 0;
  BallStatus status = BallStatus::no_candidate;
  std::optional<BallMeasurement> measurement;             // present iff status == found
  std::optional<Eigen::Vector3d> filtered_position_left;  // filter after the update (found only)
  std::optional<Eigen::Vector3d> velocity_left_mps;       // idem
  std::optional<Eigen::Vector3d>
      predicted_position_left;  // the filter's coasting prediction when not found
  bool redetected = false;      // the whole-image search was used
  // This frame's measurement began a new track: the velocity is the filter's prior (zero), not an
  // estimate — the CLI reports it as null.
  bool track_started = false;
  bool found() const { return status == BallStatus::found; }
};

// The constructor's precondition on options from outside the program (a Python caller, a config
// file): throws Error naming `where` and the option instead (0 < min_depth_m < max_depth_m,
// max_coast_frames >= 0).
void validate_tracker_options(const BallTrackerOptions& options, const std::string& where);

class StereoBallTracker {
 public:
  StereoBallTracker(StereoRig rig, BallTrackerOptions options = {});

  // Precondition: both images CV_8UC3 of the rig's size; time_s increasing.
  BallFrame process(const cv::Mat& left_bgr, const cv::Mat& right_bgr, double time_s);
  // The same for a camera that moved since the previous frame (a panning/tilting head):
  // T_current_previous maps points of the previous frame's left camera into this frame's (from
  // the head's joint readings). The track is re-expressed in the new camera frame before the
  // prediction (BallFilter::transform_frame), so the CamShift window and the gate follow the head.
  BallFrame process(const cv::Mat& left_bgr, const cv::Mat& right_bgr, double time_s,
                    const Eigen::Isometry3d& T_current_previous);

  // Replaces the colour model, keeping the track (e.g. a hue histogram learnt from the first
  // detection, see ColorModel::learn_hue_histogram_from_disc).
  void set_color_model(const ColorModel& model) { options_.color = model; }
  const ColorModel& color_model() const { return options_.color; }

  const BallFilter& filter() const { return filter_; }
  bool tracking() const { return filter_.initialised(); }
  std::optional<double> track_radius_m() const { return track_radius_m_; }
  // Prediction of the ball centre horizon_s after the last processed frame (nullopt: no track).
  std::optional<Eigen::Vector3d> predict(double horizon_s) const;
  const StereoRig& rig() const { return rig_; }
  // process()'s precondition on frames from outside the program (a Python caller): throws Error
  // naming `where` unless both images are CV_8UC3 of the rig's size and time_s is later than the
  // last processed frame's (since construction or reset()).
  void check_frame(const cv::Mat& left_bgr, const cv::Mat& right_bgr, double time_s,
                   const std::string& where) const;
  // Forgets the track and the last frame's time (a new sequence may start again at t = 0).
  void reset();

 private:
  struct Attempt {
    BallStatus status;
    std::optional<BallMeasurement> measurement;
    double mahalanobis2 = 0;
    bool manoeuvre = false;  // inside the gate only with the velocity re-opened
  };
  BallFrame process_impl(const cv::Mat& left, const cv::Mat& right, double time_s,
                         const Eigen::Isometry3d* T_current_previous);
  Attempt evaluate(const cv::Mat& left, const cv::Mat& right, const BlobCandidate& seed,
                   double time_s) const;
  // Colour blobs of the right image in the left blob's epipolar band, best first.
  std::vector<BlobCandidate> match_right(const cv::Mat& right,
                                         const BlobObservation& left_obs) const;

  StereoRig rig_;
  BallTrackerOptions options_;
  BallFilter filter_;
  std::optional<double> track_radius_m_;
  std::optional<double> last_time_s_;
  std::optional<double> last_update_s_;
  int misses_ = 0;
  int frame_ = 0;
};

}  // namespace stereoguide::ball
