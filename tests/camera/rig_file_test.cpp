// Rig files (DESIGN.md "Files", docs/rig-file.md): each malformed case is refused with an error
// naming the file and the key; write → read round trip; OpenCV stereo_calib's files as written by
// OpenCV's own code.
#include "stereoguide/camera/rig_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/calib3d.hpp>
#include <string>
#include <vector>

#include "stereoguide/core/error.hpp"
#include "support/test_support.hpp"

namespace stereoguide {
namespace {

using testing::ScratchDir;
namespace fs = std::filesystem;

const std::string kAbsent = "<absent>";

std::string opencv_matrix(int rows, int cols, const std::string& data) {
  return "!!opencv-matrix\n   rows: " + std::to_string(rows) +
         "\n   cols: " + std::to_string(cols) + "\n   dt: d\n   data: [ " + data + " ]";
}

// A valid rig file as text; `overrides` replaces a key's YAML value, kAbsent removes the key.
std::string rig_yaml(const std::map<std::string, std::string>& overrides = {}) {
  const std::vector<std::pair<std::string, std::string>> keys = {
      {"image_width", "640"},
      {"image_height", "480"},
      {"M1", opencv_matrix(3, 3, "600., 0., 320., 0., 601., 240., 0., 0., 1.")},
      {"D1", opencv_matrix(1, 5, "-0.3, 0.1, 0.001, -0.002, 0.01")},
      {"M2", opencv_matrix(3, 3, "605., 0., 318., 0., 606., 242., 0., 0., 1.")},
      {"D2", opencv_matrix(1, 5, "-0.29, 0.09, 0.0, 0.001, 0.0")},
      // 2° about y (vergence), 12 cm baseline.
      {"R", opencv_matrix(3, 3,
                          "0.99939082701909576, 0., -0.034899496702500969, 0., 1., 0., "
                          "0.034899496702500969, 0., 0.99939082701909576")},
      {"T", opencv_matrix(3, 1, "-0.12, 0.001, 0.002")},
      // camera 1.2 m above the floor, pitched 20° down: n = (0, −cos 20°, −sin 20°)
      {"ground_plane", opencv_matrix(1, 4, "0., -0.93969262078590843, -0.34202014332566871, 1.2")},
  };
  std::string text = "%YAML:1.0\n---\n";
  for (const auto& [key, value] : keys) {
    const auto it = overrides.find(key);
    const std::string v = it == overrides.end() ? value : it->second;
    if (v != kAbsent) text += key + ": " + v + "\n";
  }
  for (const auto& [key, value] : overrides) {  // keys not in the template
    bool known = false;
    for (const auto& k : keys) known |= k.first == key;
    if (!known && value != kAbsent) text += key + ": " + value + "\n";
  }
  return text;
}

fs::path write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// Reads `path`, expects an Error whose where() is "<path>:<key>" and whose message names both.
void expect_rejected(const fs::path& path, const std::string& key, const std::string& case_name) {
  try {
    read_rig_file(path);
    ADD_FAILURE() << case_name << ": accepted a malformed rig";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), path.string() + ":" + key) << case_name << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string() + ":" + key), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find(key), std::string::npos)
        << case_name << ": the message itself should name the key: " << e.problem();
  }
}

TEST(RigFile, TheValidTemplateReads) {
  ScratchDir dir;
  const StereoRig rig = read_rig_file(write_text(dir / "rig.yaml", rig_yaml()));
  EXPECT_EQ(rig.image_size(), cv::Size(640, 480));
  EXPECT_EQ(rig.left.fx, 600);
  EXPECT_EQ(rig.left.fy, 601);
  EXPECT_EQ(rig.right.cx, 318);
  EXPECT_EQ(rig.left.model, DistortionModel::k5);
  EXPECT_EQ(rig.left.dist[0], -0.3);
  EXPECT_NEAR(rig.baseline_m(), std::sqrt(0.12 * 0.12 + 0.001 * 0.001 + 0.002 * 0.002), 1e-15);
  EXPECT_NEAR(rig.optical_axes_angle_rad(), 2.0 * M_PI / 180, 1e-12);
  ASSERT_TRUE(rig.ground.has_value());
  EXPECT_EQ(rig.ground->camera_height_m(), 1.2);
  EXPECT_NEAR(rig.ground->pitch_down_rad(), 20.0 * M_PI / 180, 1e-12);
  EXPECT_NEAR(rig.ground->roll_rad(), 0, 1e-12);
}

