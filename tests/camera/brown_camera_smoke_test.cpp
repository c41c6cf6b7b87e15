#include <gtest/gtest.h>

#include "stereoguide/camera/brown_camera.hpp"

namespace stereoguide {
namespace {

TEST(BrownCameraSmoke, ProjectThenUnprojectRoundTrips) {
  BrownCamera cam;
  cam.fx = 600;
  cam.fy = 610;
  cam.cx = 320;
  cam.cy = 240;
  cam.dist = {-0.3, 0.1, 0.001, -0.002, -0.02, 0, 0, 0};
  cam.width = 640;
  cam.height = 480;
  const Eigen::Vector3d p(0.3, -0.2, 1.5);
  const Eigen::Vector2d q = cam.project(p);
  const auto ray = cam.unproject(q);
  ASSERT_TRUE(ray.has_value());
  EXPECT_NEAR((*ray * p.z() - p).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace stereoguide
