// `stereoguide rectify`: the rig with its rectification (R1 R2 P1 P2 Q) added and, given a pair,
// the rectified images. Thin: camera/stereo_rectification.hpp does the work.
#include <filesystem>
#include <memory>

#include "cli_outputs.hpp"
#include "commands.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/camera/rig_formats.hpp"
#include "stereoguide/camera/stereo_rectification.hpp"
#include "stereoguide/core/image_file.hpp"
#include "stereoguide/core/usage_error.hpp"

namespace stereoguide::cli {

namespace {

struct RectifyArgs {
  std::string rig, out, left, right, out_dir, json;
  double alpha = 0;
};

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

void run_rectify(const RectifyArgs& a) {
  const bool images = !a.left.empty() || !a.right.empty() || !a.out_dir.empty();
  if (images && (a.left.empty() || a.right.empty() || a.out_dir.empty()))
    throw UsageError("--left, --right and --out go together (the pair to rectify and its folder)");
  OutputFiles outputs;
  add_rig_input(outputs, a.rig);
  if (images) {
    outputs.add_input(a.left, "--left");
    outputs.add_input(a.right, "--right");
  }
  Output& rig_out = outputs.add(a.out, "-o", {.may_replace_input = "--rig"});
  Output& json = add_json_output(outputs, a.json);
  Output* left_out = nullptr;
  Output* right_out = nullptr;
  if (images) {
    outputs.add_directory(a.out_dir, "--out");
    const std::filesystem::path dir(a.out_dir);
    left_out =
        &outputs.add((dir / "left_rect.png").string(), "--out", {.format = OutputFormat::image});
    right_out =
        &outputs.add((dir / "right_rect.png").string(), "--out", {.format = OutputFormat::image});
  }
  StereoRig rig = load_rig(a.rig);
  rig.rectification = rectify_stereo_rig(rig, {.alpha = a.alpha}, a.rig);
  rig_out.write(rig_file_text(rig, rig_out.extension(), rig_out.path().given));
  const StereoRectification& r = *rig.rectification;
  nlohmann::json summary = {
      {"alpha", a.alpha},        {"focal_px", r.P1(0, 0)},         {"cx_px", r.P1(0, 2)},
      {"cy_px", r.P1(1, 2)},     {"baseline_m", rig.baseline_m()}, {"R1", matrix_json(r.R1)},
      {"R2", matrix_json(r.R2)}, {"P1", matrix_json(r.P1)},        {"P2", matrix_json(r.P2)},
      {"Q", matrix_json(r.Q)}};
  if (images) {
    const RectifiedImages rectified =
        rectify_images(rectification_maps(rig, r), read_image(a.left, -1 /* unchanged */),
                       read_image(a.right, -1), a.left + " / " + a.right);
    left_out->write_image(rectified.left);
    right_out->write_image(rectified.right);
    summary["images"] = {left_out->path().given, right_out->path().given};
  }
  write_json(json, summary);
  outputs.commit();
}

}  // namespace

void add_rectify_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "rectify", "Add the stereo rectification (R1 R2 P1 P2 Q) to a rig; rectify a pair");
  auto a = std::make_shared<RectifyArgs>();
  cmd->add_option("--rig", a->rig, "Rig in any form `stereoguide rig` accepts")->required();
  cmd->add_option("-o,--output", a->out,
                  "Rig file to write, with R1 R2 P1 P2 Q added (may be the same as --rig)")
      ->required();
  cmd->add_option("--alpha", a->alpha,
                  "cv::stereoRectify's free scaling: 0 keeps only valid pixels (default), 1 keeps "
                  "every source pixel")
      ->check(number_in_range(0, 1));
  cmd->add_option("--left", a->left, "Left image to rectify (one file)");
  cmd->add_option("--right", a->right, "Right image to rectify (one file)");
  cmd->add_option("--out", a->out_dir,
                  "Folder for the rectified pair: left_rect.png, right_rect.png (created)");
  cmd->add_option("--json", a->json, "Write the JSON summary to this file instead of stdout");
  cmd->footer(
      "The rectification is cv::stereoRectify's with CALIB_ZERO_DISPARITY (both rectified\n"
      "principal points equal) for the rig's image size, and the images are remapped with\n"
      "cv::initUndistortRectifyMap (bilinear). R1 (R2) rotates left (right) camera coordinates "
      "into\n"
      "the rectified frame, P1 = K'[I|0], P2 = K'[I|t] with P2(0,3) = f' t_x, Q maps (u, v, d, 1)\n"
      "to 3-D points; see docs/rig-file.md. JSON: alpha, focal_px, cx_px, cy_px, baseline_m, R1, "
      "R2,\n"
      "P1, P2, Q and, with images, the files written.");
  cmd->callback([a] { run_rectify(*a); });
}

}  // namespace stereoguide::cli