TEST(RigFile, GroundPlaneIsOptionalAndMayBeAPlainSequence) {
  ScratchDir dir;
  EXPECT_FALSE(read_rig_file(write_text(dir / "a.yaml", rig_yaml({{"ground_plane", kAbsent}})))
                   .ground.has_value());
  const StereoRig rig =
      read_rig_file(write_text(dir / "b.yaml", rig_yaml({{"ground_plane", "[ 0, -1, 0, 0.8 ]"}})));
  ASSERT_TRUE(rig.ground.has_value());
  EXPECT_EQ(rig.ground->d_m, 0.8);
  EXPECT_EQ(rig.ground->pitch_down_rad(), 0);
}

TEST(RigFile, EachMissingKeyIsNamed) {
  ScratchDir dir;
  for (const char* key : {"image_width", "image_height", "M1", "D1", "M2", "D2", "R", "T"}) {
    expect_rejected(
        write_text(dir / (std::string("missing_") + key + ".yaml"), rig_yaml({{key, kAbsent}})),
        key, std::string("missing ") + key);
  }
}

TEST(RigFile, WrongMatrixShapesAreNamed) {
  ScratchDir dir;
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"M1", opencv_matrix(2, 3, "600., 0., 320., 0., 600., 240."), "M1 2x3"},
      {"M2", opencv_matrix(1, 9, "605., 0., 318., 0., 606., 242., 0., 0., 1."), "M2 1x9"},
      {"D1", opencv_matrix(1, 6, "0, 0, 0, 0, 0, 0"), "D1 six coefficients"},
      {"D2", opencv_matrix(2, 4, "0, 0, 0, 0, 0, 0, 0, 0"), "D2 2x4"},
      {"R", opencv_matrix(3, 2, "1, 0, 0, 1, 0, 0"), "R 3x2"},
      {"T", opencv_matrix(1, 2, "-0.12, 0"), "T 1x2"},
      {"ground_plane", opencv_matrix(1, 3, "0, -1, 0"), "ground 1x3"},
      {"M1", "600", "M1 a scalar"},
      {"T", "[ -0.12, 0, zero ]", "T with a word"},
  };
  for (const auto& [key, value, name] : cases) {
    expect_rejected(write_text(dir / ("shape_" + key + ".yaml"), rig_yaml({{key, value}})), key,
                    name);
  }
}

TEST(RigFile, NonFiniteValuesAreNamed) {
  ScratchDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"M1", opencv_matrix(3, 3, "600., 0., .Nan, 0., 601., 240., 0., 0., 1.")},
      {"D2", opencv_matrix(1, 5, "-0.29, .Inf, 0.0, 0.001, 0.0")},
      {"R", opencv_matrix(3, 3, "1, 0, 0, 0, 1, 0, 0, 0, .Nan")},
      {"T", opencv_matrix(3, 1, "-.Inf, 0, 0")},
      {"ground_plane", opencv_matrix(1, 4, "0, -1, 0, .Nan")},
  };
  for (const auto& [key, value] : cases) {
    expect_rejected(write_text(dir / ("nonfinite_" + key + ".yaml"), rig_yaml({{key, value}})), key,
                    "non-finite " + key);
  }
}

TEST(RigFile, RotationMustBeOrthonormalWithDeterminantPlusOne) {
  ScratchDir dir;
  // Scaled, sheared by 1e-5, and a reflection (det −1, orthonormal).
  for (const auto& [name, data] : std::vector<std::pair<std::string, std::string>>{
           {"scaled", "1.01, 0, 0, 0, 1.01, 0, 0, 0, 1.01"},
           {"sheared", "1, 1e-5, 0, 0, 1, 0, 0, 0, 1"},
           {"reflection", "1, 0, 0, 0, 1, 0, 0, 0, -1"}}) {
    expect_rejected(
        write_text(dir / ("R_" + name + ".yaml"), rig_yaml({{"R", opencv_matrix(3, 3, data)}})),
        "R", "R " + name);
  }
  // Within the 1e-6 tolerance (a rotation printed with 9 digits) it is accepted as it is.
  EXPECT_NO_THROW(read_rig_file(
      write_text(dir / "R_ok.yaml",
                 rig_yaml({{"R", opencv_matrix(3, 3, "1, 2e-8, 0, -2e-8, 1, 0, 0, 0, 1")}}))));
}

