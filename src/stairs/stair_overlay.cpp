#include "stereoguide/stairs/stair_overlay.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

#include "stereoguide/stairs/stair_detector.hpp"

namespace stereoguide::stairs {

cv::Mat draw_stair_overlay(const cv::Mat& left_bgr, const StairObservation& obs) {
  cv::Mat out = left_bgr.clone();
  auto pt = [](const Eigen::Vector2d& q) { return cv::Point2d(q.x(), q.y()); };
  if (!obs.candidate_px.empty()) cv::rectangle(out, obs.candidate_px, cv::Scalar(255, 255, 0), 1);
  for (const auto& l : obs.family_lines_px)
    cv::line(out, pt(l.a), pt(l.b), cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
  if (obs.riser_top_px)
    cv::line(out, pt(obs.riser_top_px->a), pt(obs.riser_top_px->b), cv::Scalar(0, 255, 255), 2,
             cv::LINE_AA);
  if (obs.baseline_px) {
    cv::line(out, pt(obs.baseline_px->a), pt(obs.baseline_px->b), cv::Scalar(0, 0, 255), 2,
             cv::LINE_AA);
    cv::circle(out, pt(obs.baseline_px->a), 5, cv::Scalar(255, 0, 0), 2, cv::LINE_AA);
    cv::circle(out, pt(obs.baseline_px->b), 5, cv::Scalar(255, 0, 0), 2, cv::LINE_AA);
  }
  char buf[160];
  if (obs.found) {
    const std::string step =
        obs.combined.step_height_m
            ? std::to_string(static_cast<int>(std::lround(*obs.combined.step_height_m * 1000))) +
                  " mm"
            : "n/a";
    std::snprintf(buf, sizeof buf, "stair: %.3f m  yaw %.2f deg  step %s%s",
                  obs.combined.distance_m, obs.combined.yaw_deg, step.c_str(),
                  obs.partial ? "  (partial)" : "");
  } else {
    std::snprintf(buf, sizeof buf, "no stair: %s", obs.reason.c_str());
  }
  cv::putText(out, buf, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  cv::putText(out, buf, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return out;
}

}  // namespace stereoguide::stairs
