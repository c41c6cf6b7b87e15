// `stereoguide rig` contract: valid rig → exit 0 + JSON keys; malformed → exit 1 + `error:` naming
// file and key; missing file → exit 1; usage error → exit 2; OpenCV stereo_calib's pair accepted.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;

std::string matrix(int rows, int cols, const std::string& data) {
  return "!!opencv-matrix\n   rows: " + std::to_string(rows) +
         "\n   cols: " + std::to_string(cols) + "\n   dt: d\n   data: [ " + data + " ]\n";
}

const std::string kM1 = matrix(3, 3, "600., 0., 320., 0., 601., 240., 0., 0., 1.");
const std::string kM2 = matrix(3, 3, "605., 0., 318., 0., 606., 242., 0., 0., 1.");
const std::string kD1 = matrix(1, 5, "-0.3, 0.1, 0.001, -0.002, 0.01");
const std::string kD2 = matrix(1, 4, "-0.29, 0.09, 0.0, 0.001");
// 2° about y, 12 cm baseline along −x (right camera to the right of the left one).
const std::string kR = matrix(3, 3,
                              "0.99939082701909576, 0., -0.034899496702500969, 0., 1., 0., "
                              "0.034899496702500969, 0., 0.99939082701909576");
const std::string kT = matrix(3, 1, "-0.12, 0., 0.");
// 1.2 m above the floor, 20° down, 5° roll: n = (−sin5 cos20, −cos5 cos20, −sin20).
const std::string kGround =
    matrix(1, 4, "-0.081899608319089337, -0.93611680666285924, -0.34202014332566871, 1.2");

std::string rig_text(const std::string& R = kR, const std::string& T = kT,
                     bool with_ground = true) {
  std::string s = "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\nM1: " + kM1 + "D1: " + kD1 +
                  "M2: " + kM2 + "D2: " + kD2 + "R: " + R;
  if (!T.empty()) s += "T: " + T;
  if (with_ground) s += "ground_plane: " + kGround;
  return s;
}

fs::path write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

