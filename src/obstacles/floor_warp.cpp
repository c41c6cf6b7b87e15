#include "stereoguide/obstacles/floor_warp.hpp"

#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

#include "stereoguide/core/error.hpp"
#include "stereoguide/geometry/plane_homography.hpp"

namespace stereoguide::obstacles {

FloorWarpMaps floor_warp_maps(const StereoRig& rig, const cv::Rect& region) {
  SG_EXPECTS(rig.ground.has_value());
  FloorWarpMaps maps;
  maps.region = region & cv::Rect(0, 0, rig.left.width, rig.left.height);
  maps.map_u = cv::Mat(rig.left.height, rig.left.width, CV_32F, cv::Scalar(-1));
  maps.map_v = cv::Mat(rig.left.height, rig.left.width, CV_32F, cv::Scalar(-1));
  const FloorHomographies fh = floor_homographies(rig);
  // Normalised left → normalised right for floor points: K_r⁻¹ H_lr K_l with H_lr = H_rl⁻¹.
  const Eigen::Matrix3d A = camera_matrix(rig.right).inverse() * fh.H_right_to_left.inverse() * camera_matrix(rig.left);
  const auto& r = maps.region;
  for (int v = r.y; v < r.y + r.height; ++v) {
    float* mu = maps.map_u.ptr<float>(v);
    float* mv = maps.map_v.ptr<float>(v);
    for (int u = r.x; u < r.x + r.width; ++u) {
      const auto xy_u = rig.left.undistort(rig.left.pixel_to_normalized({u, v}));
      if (!xy_u) continue;
      const Eigen::Vector3d x = A * xy_u->homogeneous();
      if (!(x.z() > 1e-12)) continue;
      const Eigen::Vector2d q = rig.right.normalized_to_pixel(rig.right.distort(x.hnormalized()));
      mu[u] = static_cast<float>(q.x());
      mv[u] = static_cast<float>(q.y());
    }
  }
  return maps;
}

cv::Mat warp_right_to_left(const FloorWarpMaps& maps, const cv::Mat& right, cv::Mat* valid) {
  cv::Mat out;
  cv::remap(right, out, maps.map_u, maps.map_v, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  if (valid) {
    const cv::Mat inside_u = (maps.map_u >= 0) & (maps.map_u <= right.cols - 1);
    const cv::Mat inside_v = (maps.map_v >= 0) & (maps.map_v <= right.rows - 1);
    *valid = inside_u & inside_v;
  }
  return out;
}

}  // namespace stereoguide::obstacles
