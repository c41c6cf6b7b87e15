#pragma once
// Rigs used by the geometry tests: a verging, slightly rotated, distorted pair and a floor.
#include <cmath>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide::testing {

inline BrownCamera distorted_camera(double f, double k1) {
  BrownCamera c;
  c.fx = f;
  c.fy = f * 1.01;
  c.cx = 322.5;
  c.cy = 237.25;
  c.dist = {k1, 0.05, 0.0008, -0.0005, -0.01, 0, 0, 0};
  c.width = 640;
  c.height = 480;
  return c;
}

// Right camera 9 cm to the right, verging 2° inward, a little tilt; floor 1.6 m below, camera
// pitched down 28° (the floor normal in the camera frame points up-and-back).
inline StereoRig humanoid_rig() {
  StereoRig rig;
  rig.left = distorted_camera(600, -0.25);
  rig.right = distorted_camera(610, -0.2);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(-2.0 * M_PI / 180, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.3 * M_PI / 180, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  rig.T_right_left.linear() = R;
  rig.T_right_left.translation() = -R * Eigen::Vector3d(0.09, 0.002, -0.001);
  const double pitch = 28.0 * M_PI / 180;
  rig.ground = GroundPlane{Eigen::Vector3d(0, -std::cos(pitch), -std::sin(pitch)), 1.6};
  return rig;
}

}  // namespace stereoguide::testing