TEST(RigFile, ZeroBaselineIsRefused) {
  ScratchDir dir;
  expect_rejected(write_text(dir / "t0.yaml", rig_yaml({{"T", opencv_matrix(3, 1, "0, 0, 0")}})),
                  "T", "zero baseline");
}

TEST(RigFile, NonPositiveFocalLengthIsRefused) {
  ScratchDir dir;
  expect_rejected(
      write_text(
          dir / "f1.yaml",
          rig_yaml({{"M1", opencv_matrix(3, 3, "0., 0., 320., 0., 601., 240., 0., 0., 1.")}})),
      "M1", "fx = 0");
  expect_rejected(
      write_text(
          dir / "f2.yaml",
          rig_yaml({{"M2", opencv_matrix(3, 3, "605., 0., 318., 0., -606., 242., 0., 0., 1.")}})),
      "M2", "fy < 0");
}

TEST(RigFile, GroundNormalMustBeUnitAndPointTowardTheCamera) {
  ScratchDir dir;
  expect_rejected(
      write_text(dir / "g1.yaml",
                 rig_yaml({{"ground_plane", opencv_matrix(1, 4, "0, -0.9, -0.3, 1.2")}})),
      "ground_plane", "|n| = 0.95");
  expect_rejected(write_text(dir / "g2.yaml",
                             rig_yaml({{"ground_plane", opencv_matrix(1, 4, "0, 1, 0, -1.2")}})),
                  "ground_plane", "d < 0");
  // Unit within 1e-6 passes.
  EXPECT_NO_THROW(read_rig_file(
      write_text(dir / "g3.yaml",
                 rig_yaml({{"ground_plane", opencv_matrix(1, 4, "0, -1.0000004, 0, 1.2")}}))));
}

TEST(RigFile, ImageSizeMustBeAPositiveInteger) {
  ScratchDir dir;
  expect_rejected(write_text(dir / "w1.yaml", rig_yaml({{"image_width", "-640"}})), "image_width",
                  "negative");
  expect_rejected(write_text(dir / "w2.yaml", rig_yaml({{"image_height", "\"tall\""}})),
                  "image_height", "string");
  expect_rejected(write_text(dir / "w3.yaml", rig_yaml({{"image_width", "640.5"}})), "image_width",
                  "fraction");
}

TEST(RigFile, MissingAndUnparsableFilesNameTheFile) {
  ScratchDir dir;
  const fs::path missing = dir / "nope.yaml";
  try {
    read_rig_file(missing);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), missing.string());
    EXPECT_NE(e.problem().find("not found"), std::string::npos) << e.what();
  }
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"unclosed.yaml", "%YAML:1.0\n---\nM1: [ 1, 2, 3\nD1: { a: \n"},
           {"tabs.yaml", "%YAML:1.0\n---\nM1:\t!!opencv-matrix\n\trows: 3\n  : :\n"},
           {"binary.yaml", std::string("\x89PNG\r\n\x1a\n\0\0\0", 11)}}) {
    const fs::path p = write_text(dir / name, text);
    try {
      read_rig_file(p);
      ADD_FAILURE() << name << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.where().rfind(p.string(), 0), 0u) << name << ": " << e.what();
    }
  }
}

