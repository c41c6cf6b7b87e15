// BallTracker: the streaming stereo ball tracker (ball/stereo_ball_tracker.hpp,
// ball/ball_json.hpp).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <chrono>

#include "bindings.hpp"
#include "stereoguide/ball/ball_json.hpp"
#include "stereoguide/ball/stereo_ball_tracker.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::python {

namespace {

ball::BallTrackerOptions tracker_options(const py::kwargs& kwargs) {
  ball::BallTrackerOptions o;
  o.min_depth_m = 0.2;  // as the CLI: a ball held at 0.3 m fitted at 0.2999 m was dropped
  KeywordOptions k(kwargs, "BallTracker");
  ball::HsvRange hsv;
  std::optional<int> hist_bins;
  k.read("min_depth_m", o.min_depth_m);
  k.read("max_depth_m", o.max_depth_m);
  k.read("hue_min_deg", hsv.hue_min_deg);
  k.read("hue_max_deg", hsv.hue_max_deg);
  k.read("sat_min", hsv.saturation_min);
  k.read("val_min", hsv.value_min);
  k.read("hue_histogram_bins", hist_bins);
  k.read("max_coast_frames", o.max_coast_frames);
  k.finish();
  ball::validate_tracker_options(o, "BallTracker");
  o.color = ball::ColorModel(hsv);  // checks the hue range
  o.learn_hue_histogram_bins = hist_bins;
  return o;
}

// The tracker with the checks its precondition asks of every frame (a broken precondition would
// abort the interpreter): check_frame() throws instead.
class BallTracker {
 public:
  BallTracker(const StereoRig& rig, const py::kwargs& kwargs)
      : tracker_(rig, tracker_options(kwargs)) {}
  ball::BallFrame update(const py::array& left, const py::array& right, double t_s) {
    py::object keep_left, keep_right;
    const cv::Mat l = bgr_image_view(left, "BallTracker.update:left", keep_left);
    const cv::Mat r = bgr_image_view(right, "BallTracker.update:right", keep_right);
    tracker_.check_frame(l, r, t_s, "BallTracker.update");
    py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    ball::BallFrame frame = tracker_.process(l, r, t_s);
    last_process_s_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return frame;
  }
  double last_process_s() const { return last_process_s_; }
  void reset() { tracker_.reset(); }

 private:
  ball::StereoBallTracker tracker_;
  double last_process_s_ = 0;
};

template <typename F>
auto field(F f) {
  return [f](const ball::BallFrame& b) -> py::object {
    const nlohmann::json j = f(b);
    return j.is_null() ? py::none() : to_python(j);
  };
}

}  // namespace

void bind_ball(py::module_& m) {
  using ball::BallFrame;
  py::class_<BallFrame>(m, "BallFrame",
                        "One frame of the ball tracker: the `stereoguide ball` JSON Lines record. "
                        "Positions in the left camera frame, metres; None when not measured.")
      .def_readonly("frame", &BallFrame::frame, "0, 1, ... since the tracker was made")
      .def_readonly("time_s", &BallFrame::time_s, "the t given to update(), seconds")
      .def_property_readonly("found", &BallFrame::found, "a ball was measured in this frame")
      .def_property_readonly(
          "status", [](const BallFrame& b) { return ball::to_string(b.status); },
          "'found', or why not (e.g. 'no_candidate', 'no_stereo_match')")
      .def_property_readonly(
          "position_m",
          [](const BallFrame& b) -> std::optional<Eigen::Vector3d> {
            if (!b.measurement) return std::nullopt;
            return b.measurement->sphere.center_left;
          },
          "this frame's stereo measurement of the centre")
      .def_property_readonly(
          "radius_m",
          [](const BallFrame& b) -> std::optional<double> {
            if (!b.measurement) return std::nullopt;
            return b.measurement->sphere.radius_m;
          },
          "the fitted sphere's radius, metres")
      .def_readonly("filtered_position_m", &BallFrame::filtered_position_left,
                    "the Kalman filter after this frame")
      .def_property_readonly(
          "velocity_mps",
          [](const BallFrame& b) -> std::optional<Eigen::Vector3d> {
            if (b.track_started) return std::nullopt;  // the filter's zero prior, not an estimate
            return b.velocity_left_mps;
          },
          "the filter's velocity (None on a track's first frame)")
      .def_readonly("predicted_position_m", &BallFrame::predicted_position_left,
                    "the coasting prediction when not found")
      .def(
          "to_dict", [](const BallFrame& b) { return to_python(ball::ball_frame_json(b)); },
          "The record `stereoguide ball` prints for this frame, same keys and values.")
      .def("__repr__", [](const BallFrame& b) {
        return "<BallFrame " + std::to_string(b.frame) + " " + ball::to_string(b.status) + ">";
      });
  py::class_<BallTracker>(m, "BallTracker",
                          R"(Streaming stereo ball tracker (docs/ball.md): one update() per frame.

BallTracker(rig, **options). Options: min_depth_m (0.2), max_depth_m (8), hue_min_deg (340),
hue_max_deg (20) (a red ball; the range wraps through 0), sat_min, val_min (0..1),
hue_histogram_bins (learn a hue histogram from the first fix), max_coast_frames (10).)")
      .def(py::init<const StereoRig&, const py::kwargs&>(), py::arg("rig"))
      .def("update", &BallTracker::update, py::arg("left"), py::arg("right"), py::arg("t"),
           "Process one stereo frame taken at time t (seconds, increasing); returns a BallFrame. "
           "Releases the GIL.")
      .def_property_readonly("last_process_s", &BallTracker::last_process_s,
                             "seconds the C++ tracker spent on the last update (latency budget)")
      .def("reset", &BallTracker::reset,
           "Forget the track and the last frame's time (a new sequence may start at t = 0).");
}

}  // namespace stereoguide::python
