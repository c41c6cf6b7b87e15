// Rig files: DESIGN.md "Files", docs/rig-file.md. Every error names the file and the key
// ("rig.yaml:M1") so a user can find what to fix.
#include "stereoguide/camera/rig_file.hpp"

#include <Eigen/LU>
#include <cmath>
#include <opencv2/core/eigen.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "camera/file_storage_keys.hpp"
#include "stereoguide/core/document_reader.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/output_files.hpp"

namespace stereoguide {

namespace {

namespace fs = std::filesystem;

constexpr double kRotationTolerance = 1e-6;    // ‖RᵀR − I‖∞ and |det R − 1|
constexpr double kUnitNormalTolerance = 1e-6;  // | |n| − 1 |
constexpr double kMinBaseline_m = 1e-9;        // below this the baseline is zero

std::string at(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + ":" + key;
}

std::string shape_of(const cv::Mat& m) {
  return std::to_string(m.rows) + "x" + std::to_string(m.cols);
}

// One validated reader (core/document_reader.hpp): bounded size and nesting, 32-bit integer
// literals, no repeated key, before any value is read.
cv::FileStorage open_for_reading(const fs::path& path) { return open_file_storage(path); }

using detail::has_key;

// A matrix written by cv::FileStorage (!!opencv-matrix: rows, cols, dt, data) or a plain YAML
// sequence of numbers (read as 1×N), as CV_64F; its data must fit its dt exactly and be finite.
cv::Mat read_matrix(const cv::FileStorage& storage, const std::string& key,
                    const std::string& file) {
  const std::string where = at(file, key);
  const cv::FileNode node = storage[key];
  if (node.empty() || node.isNone()) throw Error("missing key " + key, where);
  try {
    return read_file_storage_matrix(node, where);
  } catch (const Error& e) {
    throw Error(key + ": " + e.problem(), e.where());
  }
}

int read_positive_int(const cv::FileStorage& storage, const std::string& key,
                      const std::string& file) {
  const std::string where = at(file, key);
  const cv::FileNode node = storage[key];
  if (node.empty() || node.isNone()) throw Error("missing key " + key, where);
  if (!node.isInt()) throw Error(key + " must be an integer (pixels)", where);
  const int value = static_cast<int>(node);
  if (value <= 0) throw Error(key + " must be positive, got " + std::to_string(value), where);
  if (value > 100000)
    throw Error(key + " must be at most 100000 (pixels), got " + std::to_string(value), where);
  return value;
}

void require_shape(const cv::Mat& m, int rows, int cols, const std::string& key,
                   const std::string& where) {
  if (m.rows != rows || m.cols != cols) {
    throw Error(key + " must be " + std::to_string(rows) + "x" + std::to_string(cols) + ", got " +
                    shape_of(m),
                where);
  }
}

cv::Mat require_vector(const cv::Mat& m, int n, const std::string& key, const std::string& where) {
  if (!((m.rows == 1 && m.cols == n) || (m.rows == n && m.cols == 1))) {
    throw Error(key + " must be 1x" + std::to_string(n) + " or " + std::to_string(n) + "x1, got " +
                    shape_of(m),
                where);
  }
  return m.reshape(1, n);  // n×1
}

// One camera from its K and D keys; K is checked on its own first so each error names its key.
BrownCamera read_camera(const cv::FileStorage& storage, const std::string& K_key,
                        const std::string& D_key, const std::string& file, cv::Size image_size) {
  const cv::Mat K = read_matrix(storage, K_key, file);
  require_shape(K, 3, 3, K_key, at(file, K_key));
  const cv::Mat D = read_matrix(storage, D_key, file);
  if (D.rows != 1 && D.cols != 1) {
    throw Error(D_key + " must be a 1xN vector (N = 4, 5 or 8), got " + shape_of(D),
                at(file, D_key));
  }
  // K alone first (focal length, skew), then with D, so each error names its own key.
  try {
    BrownCamera::from_opencv(K, cv::Mat(), image_size, at(file, K_key));
  } catch (const Error& e) {
    throw Error(K_key + ": " + e.problem(), e.where());
  }
  try {
    return BrownCamera::from_opencv(K, D, image_size, at(file, D_key));
  } catch (const Error& e) {
    throw Error(D_key + ": " + e.problem(), e.where());
  }
}

Eigen::Isometry3d read_extrinsics(const cv::FileStorage& storage, const std::string& file) {
  const cv::Mat R = read_matrix(storage, "R", file);
  require_shape(R, 3, 3, "R", at(file, "R"));
  const cv::Mat T = require_vector(read_matrix(storage, "T", file), 3, "T", at(file, "T"));
  Eigen::Matrix3d R_e;
  Eigen::Vector3d T_e;
  cv::cv2eigen(R, R_e);
  cv::cv2eigen(T, T_e);
  Eigen::Isometry3d T_right_left = Eigen::Isometry3d::Identity();
  T_right_left.linear() = R_e;
  T_right_left.translation() = T_e;
  return T_right_left;
}

// R1 R2 P1 P2 Q (OpenCV stereoRectify's names), all or none; each checked for shape and finite.
std::optional<StereoRectification> read_rectification(const cv::FileStorage& storage,
                                                      const std::string& file) {
  const char* keys[] = {"R1", "R2", "P1", "P2", "Q"};
  int present = 0;
  for (const char* key : keys) present += has_key(storage, key) ? 1 : 0;
  if (present == 0) return std::nullopt;
  for (const char* key : keys) {
    if (!has_key(storage, key))
      throw Error(std::string("missing key ") + key + " (a rectification is R1 R2 P1 P2 Q)",
                  at(file, key));
  }
  const auto matrix = [&](const std::string& key, int rows, int cols) {
    const cv::Mat m = read_matrix(storage, key, file);
    require_shape(m, rows, cols, key, at(file, key));
    Eigen::MatrixXd e;
    cv::cv2eigen(m, e);
    return e;
  };
  StereoRectification r;
  r.R1 = matrix("R1", 3, 3);
  r.R2 = matrix("R2", 3, 3);
  r.P1 = matrix("P1", 3, 4);
  r.P2 = matrix("P2", 3, 4);
  r.Q = matrix("Q", 4, 4);
  return r;
}

std::optional<GroundPlane> read_ground(const cv::FileStorage& storage, const std::string& file) {
  if (!has_key(storage, "ground_plane")) return std::nullopt;
  const cv::Mat g = require_vector(read_matrix(storage, "ground_plane", file), 4, "ground_plane",
                                   at(file, "ground_plane"));
  GroundPlane ground;
  ground.normal_left = Eigen::Vector3d(g.at<double>(0), g.at<double>(1), g.at<double>(2));
  ground.d_m = g.at<double>(3);
  return ground;
}

void write_rectification(cv::FileStorage& storage, const StereoRectification& r) {
  cv::Mat R1, R2, P1, P2, Q;
  cv::eigen2cv(r.R1, R1);
  cv::eigen2cv(r.R2, R2);
  cv::eigen2cv(r.P1, P1);
  cv::eigen2cv(r.P2, P2);
  cv::eigen2cv(r.Q, Q);
  storage << "R1" << R1 << "R2" << R2 << "P1" << P1 << "P2" << P2 << "Q" << Q;
}

void write_ground(cv::FileStorage& storage, const GroundPlane& g) {
  const cv::Mat m =
      (cv::Mat_<double>(1, 4) << g.normal_left.x(), g.normal_left.y(), g.normal_left.z(), g.d_m);
  storage << "ground_plane" << m;
}

cv::FileStorage memory_storage(const std::string& extension, const std::string& where) {
  const std::string ext =
      extension == ".json" || extension == ".xml" || extension == ".yml" ? extension : ".yaml";
  cv::FileStorage storage;
  try {
    storage.open(ext, cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    throw Error("cannot write rig file: " + e.err, where);
  }
  if (!storage.isOpened()) throw Error("cannot write rig file", where);
  return storage;
}

void check_rotation(const Eigen::Matrix3d& R, const std::string& where) {
  if (!R.allFinite()) throw Error("R has a non-finite value", where);
  const double orthonormality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orthonormality <= kRotationTolerance)) {
    std::ostringstream s;
    s << "R is not a rotation: |R^T R - I| = " << orthonormality << " > " << kRotationTolerance;
    throw Error(s.str(), where);
  }
  const double det = R.determinant();
  if (!(std::abs(det - 1) <= kRotationTolerance)) {
    std::ostringstream s;
    s << "R is not a rotation: det R = " << det << " (a reflection; must be +1)";
    throw Error(s.str(), where);
  }
}

void check_camera(const BrownCamera& c, const std::string& K_where, const std::string& D_where) {
  const std::string K_key = K_where.substr(K_where.rfind(':') + 1);
  const std::string D_key = D_where.substr(D_where.rfind(':') + 1);
  if (!std::isfinite(c.fx) || !std::isfinite(c.fy) || !std::isfinite(c.cx) ||
      !std::isfinite(c.cy)) {
    throw Error(K_key + " has a non-finite value", K_where);
  }
  if (!(c.fx > 0) || !(c.fy > 0)) throw Error(K_key + ": focal length must be positive", K_where);
  for (double k : c.dist)
    if (!std::isfinite(k)) throw Error(D_key + " has a non-finite value", D_where);
}

}  // namespace

