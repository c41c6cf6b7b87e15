#include "stereoguide/features/sad_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "support/test_support.hpp"

namespace sgf = stereoguide::features;
using stereoguide::StereoRig;

namespace {

// A rectified rig (identical pinholes, right camera b metres to the right): disparity f b / Z.
StereoRig rectified_rig(double f, int w, int h, double b) {
  StereoRig rig;
  rig.left.fx = rig.left.fy = f;
  rig.left.cx = (w - 1) / 2.0;
  rig.left.cy = (h - 1) / 2.0;
  rig.left.width = w;
  rig.left.height = h;
  rig.right = rig.left;
  rig.T_right_left = Eigen::Isometry3d::Identity();
  rig.T_right_left.translation() = Eigen::Vector3d(-b, 0, 0);
  return rig;
}

cv::Mat smooth_texture(int w, int h, unsigned seed) {
  cv::Mat n(h, w, CV_32F);
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(n, n, cv::Size(0, 0), 1.5);
  cv::normalize(n, n, 20, 235, cv::NORM_MINMAX);
  return n;
}

struct Scores {
  int n = 0, within_half = 0, within_one = 0;
  void add(double err) {
    ++n;
    within_half += err <= 0.5;
    within_one += err <= 1.0;
  }
  double half() const { return n ? double(within_half) / n : 0; }
  double one() const { return n ? double(within_one) / n : 0; }
};

// SAD sub-pixel matching at corner-like points of a rectified real pair against ground truth,
// and OpenCV StereoBM / StereoSGBM disparities read at the same points.
void evaluate_real_pair(const std::string& name, const cv::Mat& L, const cv::Mat& R,
                        const cv::Mat& gt_disp, const cv::Mat* gt_right, int num_disp,
                        double min_half, double min_one) {
  const double f = 500, b = 0.1;
  const StereoRig rig = rectified_rig(f, L.cols, L.rows, b);
  sgf::SadOptions o;
  o.half_window_px = 5;
  o.min_depth_m = f * b / num_disp;
  o.max_depth_m = f * b / 1.0;
  o.max_cost_ratio = 1.0;  // report every point (the comparison is at the same points)
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(L, corners, 400, 0.01, 8, cv::noArray(), 5);
  cv::Mat bm_disp, sgbm_disp;
  auto bm = cv::StereoBM::create(num_disp, 11);
  bm->compute(L, R, bm_disp);
  auto sgbm = cv::StereoSGBM::create(0, num_disp, 5, 8 * 25, 32 * 25, 1, 0, 10, 100, 2,
                                     cv::StereoSGBM::MODE_SGBM_3WAY);
  sgbm->compute(L, R, sgbm_disp);
  Scores sad, obm, osgbm;
  const int margin = num_disp + 8;
  for (const auto& c : corners) {
    const int u = static_cast<int>(std::lround(c.x)), v = static_cast<int>(std::lround(c.y));
    if (u < margin || v < 8 || u >= L.cols - 8 || v >= L.rows - 8) continue;
    const double d_true = gt_disp.at<float>(v, u);
    if (d_true <= 0) continue;
    if (gt_right) {  // skip occluded points (left-right inconsistent ground truth)
      const int ur = static_cast<int>(std::lround(u - d_true));
      if (ur < 0 || std::abs(gt_right->at<float>(v, ur) - d_true) > 1.0) continue;
    }
    const auto m = sgf::match_point_sad(rig, L, R, Eigen::Vector2d(u, v), o);
    sad.add(m ? std::abs((u - m->q_right_px.x()) - d_true) : 1e9);
    const short db = bm_disp.at<short>(v, u), ds = sgbm_disp.at<short>(v, u);
    obm.add(db > 0 ? std::abs(db / 16.0 - d_true) : 1e9);
    osgbm.add(ds > 0 ? std::abs(ds / 16.0 - d_true) : 1e9);
  }
  std::printf(
      "%s: %d points | SAD ROI %.3f / %.3f | StereoBM %.3f / %.3f | StereoSGBM %.3f / %.3f "
      "(fraction within 0.5 px / 1 px)\n",
      name.c_str(), sad.n, sad.half(), sad.one(), obm.half(), obm.one(), osgbm.half(), osgbm.one());
  ASSERT_GT(sad.n, 100);
  EXPECT_GE(sad.half(), min_half);
  EXPECT_GE(sad.one(), min_one);
}

}  // namespace

