// stereoguide ground: writes ground_plane into a rig file, from a chessboard on the floor or the
// head's kinematics; reports the stereo-only floor fit's disagreement (library in calib/ and
// obstacles/floor_plane_fit.hpp).
#include <cmath>
#include <iostream>

#include "cli_outputs.hpp"
#include "commands.hpp"
#include "stereoguide/calib/ground_plane.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/camera/rig_formats.hpp"
#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/atomic_file.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/obstacles/floor_plane_fit.hpp"

namespace stereoguide::cli {

namespace {
nlohmann::json plane_json(const GroundPlane& g) {
  return {g.normal_left.x(), g.normal_left.y(), g.normal_left.z(), g.d_m};
}
}  // namespace

void add_ground_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "ground", "Write the ground plane into a rig file (board on the floor or head kinematics)");
  struct Args {
    std::string rig, left, right, out, board, json;
    std::optional<double> square_m, height_m, pitch_deg;
    double roll_deg = 0;
    double max_angle_deg = 2.0, max_offset_m = 0.02;
    double check_angle_deg = 1.5, check_height_m = 0.03;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--rig", a->rig, "Input rig file")->required();
  cmd->add_option("--left", a->left,
                  "Left image (board mode; also used for the stereo floor check)");
  cmd->add_option("--right", a->right, "Right image");
  cmd->add_option("-o,--output", a->out, "Rig file to write (may be the same as --rig)")
      ->required();
  cmd->add_option("--board", a->board,
                  "Board mode: inner corners COLSxROWS of a board lying on the floor");
  cmd->add_option("--square", a->square_m, "Board mode: square side in metres");
  cmd->add_option("--height", a->height_m,
                  "Kinematic mode: left camera height above the floor, metres");
  cmd->add_option("--pitch-deg", a->pitch_deg,
                  "Kinematic mode: camera pitch below the horizon, degrees");
  cmd->add_option("--roll-deg", a->roll_deg,
                  "Kinematic mode: roll about the optical axis, degrees (clockwise in image +)")
      ->capture_default_str();
  cmd->add_option("--max-angle-deg", a->max_angle_deg,
                  "Board mode: allowed left/right plane normal disagreement")
      ->capture_default_str();
  cmd->add_option("--max-offset-m", a->max_offset_m,
                  "Board mode: allowed left/right plane offset disagreement")
      ->capture_default_str();
  cmd->add_option(
         "--check-max-angle-deg", a->check_angle_deg,
         "Stereo floor check: normal disagreement with the written plane above which it warns")
      ->capture_default_str();
  cmd->add_option("--check-max-height-m", a->check_height_m,
                  "Stereo floor check: camera-height disagreement with the written plane above "
                  "which it warns")
      ->capture_default_str();
  cmd->add_option("--json", a->json, "Write the JSON summary to this file instead of stdout");
  cmd->footer(
      "With --left and --right the plane is also fitted from the stereo pair alone (SAD-matched "
      "floor points, "
      "RANSAC) and compared with the plane written: `stereo_floor_fit` in the JSON, with `agrees` "
      "false and a "
      "warning on stderr when they differ by more than --check-max-angle-deg / "
      "--check-max-height-m (a bumped "
      "camera, a wrong pitch). The rig file is written either way.");
  cmd->callback([a] {
    const bool board_mode = !a->board.empty();
    const bool kin_mode = a->height_m.has_value() || a->pitch_deg.has_value();
    if (board_mode == kin_mode)
      throw Error("give either --board and --square, or --height and --pitch-deg",
                  "--board/--height");
    // Arguments and output paths first, so a typo fails before the images are read and fitted.
    OutputFiles outputs;
    add_rig_input(outputs, a->rig);
    if (!a->left.empty()) outputs.add_input(a->left, "--left");
    if (!a->right.empty()) outputs.add_input(a->right, "--right");
    // `-o` may name the --rig it updates: the rig is read before the new one replaces it.
    Output& rig_out = outputs.add(a->out, "-o", {.may_replace_input = "--rig"});
    Output& json = add_json_output(outputs, a->json);
    std::optional<calib::BoardSpec> board;
    if (board_mode) {
      if (!a->square_m) throw Error("--square is required with --board", "--square");
      board = calib::parse_board(a->board, *a->square_m);
    } else if (a->square_m) {
      throw Error(
          "--square belongs to board mode (--board); kinematic mode takes --height and --pitch-deg",
          "--square");
    }
    StereoRig rig = load_rig(a->rig);
    nlohmann::json j;
    cv::Mat left, right;
    if (!a->left.empty()) left = read_image(a->left);
    if (!a->right.empty()) right = read_image(a->right);
    if (!left.empty() && !right.empty() && left.size() != right.size())
      throw Error("the left and right images differ in size", a->left + " / " + a->right);
    // OpenCV stereo_calib's files carry no image size: take it from the images.
    if (rig.left.width == 0 && rig.left.height == 0 && (!left.empty() || !right.empty())) {
      const cv::Size size = left.empty() ? right.size() : left.size();
      for (BrownCamera* c : {&rig.left, &rig.right}) {
        c->width = size.width;
        c->height = size.height;
      }
    }
    auto size_text = [](cv::Size s) {
      return std::to_string(s.width) + "x" + std::to_string(s.height);
    };
    if (!left.empty() && left.size() != rig.image_size())
      throw Error("image size " + size_text(left.size()) + " differs from the rig's " +
                      size_text(rig.image_size()),
                  a->left);
    if (!right.empty() && right.size() != rig.image_size())
      throw Error("image size " + size_text(right.size()) + " differs from the rig's " +
                      size_text(rig.image_size()),
                  a->right);
    if (board_mode) {
      if (left.empty() || right.empty())
        throw Error("--left and --right are required with --board", "--left/--right");
      calib::BoardGroundOptions o;
      o.max_normal_angle_deg = a->max_angle_deg;
      o.max_offset_difference_m = a->max_offset_m;
      const auto g = calib::ground_from_board(rig, left, right, *board, o);
      if (!g) throw Error(g.message(), a->left + " / " + a->right);
      j = {{"mode", "board"},
           {"left_only", plane_json(g->plane_left_only)},
           {"right_only", plane_json(g->plane_right_only)},
           {"normal_angle_deg", g->normal_angle_deg},
           {"offset_difference_m", g->offset_difference_m},
           {"pnp_rms_left_px", g->rms_left_px},
           {"pnp_rms_right_px", g->rms_right_px},
           {"stereo_square_m",
            g->stereo_square_m ? nlohmann::json(*g->stereo_square_m) : nlohmann::json(nullptr)}};
      if (!g->consistent) {
        throw Error("the board's plane seen by the left and right cameras disagrees (" +
                        std::to_string(g->normal_angle_deg) + " deg, " +
                        std::to_string(g->offset_difference_m) +
                        " m): the rig calibration does not fit this pair (camera bumped?)",
                    a->rig);
      }
      rig.ground = g->plane;
    } else {
      if (!a->height_m || !a->pitch_deg)
        throw Error("--height and --pitch-deg are both required", "--height/--pitch-deg");
      if (!(*a->height_m > 0) || !std::isfinite(*a->height_m))
        throw Error("must be a positive height in metres", "--height");
      if (!std::isfinite(*a->pitch_deg) || std::abs(*a->pitch_deg) >= 90)
        throw Error("must be in (-90, 90)", "--pitch-deg");
      if (!std::isfinite(a->roll_deg)) throw Error("must be finite", "--roll-deg");
      rig.ground = calib::ground_from_kinematics(*a->height_m, *a->pitch_deg * kPi / 180,
                                                 a->roll_deg * kPi / 180);
      j = {{"mode", "kinematics"}};
    }
    j["ground_plane"] = plane_json(*rig.ground);
    j["camera_height_m"] = rig.ground->d_m;
    // Stereo-only robust floor fit (obstacles module): a bumped camera shows as disagreement.
    if (!left.empty() && !right.empty()) {
      const auto fit = obstacles::estimate_floor_plane_from_stereo(rig, left, right);
      if (fit && fit->normal_angle_deg && fit->height_difference_m) {
        const bool agrees = *fit->normal_angle_deg <= a->check_angle_deg &&
                            std::abs(*fit->height_difference_m) <= a->check_height_m;
        j["stereo_floor_fit"] = {{"plane", plane_json(fit->plane)},
                                 {"inliers", fit->inliers},
                                 {"normal_angle_deg", *fit->normal_angle_deg},
                                 {"height_difference_m", *fit->height_difference_m},
                                 {"agrees", agrees}};
        if (!agrees) {
          std::cerr << "warning: the floor seen by the stereo pair disagrees with the ground plane "
                       "written by "
                    << *fit->normal_angle_deg << " deg and " << *fit->height_difference_m
                    << " m in camera height: camera bumped, or wrong height/pitch?\n";
        }
      } else if (fit) {
        j["stereo_floor_fit"] = {{"plane", plane_json(fit->plane)}, {"inliers", fit->inliers}};
      } else {
        j["stereo_floor_fit"] = {{"failed", fit.message()}};
      }
    }
    validate_rig(rig, "ground result");
    rig_out.write(rig_file_text(rig, rig_out.extension(), a->out));
    j["rig"] = a->out;
    write_json(json, j);
    outputs.commit();
  });
}

}  // namespace stereoguide::cli
