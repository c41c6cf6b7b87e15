// ROS camera_info pairs (ros_camera_info.hpp): read with yaml-cpp after the bounds check, written
// in camera_calibration_parsers' layout.
#include "stereoguide/camera/ros_camera_info.hpp"

#include <sstream>

#include "plain_yaml.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/camera/stereo_rectification.hpp"
#include "stereoguide/core/document_reader.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide {

namespace {

constexpr const char* kGroundKey = "stereoguide_ground_plane";

struct CameraInfo {
  int width = 0, height = 0;
  Eigen::Matrix3d K;
  std::vector<double> D;
  Eigen::Matrix3d R;
  Eigen::Matrix<double, 3, 4> P;
  std::optional<GroundPlane> ground;
};

// The coefficient count of each model camera_calibration_parsers writes; a missing
// distortion_model (files older than ROS Diamondback) is taken from the count, as ROS does.
int coefficient_count(const std::string& model, const std::string& where) {
  if (model == "plumb_bob") return 5;
  if (model == "rational_polynomial") return 8;
  if (model == "equidistant" || model == "fisheye")
    throw Error("distortion_model " + model +
                    " (OpenCV's fisheye) cannot be represented: stereoguide's cameras are "
                    "pinhole + Brown-Conrady (plumb_bob, rational_polynomial)",
                where);
  throw Error(
      "unknown distortion_model '" + model + "': supported are plumb_bob and rational_polynomial",
      where);
}

CameraInfo parse_camera_info(const std::string& text, const std::string& file) {
  const YAML::Node root = plain_yaml::parse(text, file);
  const auto at = [&](const std::string& key) { return file + ":" + key; };
  CameraInfo c;
  c.width = plain_yaml::positive_int(plain_yaml::require(root, "image_width", file, "image_width"),
                                     at("image_width"));
  c.height = plain_yaml::positive_int(
      plain_yaml::require(root, "image_height", file, "image_height"), at("image_height"));
  c.K = plain_yaml::rows_cols_data(
      plain_yaml::require(root, "camera_matrix", file, "camera_matrix"), at("camera_matrix"), 3, 3);
  const YAML::Node d_node =
      plain_yaml::require(root, "distortion_coefficients", file, "distortion_coefficients");
  int count = -1;
  if (plain_yaml::has(root, "distortion_model")) {
    count = coefficient_count(plain_yaml::text(root["distortion_model"], at("distortion_model")),
                              at("distortion_model"));
  } else if (d_node.IsMap() && plain_yaml::has(d_node, "cols")) {
    count = plain_yaml::positive_int(d_node["cols"], at("distortion_coefficients.cols"));
    if (count != 5 && count != 8)
      throw Error(
          "without distortion_model, 5 (plumb_bob) or 8 (rational_polynomial) "
          "coefficients are needed, got " +
              std::to_string(count),
          at("distortion_coefficients"));
  }
  const Eigen::MatrixXd D =
      plain_yaml::rows_cols_data(d_node, at("distortion_coefficients"), 1, count < 0 ? 5 : count);
  c.D.assign(D.data(), D.data() + D.size());
  c.R = plain_yaml::rows_cols_data(
      plain_yaml::require(root, "rectification_matrix", file, "rectification_matrix"),
      at("rectification_matrix"), 3, 3);
  c.P = plain_yaml::rows_cols_data(
      plain_yaml::require(root, "projection_matrix", file, "projection_matrix"),
      at("projection_matrix"), 3, 4);
  if (plain_yaml::has(root, kGroundKey)) {
    const std::vector<double> g = plain_yaml::numbers(root[kGroundKey], at(kGroundKey), 4);
    c.ground = GroundPlane{.normal_left = {g[0], g[1], g[2]}, .d_m = g[3]};
  }
  return c;
}

BrownCamera to_camera(const CameraInfo& c, const std::string& file) {
  cv::Mat K(3, 3, CV_64F), D(1, static_cast<int>(c.D.size()), CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) K.at<double>(i, j) = c.K(i, j);
  for (std::size_t i = 0; i < c.D.size(); ++i) D.at<double>(static_cast<int>(i)) = c.D[i];
  try {
    return BrownCamera::from_opencv(K, D, {c.width, c.height}, file + ":camera_matrix");
  } catch (const Error& e) {
    throw Error("camera_matrix: " + e.problem(), e.where());
  }
}

std::string matrix_entry(const std::string& key, const Eigen::MatrixXd& m) {
  std::vector<double> data;
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) data.push_back(m(i, j));
  std::ostringstream s;
  s << key << ":\n  rows: " << m.rows() << "\n  cols: " << m.cols()
    << "\n  data: " << plain_yaml::format_list(data) << "\n";
  return s.str();
}

