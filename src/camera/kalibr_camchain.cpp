// Kalibr camchain (kalibr_camchain.hpp): read with yaml-cpp after the bounds check.
#include "stereoguide/camera/kalibr_camchain.hpp"

#include <sstream>

#include "plain_yaml.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/core/document_reader.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide {

namespace {

constexpr const char* kGroundKey = "stereoguide_ground_plane";

BrownCamera read_kalibr_camera(const YAML::Node& root, const std::string& name,
                               const std::string& file) {
  const YAML::Node cam = plain_yaml::require(root, name, file, name);
  const auto at = [&](const std::string& key) { return file + ":" + name + "." + key; };
  const auto need = [&](const std::string& key) {
    return plain_yaml::require(cam, key, file, name + "." + key);
  };
  const std::string camera_model = plain_yaml::text(need("camera_model"), at("camera_model"));
  if (camera_model != "pinhole") {
    throw Error("camera_model " + camera_model +
                    " cannot be represented: stereoguide's cameras are pinhole + radtan "
                    "(Brown-Conrady); omni, ds and eucm are other projections",
                at("camera_model"));
  }
  const std::string distortion_model =
      plain_yaml::text(need("distortion_model"), at("distortion_model"));
  std::vector<double> coeffs;
  if (distortion_model == "radtan") {
    coeffs = plain_yaml::numbers(need("distortion_coeffs"), at("distortion_coeffs"), 4);
  } else if (distortion_model == "none") {
    coeffs = {0, 0, 0, 0};
  } else if (distortion_model == "equidistant" || distortion_model == "fov") {
    throw Error("distortion_model " + distortion_model +
                    " cannot be represented: stereoguide's cameras use radtan (Brown-Conrady)",
                at("distortion_model"));
  } else {
    throw Error("unknown distortion_model '" + distortion_model + "': supported is radtan",
                at("distortion_model"));
  }
  const std::vector<double> k = plain_yaml::numbers(need("intrinsics"), at("intrinsics"), 4);
  const YAML::Node res = need("resolution");
  if (!res.IsSequence() || res.size() != 2)
    throw Error("must be [width, height]", at("resolution"));
  const int width = plain_yaml::positive_int(res[0], at("resolution") + "[0]");
  const int height = plain_yaml::positive_int(res[1], at("resolution") + "[1]");
  const cv::Mat K = (cv::Mat_<double>(3, 3) << k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 4) << coeffs[0], coeffs[1], coeffs[2], coeffs[3]);
  try {
    return BrownCamera::from_opencv(K, D, {width, height}, at("intrinsics"));
  } catch (const Error& e) {
    throw Error("intrinsics: " + e.problem(), e.where());
  }
}

std::string camera_text(const BrownCamera& c, const std::string& name, const std::string& where,
                        const std::string& D_key) {
  for (int i = 4; i < 8; ++i) {
    if (c.dist[static_cast<std::size_t>(i)] != 0)
      throw Error("Kalibr's radtan has k1 k2 p1 p2 only; this camera has a non-zero k" +
                      std::to_string(i - 1),
                  where + ":" + D_key);
  }
  std::ostringstream s;
  s << "  camera_model: pinhole\n  intrinsics: "
    << plain_yaml::format_list({c.fx, c.fy, c.cx, c.cy})
    << "\n  distortion_model: radtan\n  distortion_coeffs: "
    << plain_yaml::format_list({c.dist[0], c.dist[1], c.dist[2], c.dist[3]}) << "\n  resolution: ["
    << c.width << ", " << c.height << "]\n  rostopic: /" << name << "/image_raw\n";
  return s.str();
}

}  // namespace

bool looks_like_kalibr_camchain(const std::string& text, const std::string& file) {
  return plain_yaml::has(plain_yaml::parse(text, file), "cam0");
}

StereoRig parse_kalibr_camchain(const std::string& text, const std::string& file) {
  const YAML::Node root = plain_yaml::parse(text, file);
  StereoRig rig;
  rig.left = read_kalibr_camera(root, "cam0", file);
  rig.right = read_kalibr_camera(root, "cam1", file);
  const Eigen::MatrixXd T = plain_yaml::nested_rows(
      plain_yaml::require(root["cam1"], "T_cn_cnm1", file, "cam1.T_cn_cnm1"),
      file + ":cam1.T_cn_cnm1", 4, 4);
  if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    throw Error("the last row must be [0, 0, 0, 1]", file + ":cam1.T_cn_cnm1");
  rig.T_right_left.linear() = T.topLeftCorner<3, 3>();
  rig.T_right_left.translation() = T.topRightCorner<3, 1>();
  if (plain_yaml::has(root["cam0"], kGroundKey)) {
    const std::vector<double> g =
        plain_yaml::numbers(root["cam0"][kGroundKey], file + ":cam0." + kGroundKey, 4);
    rig.ground = GroundPlane{.normal_left = {g[0], g[1], g[2]}, .d_m = g[3]};
  }
  if (rig.left.width != rig.right.width || rig.left.height != rig.right.height)
    throw Error("cam0 and cam1 have different resolutions", file + ":cam1.resolution");
  validate_rig(rig, file);
  return rig;
}

StereoRig read_kalibr_camchain(const std::filesystem::path& path) {
  return parse_kalibr_camchain(read_document_text(path), path.string());
}

std::string kalibr_camchain_text(const StereoRig& rig, const std::string& where) {
  validate_rig(rig, where);
  if (rig.left.width <= 0)
    throw Error("a Kalibr camchain needs the image size (resolution); the rig has none", where);
  std::ostringstream s;
  s << "# Kalibr camchain written by stereoguide: cam0 = left (reference), T_cn_cnm1 maps cam0\n"
       "# coordinates into cam1 (the rig's R, T in metres)\n";
  s << "cam0:\n" << camera_text(rig.left, "cam0", where, "D1") << "  cam_overlaps: [1]\n";
  if (rig.ground) {
    const GroundPlane& g = *rig.ground;
    s << "  # the floor in cam0's frame: n.X + d = 0, n toward the camera, d = height (m)\n  "
      << kGroundKey << ": "
      << plain_yaml::format_list({g.normal_left.x(), g.normal_left.y(), g.normal_left.z(), g.d_m})
      << "\n";
  }
  s << "cam1:\n  T_cn_cnm1:\n";
  const Eigen::Matrix3d R = rig.T_right_left.linear();
  const Eigen::Vector3d t = rig.T_right_left.translation();
  for (int i = 0; i < 3; ++i)
    s << "  - " << plain_yaml::format_list({R(i, 0), R(i, 1), R(i, 2), t(i)}) << "\n";
  s << "  - [0.0, 0.0, 0.0, 1.0]\n";
  s << camera_text(rig.right, "cam1", where, "D2") << "  cam_overlaps: [0]\n";
  return s.str();
}

}  // namespace stereoguide
