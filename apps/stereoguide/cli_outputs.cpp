#include "cli_outputs.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.hpp"
#include "stereoguide/camera/rig_formats.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/image_file.hpp"

namespace stereoguide::cli {

Output& add_json_output(OutputFiles& outputs, const std::string& path, const std::string& option) {
  return outputs.add(path.empty() ? "-" : path, option);
}

Output* add_image_output(OutputFiles& outputs, const std::string& path, const std::string& option) {
  if (path.empty()) return nullptr;
  return &outputs.add(path, option, {.format = OutputFormat::image});
}

void write_json(Output& out, const nlohmann::json& value) { out.write(value.dump(2) + "\n"); }

void add_rig_input(OutputFiles& outputs, const std::string& rig_spec) {
  namespace fs = std::filesystem;
  const auto comma = rig_spec.find(',');
  if (comma != std::string::npos) {
    outputs.add_input(rig_spec.substr(0, comma), "--rig");
    outputs.add_input(rig_spec.substr(comma + 1), "--rig");
    return;
  }
  std::error_code ec;
  if (fs::is_directory(rig_spec, ec)) {
    for (const char* name : {"intrinsics.yml", "extrinsics.yml", "left.yaml", "right.yaml"})
      if (fs::exists(fs::path(rig_spec) / name, ec))
        outputs.add_input(fs::path(rig_spec) / name, "--rig");
    return;
  }
  outputs.add_input(rig_spec, "--rig");
}

void add_stereo_inputs(OutputFiles& outputs, const std::string& rig_path,
                       const std::string& left_path, const std::string& right_path) {
  add_rig_input(outputs, rig_path);
  outputs.add_input(left_path, "--left");
  outputs.add_input(right_path, "--right");
}

cv::Mat read_bgr_image(const std::string& path, bool& greyscale) {
  cv::Mat image = read_image(path, cv::IMREAD_ANYCOLOR);  // 8-bit, 1 or 3 channels
  greyscale = image.channels() == 1;
  if (image.channels() == 3) return image;
  cv::Mat bgr;
  cv::cvtColor(image, bgr, image.channels() == 4 ? cv::COLOR_BGRA2BGR : cv::COLOR_GRAY2BGR);
  return bgr;
}

void check_floor_rig(const StereoRig& rig, const std::string& rig_path) {
  if (!rig.ground)
    throw Error("the rig has no ground_plane; add one with `stereoguide ground --rig " + rig_path +
                    " --left L --right R (--board 9x6 --square S | --height H --pitch-deg P) -o " +
                    rig_path + "`",
                rig_path + ":ground_plane");
}

FloorStereoInput read_floor_stereo_input(const std::string& rig_path, const std::string& left_path,
                                         const std::string& right_path) {
  FloorStereoInput in{load_rig(rig_path), {}, {}, {}};
  bool left_grey = false, right_grey = false;
  in.left = read_bgr_image(left_path, left_grey);
  in.right = read_bgr_image(right_path, right_grey);
  check_floor_rig(in.rig, rig_path);
  const auto size_text = [](const cv::Mat& m) {
    return std::to_string(m.cols) + "x" + std::to_string(m.rows);
  };
  if (in.left.size() != in.right.size())
    throw Error("left and right images differ in size (" + size_text(in.left) + " vs " +
                    size_text(in.right) + ")",
                right_path);
  if (in.left.size() != in.rig.image_size())
    throw Error("image size " + size_text(in.left) + " differs from the rig's " +
                    std::to_string(in.rig.left.width) + "x" + std::to_string(in.rig.left.height),
                left_path);
  if (left_grey || right_grey) in.greyscale_path = left_grey ? left_path : right_path;
  return in;
}

Error greyscale_image_error(const std::string& path) {
  return Error(
      "a greyscale image: the stair is found by its colour, so colour (BGR) images are needed",
      path);
}

}  // namespace stereoguide::cli