TEST(SadMatcher, RecoversSubpixelDisparityOnRectifiedTexture) {
  const int w = 320, h = 240;
  const cv::Mat tex = smooth_texture(w + 40, h, 3);
  for (double d_true : {12.0, 12.25, 12.5, 17.8}) {
    // right(u) = left(u + d): shift by d with bilinear-free Fourier-exact resampling is overkill;
    // cubic warp of a smooth texture is accurate to ≪ 0.05 px.
    cv::Mat Lf = tex(cv::Rect(20, 0, w, h)).clone(), Rf;
    const cv::Mat A = (cv::Mat_<double>(2, 3) << 1, 0, 20 + d_true, 0, 1, 0);
    cv::warpAffine(tex, Rf, A, cv::Size(w, h), cv::INTER_CUBIC | cv::WARP_INVERSE_MAP);
    cv::Mat L, R;
    Lf.convertTo(L, CV_8U);
    Rf.convertTo(R, CV_8U);
    const StereoRig rig = rectified_rig(400, w, h, 0.1);
    double max_err = 0;
    for (int v = 40; v < h - 40; v += 37)
      for (int u = 60; u < w - 30; u += 41) {
        const auto m = sgf::match_point_sad(rig, L, R, Eigen::Vector2d(u, v));
        ASSERT_TRUE(m) << u << "," << v;
        EXPECT_NEAR(m->q_right_px.y(), v, 1e-6);
        max_err = std::max(max_err, std::abs((u - m->q_right_px.x()) - d_true));
        EXPECT_NEAR(1.0 / m->inverse_depth_per_m, 400 * 0.1 / d_true, 0.02 * 400 * 0.1 / d_true);
      }
    EXPECT_LT(max_err, 0.15) << "d " << d_true;
  }
}

TEST(SadMatcher, RejectsPointsWithoutRoomForTheBlock) {
  const StereoRig rig = rectified_rig(400, 100, 100, 0.1);
  const cv::Mat img(100, 100, CV_8U, cv::Scalar(100));
  EXPECT_FALSE(sgf::match_point_sad(rig, img, img, Eigen::Vector2d(2, 50)));
}

TEST(SadMatcherRealData, MiddleburyCones) {
  using stereoguide::testing::data_path;
  const cv::Mat L =
      cv::imread(data_path("middlebury-cones/left.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat R =
      cv::imread(data_path("middlebury-cones/right.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat DL =
      cv::imread(data_path("middlebury-cones/disp_left.tif").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat DR =
      cv::imread(data_path("middlebury-cones/disp_right.tif").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(L.empty() || R.empty() || DL.empty() || DR.empty());
  ASSERT_EQ(DL.type(), CV_32F);
  evaluate_real_pair("Cones", L, R, DL, &DR, 64, 0.60, 0.80);
}

TEST(SadMatcherRealData, MiddleburyAloe) {
  using stereoguide::testing::data_path;
  cv::Mat L = cv::imread(data_path("opencv-samples/aloeL.jpg").string(), cv::IMREAD_GRAYSCALE);
  cv::Mat R = cv::imread(data_path("opencv-samples/aloeR.jpg").string(), cv::IMREAD_GRAYSCALE);
  cv::Mat G = cv::imread(data_path("opencv-samples/aloeGT.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(L.empty() || R.empty() || G.empty());
  cv::Mat Gf;
  G.convertTo(Gf, CV_32F);  // integer ground truth: quantised to 1 px (±0.5 px by itself)
  evaluate_real_pair("Aloe", L, R, Gf, nullptr, 224, 0.40, 0.75);
}
