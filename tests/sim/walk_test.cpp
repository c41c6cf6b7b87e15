// The walk of `sim render --walk`: straight ahead on the floor, height and orientation kept.
#include "stereoguide/sim/walk.hpp"

#include <gtest/gtest.h>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::sim {
namespace {

TEST(Walk, MovesAlongTheHeadingOnTheFloorKeepingHeightAndOrientation) {
  SceneFile sf = default_scene_file();
  // Turned 30 degrees left about the world's vertical: the walk follows the heading.
  sf.T_world_left.linear() =
      Eigen::AngleAxisd(30.0 * kDeg, Eigen::Vector3d::UnitZ()) * sf.T_world_left.linear();
  const WalkOptions o{.frames = 5, .walk_m = 2.0, .fps = 10};
  const Eigen::Isometry3d first = walk_pose(sf, o, 0), last = walk_pose(sf, o, 4);
  EXPECT_TRUE(first.isApprox(sf.T_world_left));
  const Eigen::Vector3d step = last.translation() - first.translation();
  EXPECT_NEAR(step.norm(), 2.0, 1e-12);
  EXPECT_NEAR(step.z(), 0.0, 1e-12);
  EXPECT_NEAR(std::atan2(step.y(), step.x()), 30.0 * kDeg, 1e-12);
  EXPECT_TRUE(last.linear().isApprox(first.linear(), 1e-12));
  EXPECT_NEAR((walk_pose(sf, o, 2).translation() - first.translation()).norm(), 1.0, 1e-12);
}

TEST(Walk, OptionsOutOfRangeAreRefused) {
  EXPECT_THROW(validate_walk_options({.frames = 0}), Error);
  EXPECT_THROW(validate_walk_options({.walk_m = -1}), Error);
  EXPECT_THROW(validate_walk_options({.fps = 0}), Error);
  EXPECT_NO_THROW(validate_walk_options({}));
}

}  // namespace
}  // namespace stereoguide::sim