StereoRig example_rig(DistortionModel model) {
  StereoRig rig;
  rig.left.fx = 612.25;
  rig.left.fy = 611.5;
  rig.left.cx = 319.75;
  rig.left.cy = 241.125;
  rig.left.model = model;
  rig.left.dist = {-0.28, 0.09, 1e-3, -2e-3, 0.02, 0.1, -0.01, 0.003};
  if (model != DistortionModel::k8) rig.left.dist[5] = rig.left.dist[6] = rig.left.dist[7] = 0;
  if (model == DistortionModel::k4) rig.left.dist[4] = 0;
  rig.left.width = 752;
  rig.left.height = 480;
  rig.right = rig.left;
  rig.right.fx = 615.0 + 1.0 / 3.0;  // not representable in a short decimal: exercises precision
  rig.T_right_left.linear() =
      Eigen::AngleAxisd(0.0317, Eigen::Vector3d(0.1, 1, -0.05).normalized()).toRotationMatrix();
  rig.T_right_left.translation() << -0.1203, 0.0011, -0.0007;
  rig.ground = GroundPlane::from_height_pitch_roll(1.37, 0.41, -0.02);
  return rig;
}

TEST(RigFile, WriteThenReadRoundTripsExactly) {
  ScratchDir dir;
  for (DistortionModel model : {DistortionModel::k4, DistortionModel::k5, DistortionModel::k8}) {
    const StereoRig rig = example_rig(model);
    const fs::path path = dir / "rig.yaml";
    write_rig_file(path, rig);
    const StereoRig back = read_rig_file(path);
    EXPECT_EQ(back.left.model, model);
    EXPECT_EQ(back.image_size(), rig.image_size());
    EXPECT_EQ(back.right.width, rig.right.width);
    for (const auto& [a, b] :
         {std::pair{&rig.left, &back.left}, std::pair{&rig.right, &back.right}}) {
      EXPECT_EQ(a->fx, b->fx);
      EXPECT_EQ(a->fy, b->fy);
      EXPECT_EQ(a->cx, b->cx);
      EXPECT_EQ(a->cy, b->cy);
      EXPECT_EQ(a->dist, b->dist);
    }
    EXPECT_EQ(back.T_right_left.matrix(), rig.T_right_left.matrix());
    ASSERT_TRUE(back.ground.has_value());
    EXPECT_EQ(back.ground->normal_left, rig.ground->normal_left);
    EXPECT_EQ(back.ground->d_m, rig.ground->d_m);
  }
  // Only the rig file appears: no temporary left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(RigFile, WritingAnInvalidRigThrowsAndLeavesNoFile) {
  ScratchDir dir;
  StereoRig rig = example_rig(DistortionModel::k5);
  rig.T_right_left.translation().setZero();
  EXPECT_THROW(write_rig_file(dir / "bad.yaml", rig), Error);
  EXPECT_FALSE(fs::exists(dir / "bad.yaml"));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(RigFile, ValidateRigNamesKeysForRigsBuiltInCode) {
  StereoRig rig = example_rig(DistortionModel::k5);
  EXPECT_NO_THROW(validate_rig(rig, "mine"));
  rig.right.fy = -1;
  try {
    validate_rig(rig, "mine");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "mine:M2");
  }
}

// The way OpenCV's samples/cpp/stereo_calib.cpp makes and writes its files: stereoCalibrate with
// the sample's flags (CALIB_RATIONAL_MODEL → 14 distortion coefficients), stereoRectify, and
// cv::FileStorage "intrinsics.yml" (M1 D1 M2 D2) + "extrinsics.yml" (R T R1 R2 P1 P2 Q). The
// views are synthesised from a known rig so the test needs no images and knows the truth.
struct StereoCalibOutput {
  cv::Mat M1, D1, M2, D2, R, T;
};

