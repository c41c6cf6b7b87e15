#include "stereoguide/obstacles/floor_warp.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "stereoguide/core/error.hpp"
#include "stereoguide/geometry/plane_homography.hpp"

namespace stereoguide::obstacles {

namespace {

// Grid node coordinates 0, s, 2s, …, always ending at n − 1.
std::vector<int> grid_nodes(int n, int s) {
  std::vector<int> g;
  for (int k = 0; k < n - 1; k += s) g.push_back(k);
  g.push_back(n - 1);
  return g;
}

}  // namespace

FloorWarpMaps floor_warp_maps_cropped(const StereoRig& rig, const cv::Rect& region,
                                      int grid_step_px, int sample_step_px) {
  SG_EXPECTS(rig.ground.has_value());
  SG_EXPECTS(grid_step_px >= 1 && sample_step_px >= 1);
  FloorWarpMaps maps;
  maps.region = region & cv::Rect(0, 0, rig.left.width, rig.left.height);
  const cv::Rect& rf = maps.region;
  const int s = sample_step_px;
  // Map pixel (x, y) ↔ left pixel (rf.x + s·x, rf.y + s·y); below, r is the map's own grid.
  const cv::Rect r(rf.x, rf.y, (rf.width + s - 1) / s, (rf.height + s - 1) / s);
  maps.map_u = cv::Mat(r.size(), CV_32F, cv::Scalar(-1));
  maps.map_v = cv::Mat(r.size(), CV_32F, cv::Scalar(-1));
  if (r.empty()) return maps;
  // Normalised left → normalised right for floor points, the plane-induced map of n·X + d = 0:
  // X_r = (R − T nᵀ/d) X_l. Built directly, not as K_r⁻¹ H_rl⁻¹ K_l from the floor homographies:
  // those are normalised by h33, which is 0 when the floor point under the camera lies on its
  // principal plane (a level camera, pitch 0), and aborted there.
  const GroundPlane& ground = *rig.ground;
  // d > 0 (the camera above the floor; rig files and scenes require it) is what makes n·ray < 0
  // mean "in front of the camera" below.
  SG_EXPECTS(ground.d_m > 0);
  const Eigen::Matrix3d A = rig.T_right_left.linear() - rig.T_right_left.translation() *
                                                            ground.normal_left.transpose() /
                                                            ground.d_m;
  auto exact = [&](int u, int v, float& out_u, float& out_v) {
    const auto xy_u = rig.left.undistort(rig.left.pixel_to_normalized({u, v}));
    if (!xy_u) return false;
    // Only rays that meet the floor in front of the camera (n·ray < 0; at or above the horizon
    // there is no floor point to map: a level camera sees that in half its image).
    if (!(ground.normal_left.dot(xy_u->homogeneous()) < 0)) return false;
    const Eigen::Vector3d x = A * xy_u->homogeneous();
    if (!(x.z() > 1e-12)) return false;
    const Eigen::Vector2d q = rig.right.normalized_to_pixel(rig.right.distort(x.hnormalized()));
    out_u = static_cast<float>(q.x());
    out_v = static_cast<float>(q.y());
    return true;
  };
  if (grid_step_px <= s) {
    for (int y = 0; y < r.height; ++y) {
      float* mu = maps.map_u.ptr<float>(y);
      float* mv = maps.map_v.ptr<float>(y);
      for (int x = 0; x < r.width; ++x) exact(r.x + s * x, r.y + s * y, mu[x], mv[x]);
    }
    return maps;
  }
  const int g = std::max(1, grid_step_px / s);  // node spacing in map pixels
  const std::vector<int> gx = grid_nodes(r.width, g), gy = grid_nodes(r.height, g);
  const int nx = static_cast<int>(gx.size()), ny = static_cast<int>(gy.size());
  std::vector<float> nu(static_cast<std::size_t>(nx * ny)), nv(nu.size());
  std::vector<char> ok(nu.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j * nx + i);
      ok[k] = exact(r.x + s * gx[i], r.y + s * gy[j], nu[k], nv[k]);
    }
  // Bilinear fill of each grid cell whose four corners are defined; a cell with an undefined
  // corner (a ray that misses the floor) is left at −1, like the exact map there.
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const std::size_t k00 = static_cast<std::size_t>(j * nx + i), k10 = k00 + 1, k01 = k00 + nx,
                        k11 = k01 + 1;
      if (!(ok[k00] && ok[k10] && ok[k01] && ok[k11])) continue;
      const int x0 = gx[i], x1 = gx[i + 1], y0 = gy[j], y1 = gy[j + 1];
      const float iw = 1.0f / static_cast<float>(x1 - x0), ih = 1.0f / static_cast<float>(y1 - y0);
      for (int y = y0; y <= y1; ++y) {
        const float b = static_cast<float>(y - y0) * ih;
        const float u0 = nu[k00] + b * (nu[k01] - nu[k00]), u1 = nu[k10] + b * (nu[k11] - nu[k10]);
        const float v0 = nv[k00] + b * (nv[k01] - nv[k00]), v1 = nv[k10] + b * (nv[k11] - nv[k10]);
        float* mu = maps.map_u.ptr<float>(y);
        float* mv = maps.map_v.ptr<float>(y);
        for (int x = x0; x <= x1; ++x) {
          const float a = static_cast<float>(x - x0) * iw;
          mu[x] = u0 + a * (u1 - u0);
          mv[x] = v0 + a * (v1 - v0);
        }
      }
    }
  return maps;
}

FloorWarpMaps floor_warp_maps(const StereoRig& rig, const cv::Rect& region, int grid_step_px) {
  const FloorWarpMaps crop = floor_warp_maps_cropped(rig, region, grid_step_px);
  FloorWarpMaps maps;
  maps.region = crop.region;
  maps.map_u = cv::Mat(rig.left.height, rig.left.width, CV_32F, cv::Scalar(-1));
  maps.map_v = cv::Mat(rig.left.height, rig.left.width, CV_32F, cv::Scalar(-1));
  if (!crop.region.empty()) {
    crop.map_u.copyTo(maps.map_u(crop.region));
    crop.map_v.copyTo(maps.map_v(crop.region));
  }
  return maps;
}

cv::Mat warp_right_to_left(const FloorWarpMaps& maps, const cv::Mat& right, cv::Mat* valid) {
  cv::Mat out;
  cv::remap(right, out, maps.map_u, maps.map_v, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar::all(0));
  if (valid) {
    const cv::Mat inside_u = (maps.map_u >= 0) & (maps.map_u <= right.cols - 1);
    const cv::Mat inside_v = (maps.map_v >= 0) & (maps.map_v <= right.rows - 1);
    *valid = inside_u & inside_v;
  }
  return out;
}

}  // namespace stereoguide::obstacles