TEST(CliRig, ValidRigPrintsTheSummary) {
  ScratchDir dir;
  const auto r = run_cli({"rig", "--rig", write(dir / "rig.yaml", rig_text()).string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["image_size"]["width_px"], 640);
  EXPECT_EQ(j["image_size"]["height_px"], 480);
  EXPECT_EQ(j["left"]["fx"], 600.0);
  EXPECT_EQ(j["left"]["fy"], 601.0);
  EXPECT_EQ(j["right"]["cx"], 318.0);
  EXPECT_EQ(j["right"]["cy"], 242.0);
  EXPECT_EQ(j["left"]["distortion"].size(), 5u);
  EXPECT_EQ(j["right"]["distortion"].size(), 4u);
  EXPECT_EQ(j["left"]["distortion"][0], -0.3);
  EXPECT_NEAR(j["baseline_m"].get<double>(), 0.12, 1e-15);
  EXPECT_NEAR(j["optical_axes_angle_deg"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["camera_height_m"].get<double>(), 1.2, 1e-15);
  EXPECT_NEAR(j["pitch_deg"].get<double>(), 20.0, 1e-9);
  EXPECT_NEAR(j["roll_deg"].get<double>(), 5.0, 1e-9);
}

TEST(CliRig, WithoutGroundPlaneTheGroundKeysAreAbsent) {
  ScratchDir dir;
  const auto r =
      run_cli({"rig", "--rig", write(dir / "rig.yaml", rig_text(kR, kT, false)).string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["ground_plane"].is_null());
  EXPECT_FALSE(j.contains("pitch_deg"));
  EXPECT_FALSE(j.contains("camera_height_m"));
}

TEST(CliRig, JsonFileOptionWritesTheFileAndNothingToStdout) {
  ScratchDir dir;
  const fs::path out = dir / "summary.json";
  const auto r = run_cli(
      {"rig", "--rig", write(dir / "rig.yaml", rig_text()).string(), "--json", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["baseline_m"].get<double>(), 0.12, 1e-15);
}

TEST(CliRig, MalformedRigIsARuntimeErrorNamingTheKey) {
  ScratchDir dir;
  struct Case {
    std::string name, text, key;
  };
  const std::vector<Case> cases = {
      {"missing_T", rig_text(kR, ""), "T"},
      {"reflection", rig_text(matrix(3, 3, "1, 0, 0, 0, 1, 0, 0, 0, -1")), "R"},
      {"zero_baseline", rig_text(kR, matrix(3, 1, "0, 0, 0")), "T"},
      {"nan_T", rig_text(kR, matrix(3, 1, "-0.12, .Nan, 0")), "T"},
  };
  for (const auto& c : cases) {
    const fs::path rig = write(dir / (c.name + ".yaml"), c.text);
    const fs::path out = dir / (c.name + ".json");
    const auto r = run_cli({"rig", "--rig", rig.string(), "--json", out.string()});
    EXPECT_EQ(r.exit_code, 1) << c.name << ": " << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << c.name << ": " << r.err;
    // Built with append: GCC 12 -O3 warns (-Wrestrict, a false positive) on "(" + std::string.
    std::string location = rig.string();
    location.append(":").append(c.key).append(")");
    EXPECT_NE(r.err.find(location), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(" (" + location), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name << ": no output file on failure";
  }
}

TEST(CliRig, MissingFileIsARuntimeErrorNamingIt) {
  ScratchDir dir;
  const fs::path missing = dir / "no_such_rig.yaml";
  const auto r = run_cli({"rig", "--rig", missing.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(missing.string()), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(CliRig, UsageErrorsExitTwo) {
  const auto no_rig = run_cli({"rig"});
  EXPECT_EQ(no_rig.exit_code, 2) << no_rig.err;
  EXPECT_EQ(no_rig.err.rfind("error: ", 0), 0u) << no_rig.err;
  const auto unknown = run_cli({"rig", "--rig", "x.yaml", "--frobnicate"});
  EXPECT_EQ(unknown.exit_code, 2) << unknown.err;
}

TEST(CliRig, HelpExplainsInputsOutputsAndUnits) {
  const auto r = run_cli({"rig", "--help"});
  ASSERT_EQ(r.exit_code, 0);
  for (const char* word :
       {"--rig", "--extrinsics", "--json", "metres", "pixels", "baseline_m", "pitch_deg",
        "roll_deg", "camera_height_m", "optical_axes_angle_deg", "image_size"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word;
  }
}

// OpenCV stereo_calib's files as cv::FileStorage writes them: D with 14 coefficients (rational
// model), extrinsics with R T R1 R2 P1 P2 Q, no image size.
void write_stereo_calib_pair(const fs::path& dir, const std::string& intrinsics_name,
                             const std::string& extrinsics_name) {
  const std::string D =
      matrix(1, 14, "-0.2, 0.05, 0., 0., 0., 0., 0., 0.01, 0., 0., 0., 0., 0., 0.");
  write(dir / intrinsics_name,
        "%YAML:1.0\n---\nM1: " + kM1 + "D1: " + D + "M2: " + kM2 + "D2: " + D);
  const std::string I = matrix(3, 3, "1., 0., 0., 0., 1., 0., 0., 0., 1.");
  const std::string P = matrix(3, 4, "600., 0., 320., 0., 0., 600., 240., 0., 0., 0., 1., 0.");
  const std::string Q =
      matrix(4, 4, "1., 0., 0., -320., 0., 1., 0., -240., 0., 0., 0., 600., 0., 0., 8.3, 0.");
  write(dir / extrinsics_name, "%YAML:1.0\n---\nR: " + kR + "T: " + kT + "R1: " + I + "R2: " + I +
                                   "P1: " + P + "P2: " + P + "Q: " + Q);
}

TEST(CliRig, OpenCvStereoCalibPairIsAcceptedWithImageSizeUnknown) {
  ScratchDir dir;
  write_stereo_calib_pair(dir.path(), "intrinsics.yml", "extrinsics.yml");
  const auto r = run_cli({"rig", "--rig", (dir / "intrinsics.yml").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["image_size"].is_null());
  EXPECT_NE(r.err.find("image size unknown"), std::string::npos) << r.err;
  EXPECT_EQ(j["left"]["distortion"].size(), 8u);
  EXPECT_NEAR(j["baseline_m"].get<double>(), 0.12, 1e-15);
  EXPECT_TRUE(j["ground_plane"].is_null());
}

TEST(CliRig, OpenCvStereoCalibPairWithExplicitExtrinsics) {
  ScratchDir dir;
  write_stereo_calib_pair(dir.path(), "cam_intr.yml", "cam_extr.yml");
  const auto r = run_cli({"rig", "--rig", (dir / "cam_intr.yml").string(), "--extrinsics",
                          (dir / "cam_extr.yml").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["optical_axes_angle_deg"].get<double>(), 2.0, 1e-9);
  // Without --extrinsics the pair cannot be found: a runtime error that says what to pass.
  const auto missing = run_cli({"rig", "--rig", (dir / "cam_intr.yml").string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("--extrinsics"), std::string::npos) << missing.err;
}

TEST(CliRig, ReadsRosKalibrAndOpenCvFormsDetectedFromTheContent) {
  const fs::path dir = data_path("rig-formats");
  for (const auto& [spec, format] : std::vector<std::pair<std::string, std::string>>{
           {(dir / "ros").string(), "ros"},
           {(dir / "ros/left.yaml").string() + "," + (dir / "ros/right.yaml").string(), "ros"},
           {(dir / "camchain.yaml").string(), "kalibr"},
           {(dir / "opencv").string(), "opencv"}}) {
    const auto r = run_cli({"rig", "--rig", spec});
    ASSERT_EQ(r.exit_code, 0) << spec << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["format"], format) << spec;
    EXPECT_NEAR(j["baseline_m"].get<double>(), 0.11981, 1e-4) << spec;
    if (format == "opencv") {
      EXPECT_TRUE(j["image_size"].is_null()) << spec;  // stereo_calib writes none
    } else {
      EXPECT_EQ(j["image_size"]["width_px"], 640) << spec;
    }
  }
  const auto one = run_cli({"rig", "--rig", (dir / "ros/left.yaml").string()});
  EXPECT_EQ(one.exit_code, 1);
  EXPECT_NE(one.err.find("left.yaml,right.yaml"), std::string::npos) << one.err;
}

TEST(CliRig, ExportWritesEachFormatAndReadsBack) {
  ScratchDir dir;
  const fs::path rig = write(dir / "rig.yaml", rig_text());
  const auto ros =
      run_cli({"rig", "--rig", rig.string(), "--export", "ros", (dir / "ros").string()});
  ASSERT_EQ(ros.exit_code, 0) << ros.err;
  EXPECT_TRUE(fs::exists(dir / "ros/left.yaml") && fs::exists(dir / "ros/right.yaml"));
  const auto kalibr_refused =
      run_cli({"rig", "--rig", rig.string(), "--export", "kalibr", (dir / "chain.yaml").string()});
  EXPECT_EQ(kalibr_refused.exit_code, 1);  // D1 has k3 = 0.01: radtan cannot hold it
  EXPECT_NE(kalibr_refused.err.find("non-zero k3"), std::string::npos) << kalibr_refused.err;
  EXPECT_FALSE(fs::exists(dir / "chain.yaml"));
  const auto opencv = run_cli(
      {"rig", "--rig", (dir / "ros").string(), "--export", "opencv", (dir / "cv").string()});
  ASSERT_EQ(opencv.exit_code, 0) << opencv.err;
  const auto back = run_cli({"rig", "--rig", (dir / "cv").string()});
  ASSERT_EQ(back.exit_code, 0) << back.err;
  const auto a = nlohmann::json::parse(ros.out), b = nlohmann::json::parse(back.out);
  EXPECT_NEAR(b["baseline_m"].get<double>(), a["baseline_m"].get<double>(), 1e-12);
  EXPECT_NEAR(b["camera_height_m"].get<double>(), 1.2, 1e-12);  // the side key came along
  EXPECT_NEAR(b["right"]["fx"].get<double>(), 605.0, 1e-12);
  // A kalibr export of a radtan-only rig.
  const auto kalibr = run_cli({"rig", "--rig", data_path("rig-formats/camchain.yaml").string(),
                               "--export", "kalibr", (dir / "chain.yaml").string()});
  ASSERT_EQ(kalibr.exit_code, 0) << kalibr.err;
  EXPECT_EQ(run_cli({"rig", "--rig", (dir / "chain.yaml").string()}).exit_code, 0);
}

TEST(CliRig, ExportUsageErrorsExitTwo) {
  ScratchDir dir;
  const fs::path rig = write(dir / "rig.yaml", rig_text());
  const auto bad = run_cli({"rig", "--rig", rig.string(), "--export", "matlab", "x"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("ros DIR, kalibr FILE or opencv DIR"), std::string::npos) << bad.err;
  EXPECT_EQ(run_cli({"rig", "--rig", rig.string(), "--export", "ros"}).exit_code, 2);
}

}  // namespace
}  // namespace stereoguide::testing
