// Demo stage "scene": the default scene the later stages look at, as the cameras see it.
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "report/demo_stages.hpp"
#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/atomic_file.hpp"
#include "stereoguide/sim/truth.hpp"

namespace stereoguide::report {

namespace {

cv::Mat labelled_pair(const cv::Mat& left, const cv::Mat& right) {
  cv::Mat pair;
  cv::hconcat(left, right, pair);
  for (const auto& [text, x] : {std::pair{"left", 10}, std::pair{"right", left.cols + 10}}) {
    cv::putText(pair, text, {x, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.8, {0, 0, 0}, 4, cv::LINE_AA);
    cv::putText(pair, text, {x, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.8, {255, 255, 255}, 2,
                cv::LINE_AA);
  }
  return pair;
}

}  // namespace

StageOutput run_scene_stage(const StageContext& context) {
  const auto dir = context.out_dir / "scene";
  sim::write_rendered_scene(dir, *context.rendered);
  sim::write_scene_file(dir / "scene.yaml", *context.scene);
  write_image_atomically(dir / "pair.png", labelled_pair(context.rendered->images.left,
                                                         context.rendered->images.right));

  const StereoRig& rig = context.rendered->rig;
  const auto truth = sim::stair_measurement_truth(context.scene->scene.stairs.at(0), rig.left,
                                                  context.scene->T_world_left);
  Table table;
  table.header = {"quantity", "value"};
  table.rows = {
      {"image size", std::to_string(rig.left.width) + " × " + std::to_string(rig.left.height)},
      {"focal length (left) px", fixed(rig.left.fx, 1)},
      {"baseline mm", fixed(rig.baseline_m() * 1000, 1)},
      {"camera height m", fixed(rig.ground ? rig.ground->camera_height_m() : NAN, 3)},
      {"camera pitch down deg",
       fixed(rig.ground ? rig.ground->pitch_down_rad() * 180 / kPi : NAN, 2)},
      {"stair distance m (truth)", fixed(truth.distance_m, 3)},
      {"stair yaw deg (truth)", fixed(truth.yaw_deg, 2)},
      {"step height mm (truth)", fixed(truth.step_height_m * 1000, 1)},
  };
  Panel panel;
  panel.title = "The default scene through the humanoid's stereo head";
  panel.text =
      "Ray-cast with the lens's distortion, 2×2 supersampling, sensor noise and blur. The stair's "
      "faces are painted flat green, as in paper A: there is no texture on them for dense "
      "matching.";
  panel.image = Image{"scene/pair.png", "left and right images of the default scene"};
  panel.table = table;
  const auto scene_path = shell_path(dir / "scene.yaml");
  panel.commands = {"stereoguide sim render --scene " + scene_path + " --out rendered/"};

  StageOutput out;
  out.section = {"scene",
                 "Scene",
                 "What the robot sees: a textured floor, a green stair, a red ball.",
                 {panel}};
  out.headline = "rendered the default scene (" + dir.string() + ")";
  return out;
}

}  // namespace stereoguide::report
