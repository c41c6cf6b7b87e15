#include "stereoguide/calib/stereo_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "stereoguide/core/error.hpp"
#include "stereoguide/geometry/opencv_pose.hpp"

namespace stereoguide::calib {

CalibrationMethod parse_calibration_method(const std::string& text, const std::string& where) {
  if (text == "opencv") return CalibrationMethod::opencv;
  if (text == "ekf") return CalibrationMethod::ekf;
  throw Error("method must be 'opencv' or 'ekf', got '" + text + "'", where);
}

std::vector<bool> flag_outlier_views(const std::vector<double>& rms_px) {
  std::vector<bool> flags(rms_px.size(), false);
  if (rms_px.size() < 3) return flags;
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  };
  const double med = median(rms_px);
  std::vector<double> dev;
  for (double r : rms_px) dev.push_back(std::abs(r - med));
  const double mad = median(dev);
  const double threshold = std::max(2.0 * med, med + 4.0 * 1.4826 * mad);
  for (size_t i = 0; i < rms_px.size(); ++i) flags[i] = rms_px[i] > threshold;
  return flags;
}

std::optional<std::string> stereo_inconsistency(const StereoCalibration& cal) {
  const double mono_px =
      std::sqrt(0.5 * (cal.left.rms_px * cal.left.rms_px + cal.right.rms_px * cal.right.rms_px));
  const double limit_px = std::max(1.0, 3.0 * mono_px);
  if (!(cal.rms_stereo_px > limit_px)) return std::nullopt;
  std::vector<const ViewReport*> worst;
  for (const auto& v : cal.views) worst.push_back(&v);
  std::sort(worst.begin(), worst.end(),
            [](const ViewReport* a, const ViewReport* b) { return a->rms_px > b->rms_px; });
  // A mismatched pair stands out: its error is many times the others'. A board that moved a
  // little between the two exposures (a hand-held board, loose sync, rolling shutter) raises every
  // view alike: a poor but usable calibration, not refused unless it is far off (swapped pairs:
  // 40 px).
  if (!worst.empty()) {
    const double median_view = worst[worst.size() / 2]->rms_px;
    const bool concentrated = worst.front()->rms_px > 3.0 * median_view;
    if (!concentrated && !(cal.rms_stereo_px > std::max(5.0, 10.0 * mono_px))) return std::nullopt;
  }
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "the left and right views do not fit one rig: stereo RMS %.2f px, each camera "
                "alone %.2f / %.2f px",
                cal.rms_stereo_px, cal.left.rms_px, cal.right.rms_px);
  std::string why = buf;
  why +=
      " (mismatched pairs? they are paired in sorted file-name order; or a camera moved between "
      "shots). Worst pairs:";
  for (size_t i = 0; i < worst.size() && i < 3; ++i) {
    std::snprintf(buf, sizeof buf, " %.1f px", worst[i]->rms_px);
    why += " ";
    why += worst[i]->left_name;
    why += " / ";
    why += worst[i]->right_name;
    why += buf;
    why += i + 1 < worst.size() && i < 2 ? ";" : "";
  }
  return why;
}

namespace {

const char* const kParamNames[9] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};

std::vector<ParameterEstimate> parameters_of(const BrownCamera& cam,
                                             const std::array<std::optional<double>, 9>& sigma) {
  const double values[9] = {cam.fx,      cam.fy,      cam.cx,      cam.cy,     cam.dist[0],
                            cam.dist[1], cam.dist[2], cam.dist[3], cam.dist[4]};
  std::vector<ParameterEstimate> out;
  for (int i = 0; i < 9; ++i)
    out.push_back({kParamNames[i], values[i], sigma[static_cast<size_t>(i)]});
  return out;
}

void fill_views(StereoCalibration& out, const StereoCornerSet& corners,
                const std::vector<double>& l, const std::vector<double>& r) {
  std::vector<double> both;
  for (size_t i = 0; i < corners.pairs.size(); ++i) {
    ViewReport v;
    v.left_name = corners.pairs[i].left_name;
    v.right_name = corners.pairs[i].right_name;
    v.rms_left_px = l[i];
    v.rms_right_px = r[i];
    v.rms_px = std::sqrt(0.5 * (l[i] * l[i] + r[i] * r[i]));
    both.push_back(v.rms_px);
    out.views.push_back(v);
  }
  const auto flags = flag_outlier_views(both);
  for (size_t i = 0; i < flags.size(); ++i) out.views[i].outlier = flags[i];
}

// The corners in OpenCV's calibration layout (one vector per view), shared by both methods so they
// see exactly the same points.
struct ViewPoints {
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> ql, qr;
};

ViewPoints view_points(const StereoCornerSet& corners, const BoardSpec& board) {
  ViewPoints v;
  v.obj.assign(corners.pairs.size(), board.object_points());
  for (const auto& p : corners.pairs) {
    v.ql.push_back(p.q_left);
    v.qr.push_back(p.q_right);
  }
  return v;
}