StereoCalibOutput run_stereo_calib_like_the_sample(const fs::path& dir) {
  const cv::Size board(9, 6), image_size(640, 480);
  const double square = 0.025;
  std::vector<cv::Point3f> corners;
  for (int j = 0; j < board.height; ++j)
    for (int k = 0; k < board.width; ++k) corners.emplace_back(k * square, j * square, 0);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 520, 0, 321, 0, 520, 238, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << -0.25, 0.08, 0, 0, 0);
  const cv::Vec3d rvec_rl(0.002, -0.03, 0.001), tvec_rl(-0.1, 0.0005, 0.001);
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> left_points, right_points;
  for (int view = 0; view < 10; ++view) {
    const cv::Vec3d rvec(0.3 * std::sin(view), 0.35 * std::cos(1.3 * view), 0.1 * view - 0.5);
    const cv::Vec3d tvec(-0.1 + 0.01 * view, -0.06, 0.45 + 0.02 * view);
    cv::Mat R_board_left, R_rl;
    cv::Rodrigues(rvec, R_board_left);
    cv::Rodrigues(rvec_rl, R_rl);
    const cv::Mat R_right = R_rl * R_board_left;
    const cv::Mat t_right = R_rl * cv::Mat(tvec) + cv::Mat(tvec_rl);
    cv::Vec3d rvec_right;
    cv::Rodrigues(R_right, rvec_right);
    std::vector<cv::Point2f> l, r;
    cv::projectPoints(corners, rvec, tvec, K, D, l);
    cv::projectPoints(corners, rvec_right, cv::Vec3d(t_right), K, D, r);
    object_points.push_back(corners);
    left_points.push_back(l);
    right_points.push_back(r);
  }
  cv::Mat cameraMatrix[2], distCoeffs[2];
  cameraMatrix[0] = cv::initCameraMatrix2D(object_points, left_points, image_size, 0);
  cameraMatrix[1] = cv::initCameraMatrix2D(object_points, right_points, image_size, 0);
  cv::Mat R, T, E, F;
  cv::stereoCalibrate(object_points, left_points, right_points, cameraMatrix[0], distCoeffs[0],
                      cameraMatrix[1], distCoeffs[1], image_size, R, T, E, F,
                      cv::CALIB_FIX_ASPECT_RATIO + cv::CALIB_ZERO_TANGENT_DIST +
                          cv::CALIB_USE_INTRINSIC_GUESS + cv::CALIB_SAME_FOCAL_LENGTH +
                          cv::CALIB_RATIONAL_MODEL + cv::CALIB_FIX_K3 + cv::CALIB_FIX_K4 +
                          cv::CALIB_FIX_K5,
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-5));
  cv::FileStorage fs((dir / "intrinsics.yml").string(), cv::FileStorage::WRITE);
  fs << "M1" << cameraMatrix[0] << "D1" << distCoeffs[0] << "M2" << cameraMatrix[1] << "D2"
     << distCoeffs[1];
  fs.release();
  cv::Mat R1, R2, P1, P2, Q;
  cv::Rect validRoi[2];
  cv::stereoRectify(cameraMatrix[0], distCoeffs[0], cameraMatrix[1], distCoeffs[1], image_size, R,
                    T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 1, image_size, &validRoi[0],
                    &validRoi[1]);
  fs.open((dir / "extrinsics.yml").string(), cv::FileStorage::WRITE);
  fs << "R" << R << "T" << T << "R1" << R1 << "R2" << R2 << "P1" << P1 << "P2" << P2 << "Q" << Q;
  fs.release();
  return {cameraMatrix[0], distCoeffs[0], cameraMatrix[1], distCoeffs[1], R, T};
}

void expect_matches_stereo_calib(const StereoRig& rig, const StereoCalibOutput& truth) {
  EXPECT_EQ(cv::norm(rig.left.camera_matrix(), truth.M1, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(rig.right.camera_matrix(), truth.M2, cv::NORM_INF), 0);
  EXPECT_EQ(rig.left.model, DistortionModel::k8);  // the zero thin-prism/tilt tail is dropped
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(rig.left.dist[static_cast<size_t>(i)], truth.D1.at<double>(i));
    EXPECT_EQ(rig.right.dist[static_cast<size_t>(i)], truth.D2.at<double>(i));
  }
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(rig.T_right_left.translation()[r], truth.T.at<double>(r));
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(rig.T_right_left.linear()(r, c), truth.R.at<double>(r, c));
  }
  EXPECT_EQ(rig.image_size(), cv::Size(0, 0)) << "stereo_calib writes no image size";
  EXPECT_FALSE(rig.ground.has_value());
}

