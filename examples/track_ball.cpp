// Track a red ball and print its 3-D position, one line per stereo frame.
//   track_ball rig.yaml LEFT RIGHT
// LEFT/RIGHT: two videos, two camera indices (0 1), or two quoted globs ('l_*.png' 'r_*.png').
#include <cstdio>
#include <iostream>
#include <stereoguide/ball/stereo_ball_tracker.hpp>
#include <stereoguide/ball/video_stereo_source.hpp>
#include <stereoguide/camera/rig_file.hpp>
#include <stereoguide/core/error.hpp>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: track_ball RIG LEFT RIGHT\n";
    return 2;
  }
  try {
    const stereoguide::StereoRig rig = stereoguide::read_rig_file(argv[1]);
    // A frame source hides where frames come from; a robot can implement
    // robot::StereoFrameSource for its own driver. Files are timed at 30 frames per second.
    auto source = stereoguide::ball::open_stereo_source(argv[2], argv[3], 30.0);
    // The tracker keeps its Kalman filter between calls: one per stream.
    stereoguide::ball::BallTrackerOptions options;
    options.min_depth_m = 0.2;  // the ball may come closer than the 0.3 m default
    stereoguide::ball::StereoBallTracker tracker(rig, options);
    while (auto frame = source->next()) {
      const auto ball = tracker.process(frame->left, frame->right, frame->time_s);
      if (!ball.found()) {  // never an invented position: the status says why
        std::printf("%4d %7.3f s  %s\n", ball.frame, ball.time_s, to_string(ball.status));
        continue;
      }
      // Left camera frame, metres (x right, y down, z forward: docs/conventions.md).
      const Eigen::Vector3d p = ball.measurement->sphere.center_left;
      std::printf("%4d %7.3f s  position_m %.4f %.4f %.4f  radius_m %.4f\n", ball.frame,
                  ball.time_s, p.x(), p.y(), p.z(), ball.measurement->sphere.radius_m);
    }
    return 0;
  } catch (const stereoguide::Error& e) {
    std::cerr << "error: " << e.problem() << " (" << e.where() << ")\n";
    return 1;
  }
}