StereoCalibration calibrate_opencv(const StereoCornerSet& corners, const BoardSpec& board) {
  const ViewPoints points = view_points(corners, board);
  const auto& obj = points.obj;
  const auto& ql = points.ql;
  const auto& qr = points.qr;
  StereoCalibration out;
  out.method = CalibrationMethod::opencv;
  cv::Mat K[2], D[2];
  auto calibrate_one = [&](int c) {
    cv::Mat sd_intr, sd_extr, per_view;
    std::vector<cv::Mat> rvecs, tvecs;
    const double rms = cv::calibrateCamera(obj, c == 0 ? ql : qr, corners.image_size, K[c], D[c],
                                           rvecs, tvecs, sd_intr, sd_extr, per_view);
    CameraCalibration cc;
    cc.camera = BrownCamera::from_opencv(K[c], D[c], corners.image_size,
                                         c == 0 ? "left calibration" : "right calibration");
    std::array<std::optional<double>, 9> sigma;
    for (int i = 0; i < 9; ++i) sigma[static_cast<size_t>(i)] = sd_intr.at<double>(i);
    cc.parameters = parameters_of(cc.camera, sigma);
    cc.rms_px = rms;
    for (int i = 0; i < per_view.rows; ++i) cc.per_view_rms_px.push_back(per_view.at<double>(i));
    return cc;
  };
  out.left = calibrate_one(0);
  out.right = calibrate_one(1);
  cv::Mat R, T, E, F, per_view;
  out.rms_stereo_px = cv::stereoCalibrate(obj, ql, qr, K[0], D[0], K[1], D[1], corners.image_size,
                                          R, T, E, F, per_view, cv::CALIB_FIX_INTRINSIC);
  out.rig.left = out.left.camera;
  out.rig.right = out.right.camera;
  out.rig.T_right_left = isometry_from_opencv(R, T);
  std::vector<double> l, r;
  for (int i = 0; i < per_view.rows; ++i) {
    l.push_back(per_view.at<double>(i, 0));
    r.push_back(per_view.at<double>(i, 1));
  }
  fill_views(out, corners, l, r);
  return out;
}

StereoCalibration calibrate_ekf(const StereoCornerSet& corners, const BoardSpec& board,
                                const EkfOptions& options) {
  const ViewPoints points = view_points(corners, board);
  const auto& obj = points.obj;
  const auto& ql = points.ql;
  const auto& qr = points.qr;
  const auto views_l = make_views(obj, ql);
  const auto views_r = make_views(obj, qr);
  StereoCalibration out;
  out.method = CalibrationMethod::ekf;
  EkfCalibration ekf[2];
  auto calibrate_one = [&](int c) {
    const auto& views = c == 0 ? views_l : views_r;
    ekf[c] =
        calibrate_camera_ekf(views, initial_estimate_zhang(views, corners.image_size), options);
    CameraCalibration cc;
    cc.camera = ekf[c].camera;
    cc.camera.width = corners.image_size.width;
    cc.camera.height = corners.image_size.height;
    cc.parameters = parameters_of(cc.camera, ekf[c].sigma_intrinsics);
    cc.rms_px = ekf[c].rms_px;
    cc.per_view_rms_px = ekf[c].per_view_rms_px;
    out.ekf_passes += ekf[c].passes_run;
    out.ekf_converged = out.ekf_converged && ekf[c].converged;
    return cc;
  };
  out.left = calibrate_one(0);
  out.right = calibrate_one(1);
  const EkfStereoExtrinsics st =
      estimate_stereo_extrinsics_ekf(out.left.camera, out.right.camera, views_l, views_r,
                                     ekf[0].T_camera_board, ekf[1].T_camera_board, options);
  out.ekf_passes += st.passes_run;
  out.ekf_converged = out.ekf_converged && st.converged;
  out.rms_stereo_px = st.rms_px;
  out.rig.left = out.left.camera;
  out.rig.right = out.right.camera;
  out.rig.T_right_left = st.T_right_left;
  fill_views(out, corners, st.per_view_rms_left_px, st.per_view_rms_right_px);
  return out;
}

}  // namespace

StereoCalibration calibrate_stereo(const StereoCornerSet& corners, const BoardSpec& board,
                                   CalibrationMethod method, const EkfOptions& ekf_options) {
  SG_EXPECTS(!corners.pairs.empty());
  StereoCalibration out = method == CalibrationMethod::opencv
                              ? calibrate_opencv(corners, board)
                              : calibrate_ekf(corners, board, ekf_options);
  out.skipped = corners.skipped;
  Result<ExtrinsicsUncertainty> sigma = stereo_extrinsics_uncertainty(out.rig, corners, board);
  if (sigma) {
    out.extrinsics_sigma = sigma.value();
  } else {
    out.extrinsics_sigma_failure = sigma.message();
  }
  return out;
}

}  // namespace stereoguide::calib