void validate_rig(const StereoRig& rig, const std::string& where) {
  check_camera(rig.left, at(where, "M1"), at(where, "D1"));
  check_camera(rig.right, at(where, "M2"), at(where, "D2"));
  const bool size_known = rig.left.width > 0 && rig.left.height > 0;
  const bool size_unknown = rig.left.width == 0 && rig.left.height == 0;
  if (!size_known && !size_unknown) {
    throw Error("image size must be positive (or 0x0 when unknown), got " +
                    std::to_string(rig.left.width) + "x" + std::to_string(rig.left.height),
                at(where, "image_width"));
  }
  if (rig.right.width != rig.left.width || rig.right.height != rig.left.height) {
    throw Error("both cameras must have the same image size", at(where, "image_width"));
  }
  check_rotation(rig.T_right_left.linear(), at(where, "R"));
  const Eigen::Vector3d T = rig.T_right_left.translation();
  if (!T.allFinite()) throw Error("T has a non-finite value", at(where, "T"));
  if (!(T.norm() > kMinBaseline_m))
    throw Error("zero baseline: |T| must be positive (metres)", at(where, "T"));
  if (rig.ground) {
    const std::string g_where = at(where, "ground_plane");
    const GroundPlane& g = *rig.ground;
    if (!g.normal_left.allFinite() || !std::isfinite(g.d_m))
      throw Error("ground_plane has a non-finite value", g_where);
    const double norm = g.normal_left.norm();
    if (!(std::abs(norm - 1) <= kUnitNormalTolerance)) {
      std::ostringstream s;
      s << "ground_plane normal must be a unit vector, |n| = " << norm;
      throw Error(s.str(), g_where);
    }
    if (!(g.d_m > 0)) {
      throw Error(
          "ground_plane d must be positive: n points from the floor toward the camera, so d is the "
          "camera "
          "height (metres)",
          g_where);
    }
  }
}

