#include "stereoguide/ball/ball_overlay.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace stereoguide::ball {

cv::Mat draw_ball_overlay(const cv::Mat& left_bgr, const BallFrame& f, const StereoRig& rig,
                          std::optional<double> track_radius_m) {
  cv::Mat out = left_bgr.clone();
  char text[160];
  if (f.measurement) {
    const auto& m = *f.measurement;
    cv::ellipse(out, m.left.ellipse, cv::Scalar(0, 255, 0), 1, cv::LINE_AA);
    for (const auto& q : m.left.edge_px) {
      const int u = static_cast<int>(std::lround(q.x())), v = static_cast<int>(std::lround(q.y()));
      if (u >= 0 && v >= 0 && u < out.cols && v < out.rows)
        out.at<cv::Vec3b>(v, u) = cv::Vec3b(255, 255, 0);
    }
    const cv::Point c(static_cast<int>(std::lround(m.center_left_px.x())),
                      static_cast<int>(std::lround(m.center_left_px.y())));
    cv::drawMarker(out, c, cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 10, 1);
    const auto& p = m.sphere.center_left;
    std::snprintf(text, sizeof text, "frame %d  found  p=(%.3f, %.3f, %.3f) m  r=%.1f mm", f.frame,
                  p.x(), p.y(), p.z(), 1e3 * m.sphere.radius_m);
  } else {
    if (f.predicted_position_left && f.predicted_position_left->z() > 0 && track_radius_m) {
      const auto q = rig.left.project(*f.predicted_position_left);
      cv::circle(out, cv::Point(static_cast<int>(q.x()), static_cast<int>(q.y())),
                 static_cast<int>(rig.left.fx * *track_radius_m / f.predicted_position_left->z()),
                 cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
    }
    std::snprintf(text, sizeof text, "frame %d  not found (%s)", f.frame, to_string(f.status));
  }
  cv::putText(out, text, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  cv::putText(out, text, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255),
              1, cv::LINE_AA);
  return out;
}

}  // namespace stereoguide::ball