TEST(RigFile, ReadsOpenCvStereoCalibFilesAsTheSampleWritesThem) {
  ScratchDir dir;
  const StereoCalibOutput truth = run_stereo_calib_like_the_sample(dir.path());
  ASSERT_EQ(truth.D1.total(), 14u) << "OpenCV changed stereoCalibrate's rational output size";
  // The calibration itself recovered the synthetic rig (so the files carry a real calibration).
  EXPECT_NEAR(cv::norm(truth.T), 0.1, 1e-3);
  expect_matches_stereo_calib(
      read_opencv_stereo_calib(dir / "intrinsics.yml", dir / "extrinsics.yml"), truth);
  expect_matches_stereo_calib(read_rig_file(dir / "intrinsics.yml"), truth);  // finds its sibling
  expect_matches_stereo_calib(read_rig_file(dir / "extrinsics.yml"), truth);
}

TEST(RigFile, StereoCalibIntrinsicsWithoutExtrinsicsSaysWhatIsMissing) {
  ScratchDir dir;
  run_stereo_calib_like_the_sample(dir.path());
  fs::remove(dir / "extrinsics.yml");
  try {
    read_rig_file(dir / "intrinsics.yml");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), (dir / "intrinsics.yml").string() + ":R");
    EXPECT_NE(e.problem().find("extrinsics"), std::string::npos) << e.what();
  }
}

TEST(RigFile, YamlWithoutTheDirectiveSaysWhatIsMissing) {
  // OpenCV 4's FileStorage refuses YAML without "%YAML:1.0"; the error should say so.
  ScratchDir dir;
  const std::string text = rig_yaml();
  const fs::path p = write_text(dir / "no_directive.yaml", text.substr(text.find('\n') + 1));
  try {
    read_rig_file(p);
    ADD_FAILURE() << "parsed without %YAML:1.0 — if OpenCV now accepts it, drop the hint";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), p.string());
    EXPECT_NE(e.problem().find("%YAML:1.0"), std::string::npos) << e.what();
  }
}

TEST(RigFile, StereoCalibErrorsNameTheirOwnFile) {
  ScratchDir dir;
  run_stereo_calib_like_the_sample(dir.path());
  write_text(dir / "extrinsics.yml",
             "%YAML:1.0\n---\nR: " + opencv_matrix(3, 3, "1, 0, 0, 0, 1, 0, 0, 0, -1") +
                 "\nT: " + opencv_matrix(3, 1, "-0.1, 0, 0") + "\n");
  try {
    read_opencv_stereo_calib(dir / "intrinsics.yml", dir / "extrinsics.yml");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), (dir / "extrinsics.yml").string() + ":R");
  }
}

TEST(GroundPlane, PitchAndRollInvertTheirConstruction) {
  for (double pitch : {-0.3, 0.0, 0.2, 0.7, 1.4})
    for (double roll : {-0.5, 0.0, 0.1, 1.0}) {
      const GroundPlane g = GroundPlane::from_height_pitch_roll(1.1, pitch, roll);
      EXPECT_NEAR(g.normal_left.norm(), 1, 1e-15);
      EXPECT_NEAR(g.pitch_down_rad(), pitch, 1e-12);
      EXPECT_NEAR(g.roll_rad(), roll, 1e-12);
      EXPECT_EQ(g.camera_height_m(), 1.1);
    }
}

TEST(GroundPlane, PitchAndRollMeanWhatTheDocsSay) {
  // Built independently: a camera 1 m above the floor, looking down by 30°. The floor point
  // straight ahead on the optical axis is at distance h / sin(30°) along z.
  const GroundPlane g = GroundPlane::from_height_pitch_roll(1.0, 30.0 * M_PI / 180);
  EXPECT_NEAR(g.signed_distance_m({0, 0, 2.0}), 0, 1e-12);
  EXPECT_NEAR(g.signed_distance_m({0, 0, 0}), 1.0, 1e-15);  // the camera is 1 m above
  // Positive roll turns the camera's x axis toward its y axis, i.e. down toward the floor: a point
  // 1 m along the camera's +x is nearer the floor than one 1 m along −x.
  const GroundPlane rolled = GroundPlane::from_height_pitch_roll(1.0, 0.0, 10.0 * M_PI / 180);
  EXPECT_LT(rolled.signed_distance_m({1, 0, 0}), rolled.signed_distance_m({-1, 0, 0}));
}

}  // namespace
}  // namespace stereoguide
