// `--rig` in every form (rig_formats.hpp): the fixtures in tests/data/rig-formats are written the
// way each tool writes them (see its README); each import must give the rig they were made from,
// project a known point to the same pixels, survive format -> rig -> format to 1e-12, and refuse
// what it cannot represent by name.
#include "stereoguide/camera/rig_formats.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "stereoguide/camera/kalibr_camchain.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/camera/ros_camera_info.hpp"
#include "stereoguide/camera/stereo_rectification.hpp"
#include "stereoguide/core/error.hpp"
#include "support/test_support.hpp"

namespace stereoguide {
namespace {

using testing::data_path;
using testing::ScratchDir;
namespace fs = std::filesystem;

// The rig the fixtures were made from (tests/data/rig-formats/README.md).
StereoRig truth_rig() {
  StereoRig rig;
  rig.left = BrownCamera::from_opencv(
      (cv::Mat_<double>(3, 3) << 600.5, 0, 319.7, 0, 601.2, 240.3, 0, 0, 1),
      (cv::Mat_<double>(1, 5) << -0.28, 0.09, 0.0012, -0.0008, -0.012), {640, 480}, "truth");
  rig.right = BrownCamera::from_opencv(
      (cv::Mat_<double>(3, 3) << 598.9, 0, 322.1, 0, 599.4, 238.6, 0, 0, 1),
      (cv::Mat_<double>(1, 5) << -0.27, 0.085, -0.0005, 0.0011, -0.01), {640, 480}, "truth");
  Eigen::Matrix3d R;
  R << 0.9997783834816436, -0.0015418835827859581, -0.02099539277671969, 0.0014578867974867485,
      0.999990875349216, -0.00401544323760721, 0.021001392547098208, 0.003983944443120007,
      0.9997715087447515;
  rig.T_right_left.linear() = R;
  rig.T_right_left.translation() = Eigen::Vector3d(-0.1198, 0.0012, -0.0009);
  return rig;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path put(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// Pixels of p_left in both cameras of `rig`.
std::pair<Eigen::Vector2d, Eigen::Vector2d> pixels(const StereoRig& rig,
                                                   const Eigen::Vector3d& p_left) {
  return {rig.left.project(p_left), rig.right.project(rig.T_right_left * p_left)};
}

void expect_rigs_equal(const StereoRig& a, const StereoRig& b, double tol) {
  for (auto [ca, cb] : {std::pair{&a.left, &b.left}, std::pair{&a.right, &b.right}}) {
    EXPECT_NEAR(ca->fx, cb->fx, tol);
    EXPECT_NEAR(ca->fy, cb->fy, tol);
    EXPECT_NEAR(ca->cx, cb->cx, tol);
    EXPECT_NEAR(ca->cy, cb->cy, tol);
    for (std::size_t i = 0; i < 8; ++i) EXPECT_NEAR(ca->dist[i], cb->dist[i], tol) << i;
    EXPECT_EQ(ca->width, cb->width);
    EXPECT_EQ(ca->height, cb->height);
  }
  EXPECT_LE((a.T_right_left.matrix() - b.T_right_left.matrix()).cwiseAbs().maxCoeff(), tol);
  ASSERT_EQ(a.ground.has_value(), b.ground.has_value());
  if (a.ground) {
    EXPECT_LE((a.ground->normal_left - b.ground->normal_left).cwiseAbs().maxCoeff(), tol);
    EXPECT_NEAR(a.ground->d_m, b.ground->d_m, tol);
  }
}

TEST(RigFormats, DetectsEachFormatFromItsContent) {
  const fs::path dir = data_path("rig-formats");
  EXPECT_EQ(locate_rig((dir / "camchain.yaml").string()).format, RigFormat::kalibr_camchain);
  EXPECT_EQ(locate_rig((dir / "ros").string()).format, RigFormat::ros_camera_info);
  EXPECT_EQ(
      locate_rig((dir / "ros/left.yaml").string() + "," + (dir / "ros/right.yaml").string()).format,
      RigFormat::ros_camera_info);
  EXPECT_EQ(locate_rig((dir / "opencv").string()).format, RigFormat::opencv_stereo_calib);
  // Either order: the content says which is which.
  const RigSource swapped = locate_rig((dir / "opencv/extrinsics.yml").string() + "," +
                                       (dir / "opencv/intrinsics.yml").string());
  EXPECT_EQ(swapped.format, RigFormat::opencv_stereo_calib);
  EXPECT_EQ(swapped.files[0].filename(), "intrinsics.yml");
  EXPECT_EQ(locate_rig((dir / "opencv/intrinsics.yml").string()).format,
            RigFormat::opencv_stereo_calib);
  ScratchDir scratch;
  write_rig_file(scratch / "rig.yaml", truth_rig());
  EXPECT_EQ(locate_rig((scratch / "rig.yaml").string()).format, RigFormat::stereoguide);
}

TEST(RigFormats, EveryImportIsTheRigTheFilesWereMadeFrom) {
  const fs::path dir = data_path("rig-formats");
  const StereoRig truth = truth_rig();
  expect_rigs_equal(
      load_rig((dir / "camchain.yaml").string()),
      [&] {
        StereoRig four = truth;  // radtan has no k3: the fixture's cameras drop it
        four.left.dist[4] = four.right.dist[4] = 0;
        return four;
      }(),
      1e-15);
  StereoRig no_size = truth;  // stereo_calib writes no image size
  no_size.left.width = no_size.left.height = no_size.right.width = no_size.right.height = 0;
  expect_rigs_equal(load_rig((dir / "opencv").string()), no_size, 1e-15);
  // camera_calibration writes 5-6 decimals: R from the rounded rectification is good to ~1e-6.
  const StereoRig ros = load_rig((dir / "ros").string());
  EXPECT_LE((ros.T_right_left.linear() - truth.T_right_left.linear()).cwiseAbs().maxCoeff(), 2e-5);
  EXPECT_LE((ros.T_right_left.translation() - truth.T_right_left.translation()).norm(), 1e-6);
  EXPECT_NEAR(ros.left.fx, 600.5, 1e-12);
  EXPECT_NEAR(ros.right.dist[4], -0.01, 1e-12);
  ASSERT_TRUE(ros.rectification.has_value());
}

// docs/rig-file.md "Frame conventions": X_right = R X_left + T in every import.
TEST(RigFormats, AKnownPointProjectsToTheSamePixelsThroughEachImport) {
  const fs::path dir = data_path("rig-formats");
  StereoRig truth = truth_rig();
  StereoRig truth_radtan = truth;
  truth_radtan.left.dist[4] = truth_radtan.right.dist[4] = 0;
  const struct {
    std::string spec;
    const StereoRig* truth;
    double tol_px;
  } cases[] = {
      {(dir / "camchain.yaml").string(), &truth_radtan, 1e-9},
      {(dir / "opencv").string(), &truth, 1e-9},
      {(dir / "opencv/intrinsics.yml").string(), &truth, 1e-9},
      // 6-decimal rectification matrices: R good to 1e-6 rad, i.e. ~1e-3 px at 600 px focal.
      {(dir / "ros").string(), &truth, 5e-3},
  };
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.2, -0.1, 1.5), Eigen::Vector3d(-0.5, 0.3, 4.0)}) {
    for (const auto& c : cases) {
      const auto [l, r] = pixels(load_rig(c.spec), p);
      const auto [lt, rt] = pixels(*c.truth, p);
      EXPECT_LE((l - lt).norm(), c.tol_px) << c.spec;
      EXPECT_LE((r - rt).norm(), c.tol_px) << c.spec;
    }
  }
}

TEST(RigFormats, RosRightProjectionCarriesTheBaseline) {
  // stereoRectify's P2(0,3) = f'·(R2·T)_x: the imported baseline is |T|.
  const StereoRig ros = load_rig(data_path("rig-formats/ros").string());
  EXPECT_NEAR(ros.baseline_m(), truth_rig().baseline_m(), 1e-6);
  const StereoRectification exact = rectify_stereo_rig(truth_rig(), {}, "truth");
  const Eigen::Isometry3d back = T_right_left_from_rectification(exact, "l", "r");
  EXPECT_LE((back.matrix() - truth_rig().T_right_left.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

// format -> rig -> format: every number the same to 1e-12 (parsed back, compared key by key).
TEST(RigFormats, EachFormatRoundTripsThroughTheRig) {
  ScratchDir scratch;
  StereoRig rig = truth_rig();
  rig.ground = GroundPlane::from_height_pitch_roll(1.1, 0.3, 0.05);
  for (RigFormat f :
       {RigFormat::ros_camera_info, RigFormat::kalibr_camchain, RigFormat::opencv_stereo_calib}) {
    StereoRig source = rig;
    if (f == RigFormat::kalibr_camchain) source.left.dist[4] = source.right.dist[4] = 0;
    const fs::path out = scratch / to_string(f);
    fs::create_directories(out);
    std::vector<RigExportFile> files = rig_export_files(source, f, "rig");
    std::string spec;
    for (const RigExportFile& file : files) {
      const fs::path p = file.name.empty() ? out / "camchain.yaml" : out / file.name;
      put(p, file.text);
      spec = file.name.empty() ? p.string() : out.string();
    }
    const StereoRig once = load_rig(spec);
    expect_rigs_equal(once, source, 1e-12);
    // ... and the format written again from the import is the same text.
    const std::vector<RigExportFile> again = rig_export_files(once, f, "rig");
    ASSERT_EQ(again.size(), files.size());
    const StereoRig twice = [&] {
      const fs::path out2 = scratch / (std::string(to_string(f)) + "2");
      fs::create_directories(out2);
      std::string spec2;
      for (const RigExportFile& file : again) {
        const fs::path p = file.name.empty() ? out2 / "camchain.yaml" : out2 / file.name;
        put(p, file.text);
        spec2 = file.name.empty() ? p.string() : out2.string();
      }
      return load_rig(spec2);
    }();
    expect_rigs_equal(twice, source, 1e-12);
    if (f != RigFormat::kalibr_camchain) {
      ASSERT_TRUE(once.rectification && twice.rectification);
      EXPECT_LE((once.rectification->P2 - twice.rectification->P2).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LE((once.rectification->R1 - twice.rectification->R1).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

// The fixtures themselves: read, exported, read again -> the same numbers as the fixture.
TEST(RigFormats, FixturesRoundTripToTheirOwnNumbers) {
  ScratchDir scratch;
  const fs::path dir = data_path("rig-formats");
  for (const std::string& spec :
       {(dir / "ros").string(), (dir / "camchain.yaml").string(), (dir / "opencv").string()}) {
    const RigSource source = locate_rig(spec);
    const StereoRig rig = load_rig(spec);
    const fs::path out = scratch / to_string(source.format);
    fs::create_directories(out);
    std::string back_spec;
    for (const RigExportFile& file : rig_export_files(rig, source.format, "rig")) {
      const fs::path p = file.name.empty() ? out / "camchain.yaml" : out / file.name;
      put(p, file.text);
      back_spec = file.name.empty() ? p.string() : out.string();
    }
    const StereoRig back = load_rig(back_spec);
    expect_rigs_equal(back, rig, 1e-12);
    if (rig.rectification) {
      ASSERT_TRUE(back.rectification.has_value());
      EXPECT_LE((back.rectification->P2 - rig.rectification->P2).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LE((back.rectification->R2 - rig.rectification->R2).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LE((back.rectification->Q - rig.rectification->Q).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

TEST(RigFormats, RationalPolynomialReadsEightCoefficients) {
  ScratchDir scratch;
  const fs::path dir = data_path("rig-formats/ros");
  const std::string left =
      replaced(replaced(slurp(dir / "left.yaml"), "distortion_model: plumb_bob",
                        "distortion_model: rational_polynomial"),
               "  cols: 5\n  data: [-0.280000,  0.090000,  0.001200, -0.000800, -0.012000]",
               "  cols: 8\n  data: [-0.28, 0.09, 0.0012, -0.0008, -0.012, 0.001, 0.002, 0.003]");
  put(scratch / "left.yaml", left);
  fs::copy_file(dir / "right.yaml", scratch / "right.yaml");
  const StereoRig rig = load_rig(scratch.path().string());
  EXPECT_EQ(rig.left.model, DistortionModel::k8);
  EXPECT_DOUBLE_EQ(rig.left.dist[7], 0.003);
}

TEST(RigFormats, RefusesModelsItCannotRepresentByName) {
  ScratchDir scratch;
  const fs::path dir = data_path("rig-formats");
  const std::string chain = slurp(dir / "camchain.yaml");
  for (const auto& [from, to, name] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"  distortion_model: radtan", "  distortion_model: equidistant", "equidistant"},
           {"  distortion_model: radtan", "  distortion_model: fov", "fov"},
           {"  camera_model: pinhole", "  camera_model: ds", "ds"},
           {"  camera_model: pinhole", "  camera_model: omni", "omni"}}) {
    const fs::path p = put(scratch / ("chain_" + name + ".yaml"), replaced(chain, from, to));
    const std::string what = error_of([&] { load_rig(p.string()); });
    EXPECT_NE(what.find(name + " cannot be represented"), std::string::npos) << what;
    EXPECT_NE(what.find("cam0."), std::string::npos) << what;
  }
  fs::create_directories(scratch / "ros");
  put(scratch / "ros/left.yaml",
      replaced(slurp(dir / "ros/left.yaml"), "plumb_bob", "equidistant"));
  fs::copy_file(dir / "ros/right.yaml", scratch / "ros/right.yaml");
  const std::string what = error_of([&] { load_rig((scratch / "ros").string()); });
  EXPECT_NE(what.find("equidistant (OpenCV's fisheye) cannot be represented"), std::string::npos)
      << what;
  EXPECT_NE(what.find("left.yaml:distortion_model"), std::string::npos) << what;
}

TEST(RigFormats, UnknownAmbiguousAndIncompleteInputsAreErrorsListingTheFormats) {
  ScratchDir scratch;
  const fs::path dir = data_path("rig-formats");
  const std::string unknown =
      error_of([&] { load_rig(put(scratch / "u.yaml", "foo: 1\nbar: [1, 2]\n").string()); });
  EXPECT_NE(unknown.find("unknown rig format"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("Kalibr camchain"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("ROS camera_info"), std::string::npos) << unknown;
  const std::string both = error_of([&] {
    load_rig(put(scratch / "b.yaml", slurp(dir / "camchain.yaml") + slurp(dir / "ros/left.yaml"))
                 .string());
  });
  EXPECT_NE(both.find("ambiguous"), std::string::npos) << both;
  const std::string single = error_of([&] { load_rig((dir / "ros/left.yaml").string()); });
  EXPECT_NE(single.find("describes one camera"), std::string::npos) << single;
  fs::create_directories(scratch / "mixed");
  const std::string mixed = error_of([&] {
    load_rig((dir / "ros/left.yaml").string() + "," + (dir / "opencv/extrinsics.yml").string());
  });
  EXPECT_NE(mixed.find("two files must be"), std::string::npos) << mixed;
  const std::string empty_dir = error_of([&] { load_rig((scratch / "mixed").string()); });
  EXPECT_NE(empty_dir.find("a rig folder must hold"), std::string::npos) << empty_dir;
  // A missing key names file and key.
  fs::create_directories(scratch / "nokey");
  put(scratch / "nokey/left.yaml",
      replaced(slurp(dir / "ros/left.yaml"), "projection_matrix:", "projection_matrix_x:"));
  fs::copy_file(dir / "ros/right.yaml", scratch / "nokey/right.yaml");
  const std::string nokey = error_of([&] { load_rig((scratch / "nokey").string()); });
  EXPECT_NE(nokey.find("missing key projection_matrix"), std::string::npos) << nokey;
  EXPECT_NE(nokey.find("left.yaml:projection_matrix"), std::string::npos) << nokey;
  // Left and right swapped: the reference camera's projection must have no offset.
  const std::string swapped = error_of([&] {
    load_rig((dir / "ros/right.yaml").string() + "," + (dir / "ros/left.yaml").string());
  });
  EXPECT_NE(swapped.find("zero last column"), std::string::npos) << swapped;
  // A repeated key is refused rather than silently resolved.
  const std::string twice = error_of([&] {
    load_rig(put(scratch / "twice.yaml", slurp(dir / "camchain.yaml") + "cam0: {}\n").string());
  });
  EXPECT_NE(twice.find("key given twice: cam0"), std::string::npos) << twice;
}

TEST(RigFormats, PlainYamlPassesTheBoundsCheckFirst) {
  ScratchDir scratch;
  std::string deep = "cam0: ";
  for (int i = 0; i < 5000; ++i) deep += "[";
  const std::string what = error_of([&] { load_rig(put(scratch / "deep.yaml", deep).string()); });
  EXPECT_NE(what.find("nest"), std::string::npos) << what;
}

TEST(RigFormats, AliasesExpandingWithoutBoundAreRefused) {
  ScratchDir scratch;
  std::ostringstream text;
  text << "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    text << "a" << i << ": &a" << i << " [";
    for (int j = 0; j < 10; ++j) text << (j ? ", " : "") << "*a" << (i - 1);
    text << "]\n";
  }
  text << "cam0: *a8\n";  // 10^9 nodes if walked
  const std::string what =
      error_of([&] { load_rig(put(scratch / "laughs.yaml", text.str()).string()); });
  EXPECT_NE(what.find("YAML nodes"), std::string::npos) << what;
}

TEST(RigFormats, KalibrRefusesARigWithK3RatherThanTruncating) {
  const std::string what =
      error_of([&] { rig_export_files(truth_rig(), RigFormat::kalibr_camchain, "out.yaml"); });
  EXPECT_NE(what.find("non-zero k3"), std::string::npos) << what;
  EXPECT_NE(what.find("out.yaml:D1"), std::string::npos) << what;
}

}  // namespace
}  // namespace stereoguide