std::string camera_info_text(const StereoRig& rig, const BrownCamera& camera,
                             const std::string& name, const Eigen::Matrix3d& R,
                             const Eigen::Matrix<double, 3, 4>& P, bool with_ground) {
  std::ostringstream s;
  s << "image_width: " << camera.width << "\nimage_height: " << camera.height
    << "\ncamera_name: " << name << "\n";
  Eigen::Matrix3d K;
  K << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1;
  s << matrix_entry("camera_matrix", K);
  const bool rational = camera.model == DistortionModel::k8;
  s << "distortion_model: " << (rational ? "rational_polynomial" : "plumb_bob") << "\n";
  Eigen::MatrixXd D(1, rational ? 8 : 5);
  for (int i = 0; i < D.cols(); ++i) D(0, i) = camera.dist[static_cast<std::size_t>(i)];
  s << matrix_entry("distortion_coefficients", D);
  s << matrix_entry("rectification_matrix", R);
  s << matrix_entry("projection_matrix", P);
  if (with_ground && rig.ground) {
    const GroundPlane& g = *rig.ground;
    s << "# the floor in this (left) camera's frame, n.X + d = 0, n toward the camera, d = height "
         "(m)\n"
      << kGroundKey << ": "
      << plain_yaml::format_list({g.normal_left.x(), g.normal_left.y(), g.normal_left.z(), g.d_m})
      << "\n";
  }
  return s.str();
}

}  // namespace

bool looks_like_ros_camera_info(const std::string& text, const std::string& file) {
  return plain_yaml::has(plain_yaml::parse(text, file), "camera_matrix");
}

StereoRig parse_ros_camera_info_pair(const std::string& left_text, const std::string& left_file,
                                     const std::string& right_text, const std::string& right_file) {
  const CameraInfo left = parse_camera_info(left_text, left_file);
  const CameraInfo right = parse_camera_info(right_text, right_file);
  if (left.width != right.width || left.height != right.height)
    throw Error("the two cameras' image sizes differ (" + std::to_string(left.width) + "x" +
                    std::to_string(left.height) + " and " + std::to_string(right.width) + "x" +
                    std::to_string(right.height) + ")",
                right_file + ":image_width");
  if (right.ground)
    throw Error(std::string(kGroundKey) + " belongs in the left camera's file",
                right_file + ":" + kGroundKey);
  StereoRig rig;
  rig.left = to_camera(left, left_file);
  rig.right = to_camera(right, right_file);
  StereoRectification rectification{.R1 = left.R, .R2 = right.R, .P1 = left.P, .P2 = right.P};
  rig.T_right_left = T_right_left_from_rectification(rectification, left_file, right_file);
  rectification.Q = disparity_to_depth(rectification.P1, rectification.P2);
  rig.rectification = rectification;
  rig.ground = left.ground;
  validate_rig(rig, left_file + "," + right_file);
  return rig;
}

StereoRig read_ros_camera_info_pair(const std::filesystem::path& left,
                                    const std::filesystem::path& right) {
  return parse_ros_camera_info_pair(read_document_text(left), left.string(),
                                    read_document_text(right), right.string());
}

RosCameraInfoTexts ros_camera_info_texts(const StereoRig& rig, const std::string& where) {
  validate_rig(rig, where);
  const StereoRectification r =
      rig.rectification ? *rig.rectification : rectify_stereo_rig(rig, {}, where);
  return {camera_info_text(rig, rig.left, "left", r.R1, r.P1, true),
          camera_info_text(rig, rig.right, "right", r.R2, r.P2, false)};
}

}  // namespace stereoguide
