// Rectification (stereo_rectification.hpp): the matrices written into a rig file are
// cv::stereoRectify's to 1e-9; the geometry they encode holds independently of OpenCV (equal rows,
// Q inverting the projection, (R, T) recovered); and on rendered pairs the rectified images put
// matched board corners on the same row.
#include "stereoguide/camera/stereo_rectification.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/camera/rig_formats.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/renderer.hpp"
#include "support/test_support.hpp"

namespace stereoguide {
namespace {

using testing::ScratchDir;

double max_abs_diff(const Eigen::MatrixXd& a, const cv::Mat& b) {
  Eigen::MatrixXd e;
  cv::cv2eigen(b, e);
  return (a - e).cwiseAbs().maxCoeff();
}

struct CvRectification {
  cv::Mat R1, R2, P1, P2, Q;
};

CvRectification opencv_rectify(const StereoRig& rig, double alpha) {
  cv::Mat R, T;
  const Eigen::Matrix3d R_e = rig.T_right_left.linear();
  const Eigen::Vector3d T_e = rig.T_right_left.translation();
  cv::eigen2cv(R_e, R);
  cv::eigen2cv(T_e, T);
  CvRectification c;
  cv::stereoRectify(rig.left.camera_matrix(), rig.left.dist_coeffs(), rig.right.camera_matrix(),
                    rig.right.dist_coeffs(), rig.image_size(), R, T, c.R1, c.R2, c.P1, c.P2, c.Q,
                    cv::CALIB_ZERO_DISPARITY, alpha, rig.image_size());
  return c;
}

TEST(StereoRectification, RigFileCarriesOpenCvsMatricesTo1e9) {
  ScratchDir dir;
  for (const double alpha : {0.0, 0.5, 1.0}) {
    StereoRig rig = sim::humanoid_head_rig();
    rig.rectification = rectify_stereo_rig(rig, {.alpha = alpha}, "rig");
    write_rig_file(dir / "rect.yaml", rig);
    const StereoRig back = load_rig((dir / "rect.yaml").string());
    ASSERT_TRUE(back.rectification.has_value());
    const CvRectification cv_r = opencv_rectify(rig, alpha);
    EXPECT_LE(max_abs_diff(back.rectification->R1, cv_r.R1), 1e-9) << alpha;
    EXPECT_LE(max_abs_diff(back.rectification->R2, cv_r.R2), 1e-9) << alpha;
    EXPECT_LE(max_abs_diff(back.rectification->P1, cv_r.P1), 1e-9) << alpha;
    EXPECT_LE(max_abs_diff(back.rectification->P2, cv_r.P2), 1e-9) << alpha;
    EXPECT_LE(max_abs_diff(back.rectification->Q, cv_r.Q), 1e-9) << alpha;
  }
}

TEST(StereoRectification, QFromTheProjectionsIsOpenCvsForHorizontalAndVerticalRigs) {
  StereoRig rig = sim::humanoid_head_rig();
  const CvRectification horizontal = opencv_rectify(rig, 0);
  Eigen::Matrix<double, 3, 4> P1, P2;
  cv::cv2eigen(horizontal.P1, P1);
  cv::cv2eigen(horizontal.P2, P2);
  EXPECT_LE(max_abs_diff(disparity_to_depth(P1, P2), horizontal.Q), 1e-9);
  rig.T_right_left.translation() = Eigen::Vector3d(0.002, -0.09, 0.001);  // right camera above
  const CvRectification vertical = opencv_rectify(rig, 0);
  cv::cv2eigen(vertical.P1, P1);
  cv::cv2eigen(vertical.P2, P2);
  EXPECT_GT(std::abs(P2(1, 3)), std::abs(P2(0, 3)));
  EXPECT_LE(max_abs_diff(disparity_to_depth(P1, P2), vertical.Q), 1e-9);
  StereoRectification full;
  full.P1 = P1;
  full.P2 = P2;
  cv::cv2eigen(vertical.R1, full.R1);
  cv::cv2eigen(vertical.R2, full.R2);
  const Eigen::Isometry3d back = T_right_left_from_rectification(full, "l", "r");
  EXPECT_LE((back.matrix() - rig.T_right_left.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

// Independent of OpenCV: a 3-D point lands on one row of both rectified images, its raw pixels
// map there through the camera model, and Q takes (u, v, d) back to the point.
TEST(StereoRectification, PointsLandOnOneRowAndQInvertsTheProjection) {
  const StereoRig rig = sim::humanoid_head_rig();
  const StereoRectification r = rectify_stereo_rig(rig, {}, "rig");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-0.6, 0.6), z(0.8, 5.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p_left(xy(rng), xy(rng), z(rng));
    const Eigen::Vector3d p_c = r.R1 * p_left;
    const Eigen::Vector3d l = r.P1 * p_c.homogeneous(), rr = r.P2 * p_c.homogeneous();
    const Eigen::Vector2d ql = l.hnormalized(), qr = rr.hnormalized();
    EXPECT_NEAR(ql.y(), qr.y(), 1e-9);
    const Eigen::Vector4d X = r.Q * Eigen::Vector4d(ql.x(), ql.y(), ql.x() - qr.x(), 1);
    EXPECT_LE((X.hnormalized() - p_c).norm(), 1e-9 * p_c.norm());
    const auto raw_l = rectified_left_pixel(rig, r, rig.left.project(p_left));
    const auto raw_r = rectified_right_pixel(rig, r, rig.right.project(rig.T_right_left * p_left));
    ASSERT_TRUE(raw_l && raw_r);
    EXPECT_LE((*raw_l - ql).norm(), 1e-6);
    EXPECT_LE((*raw_r - qr).norm(), 1e-6);
  }
}

TEST(StereoRectification, RefusesARigWithoutImageSizeOrAnAlphaOutOfRange) {
  StereoRig rig = sim::humanoid_head_rig();
  EXPECT_THROW(rectify_stereo_rig(rig, {.alpha = 1.5}, "rig"), Error);
  rig.left.width = rig.left.height = rig.right.width = rig.right.height = 0;
  EXPECT_THROW(rectify_stereo_rig(rig, {}, "rig"), Error);
}

// Rendered pairs of a board (the simulator's lens model, k1 = -0.05 and the right camera toed in
// 0.3°): after remapping, each corner found in the left image is on the row of the same corner in
// the right image.
TEST(StereoRectification, RenderedCornersShareRowsAfterRectification) {
  const StereoRig rig = sim::humanoid_head_rig();
  const StereoRectification r = rectify_stereo_rig(rig, {}, "rig");
  const RectificationMaps maps = rectification_maps(rig, r);
  sim::RenderOptions options;
  options.supersample = 4;
  options.blur_sigma_px = 1.0;
  std::vector<double> row_differences;
  for (const auto& view : sim::default_chessboard_views(sim::Chessboard{}, 3)) {
    const sim::StereoImages pair = sim::render_stereo(view.scene, rig, view.T_world_left, options);
    const RectifiedImages rect = rectify_images(maps, pair.left, pair.right, "render");
    std::vector<cv::Point2f> corners[2];
    const cv::Mat* images[2] = {&rect.left, &rect.right};
    for (int side = 0; side < 2; ++side) {
      cv::Mat grey;
      cv::cvtColor(*images[side], grey, cv::COLOR_BGR2GRAY);
      ASSERT_TRUE(cv::findChessboardCorners(grey, {9, 6}, corners[side]));
      cv::cornerSubPix(grey, corners[side], {5, 5}, {-1, -1},
                       {cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4});
    }
    ASSERT_EQ(corners[0].size(), corners[1].size());
    for (std::size_t i = 0; i < corners[0].size(); ++i)
      row_differences.push_back(std::abs(corners[0][i].y - corners[1][i].y));
  }
  std::sort(row_differences.begin(), row_differences.end());
  double sum_sq = 0;
  for (double d : row_differences) sum_sq += d * d;
  const double median = row_differences[row_differences.size() / 2];
  const double rms = std::sqrt(sum_sq / static_cast<double>(row_differences.size()));
  std::cerr << "[sim-result] rectified rows: " << row_differences.size()
            << " corner pairs, |dv| median " << median << " px, rms " << rms << " px, max "
            << row_differences.back() << " px\n";
  EXPECT_LE(median, 0.05);
  EXPECT_LE(rms, 0.05);
}

}  // namespace
}  // namespace stereoguide