StereoRig read_opencv_stereo_calib(const fs::path& intrinsics, const fs::path& extrinsics) {
  const std::string intr_file = intrinsics.string(), extr_file = extrinsics.string();
  cv::FileStorage intr = open_for_reading(intrinsics);
  cv::FileStorage extr = open_for_reading(extrinsics);
  // stereo_calib writes no image size; accept one if a user added it, else 0x0 = unknown.
  cv::Size image_size(0, 0);
  if (has_key(intr, "image_width") || has_key(intr, "image_height")) {
    image_size = {read_positive_int(intr, "image_width", intr_file),
                  read_positive_int(intr, "image_height", intr_file)};
  }
  StereoRig rig;
  rig.left = read_camera(intr, "M1", "D1", intr_file, image_size);
  rig.right = read_camera(intr, "M2", "D2", intr_file, image_size);
  rig.T_right_left = read_extrinsics(extr, extr_file);
  rig.rectification = read_rectification(extr, extr_file);
  rig.ground = read_ground(extr, extr_file);
  // Checks that span keys (R, T) report the extrinsics file; camera checks were done per key above.
  check_rotation(rig.T_right_left.linear(), at(extr_file, "R"));
  if (!(rig.T_right_left.translation().norm() > kMinBaseline_m)) {
    throw Error("zero baseline: |T| must be positive", at(extr_file, "T"));
  }
  validate_rig(rig, extr_file);
  return rig;
}

namespace {

using detail::sibling;

}  // namespace

StereoRig read_rig_file(const fs::path& path) {
  const std::string file = path.string();
  cv::FileStorage storage = open_for_reading(path);
  // FileStorage's operator[] throws cv::Exception when the top level is not a map (fuzzing found
  // a file whose text after a comment made it a scalar): refused here as the file's error.
  if (!storage.root().isMap())
    throw Error("the top level is not a map of keys (a rig file is `key: value` lines)", file);
  const bool has_size = has_key(storage, "image_width") || has_key(storage, "image_height");
  const bool has_R = has_key(storage, "R"), has_T = has_key(storage, "T"),
             has_M1 = has_key(storage, "M1");
  if (!has_size && !has_R && !has_T && has_M1) {  // OpenCV stereo_calib's intrinsics.yml
    const fs::path extrinsics = sibling(path, "intrinsics", "extrinsics");
    if (!fs::exists(extrinsics)) {
      throw Error(
          "OpenCV stereo_calib intrinsics file (M1 D1 M2 D2, no R/T): its extrinsics file " +
              extrinsics.string() + " was not found; pass it explicitly (--extrinsics FILE)",
          at(file, "R"));
    }
    return read_opencv_stereo_calib(path, extrinsics);
  }
  if (!has_size && !has_M1 && has_R) {  // OpenCV stereo_calib's extrinsics.yml
    const fs::path intrinsics = sibling(path, "extrinsics", "intrinsics");
    if (!fs::exists(intrinsics)) {
      throw Error("OpenCV stereo_calib extrinsics file (R T ..., no M1): its intrinsics file " +
                      intrinsics.string() + " was not found",
                  at(file, "M1"));
    }
    return read_opencv_stereo_calib(intrinsics, path);
  }

  const cv::Size image_size(read_positive_int(storage, "image_width", file),
                            read_positive_int(storage, "image_height", file));
  StereoRig rig;
  rig.left = read_camera(storage, "M1", "D1", file, image_size);
  rig.right = read_camera(storage, "M2", "D2", file, image_size);
  rig.T_right_left = read_extrinsics(storage, file);
  rig.ground = read_ground(storage, file);
  rig.rectification = read_rectification(storage, file);
  validate_rig(rig, file);
  return rig;
}

std::string rig_file_text(const StereoRig& rig, const std::string& extension,
                          const std::string& where) {
  validate_rig(rig, where);
  if (rig.left.width <= 0) {
    throw Error("a rig file needs the image size (image_width, image_height); the rig has none",
                where);
  }
  // FileStorage writes to memory; the bytes then go through the output layer (checked writes,
  // atomic replacement), never straight to a file whose release() nobody checks.
  cv::FileStorage storage = memory_storage(extension, where);
  if (storage.getFormat() == cv::FileStorage::FORMAT_YAML) {
    storage.writeComment(
        "stereoguide rig file (docs/rig-file.md). Left camera = reference; X_right = R X_left + "
        "T (metres);\n"
        "distortion in OpenCV order (k1 k2 p1 p2 k3 [k4 k5 k6]); ground_plane [nx ny nz d], n.X "
        "+ d = 0 in the\n"
        "left camera frame, n toward the camera, d = camera height (m).",
        false);
  }
  storage << "image_width" << rig.left.width << "image_height" << rig.left.height;
  storage << "M1" << rig.left.camera_matrix() << "D1" << rig.left.dist_coeffs();
  storage << "M2" << rig.right.camera_matrix() << "D2" << rig.right.dist_coeffs();
  cv::Mat R, T;
  const Eigen::Matrix3d R_e = rig.T_right_left.linear();
  const Eigen::Vector3d T_e = rig.T_right_left.translation();
  cv::eigen2cv(R_e, R);
  cv::eigen2cv(T_e, T);
  storage << "R" << R << "T" << T;
  if (rig.ground) write_ground(storage, *rig.ground);
  if (rig.rectification) write_rectification(storage, *rig.rectification);
  return storage.releaseAndGetString();
}

OpenCvStereoCalibTexts opencv_stereo_calib_texts(const StereoRig& rig,
                                                 const StereoRectification& rectification,
                                                 const std::string& where) {
  validate_rig(rig, where);
  OpenCvStereoCalibTexts out;
  {
    cv::FileStorage intrinsics = memory_storage(".yml", where);
    if (rig.left.width > 0)
      intrinsics << "image_width" << rig.left.width << "image_height" << rig.left.height;
    intrinsics << "M1" << rig.left.camera_matrix() << "D1" << rig.left.dist_coeffs();
    intrinsics << "M2" << rig.right.camera_matrix() << "D2" << rig.right.dist_coeffs();
    out.intrinsics = intrinsics.releaseAndGetString();
  }
  cv::FileStorage extrinsics = memory_storage(".yml", where);
  cv::Mat R, T;
  const Eigen::Matrix3d R_e = rig.T_right_left.linear();
  const Eigen::Vector3d T_e = rig.T_right_left.translation();
  cv::eigen2cv(R_e, R);
  cv::eigen2cv(T_e, T);
  extrinsics << "R" << R << "T" << T;
  write_rectification(extrinsics, rectification);
  if (rig.ground) {
    extrinsics.writeComment(
        "ground_plane (stereoguide): the floor in the left camera frame, n.X + d = 0, n toward "
        "the camera, d = camera height (m)",
        false);
    write_ground(extrinsics, *rig.ground);
  }
  out.extrinsics = extrinsics.releaseAndGetString();
  return out;
}

void write_rig_file(const fs::path& path, const StereoRig& rig) {
  write_file(path, rig_file_text(rig, path.extension().string(), path.string()));
}

}  // namespace stereoguide
