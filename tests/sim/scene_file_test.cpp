// Scene files: round trip, the example files in scenes/, and malformed files naming file and key.
#include "stereoguide/sim/scene_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>

#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/geometry/poses.hpp"
#include "stereoguide/sim/default_scenes.hpp"
#include "support/test_support.hpp"

namespace stereoguide::sim {
namespace {

namespace fs = std::filesystem;
using stereoguide::testing::ScratchDir;

double pose_diff(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

SceneFile rich_scene() {
  SceneFile sf = default_scene_file(5);
  Box box;
  box.T_world_box.translation() = Eigen::Vector3d(3, 1, 0.2);
  box.T_world_box.linear() =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.1, 1).normalized()).toRotationMatrix();
  box.material.texture = Texture::checker;
  sf.scene.boxes.push_back(box);
  Plate plate;
  plate.T_world_plate.translation() = Eigen::Vector3d(1, -0.2, 0.8);
  plate.corner_radius_m = 0.004;
  sf.scene.plates.push_back(plate);
  Chessboard board;
  board.T_world_board.translation() = Eigen::Vector3d(2.5, 0.5, 1.0);
  board.cols = 7;
  sf.scene.chessboards.push_back(board);
  sf.render.roi = cv::Rect(10, 20, 100, 50);
  sf.rig.ground = ground_plane_in_camera(sf.T_world_left);
  return sf;
}

void expect_same(const SceneFile& a, const SceneFile& b) {
  EXPECT_LT(pose_diff(a.T_world_left, b.T_world_left), 1e-14);
  EXPECT_EQ(a.rig.left.fx, b.rig.left.fx);
  EXPECT_EQ(a.rig.right.dist, b.rig.right.dist);
  EXPECT_LT(pose_diff(a.rig.T_right_left, b.rig.T_right_left), 1e-15);
  ASSERT_TRUE(b.rig.ground.has_value());
  EXPECT_EQ(a.render.supersample, b.render.supersample);
  EXPECT_EQ(a.render.seed, b.render.seed);
  EXPECT_EQ(a.render.noise_sigma, b.render.noise_sigma);
  EXPECT_EQ(*a.render.roi, *b.render.roi);
  ASSERT_EQ(b.scene.stairs.size(), 1u);
  EXPECT_LT(pose_diff(a.scene.stairs[0].T_world_stair, b.scene.stairs[0].T_world_stair), 1e-13);
  EXPECT_EQ(a.scene.stairs[0].steps, b.scene.stairs[0].steps);
  EXPECT_EQ(a.scene.stairs[0].material.albedo_rgb, b.scene.stairs[0].material.albedo_rgb);
  ASSERT_EQ(b.scene.boxes.size(), 1u);
  EXPECT_LT(pose_diff(a.scene.boxes[0].T_world_box, b.scene.boxes[0].T_world_box), 1e-13);
  EXPECT_EQ(b.scene.boxes[0].material.texture, Texture::checker);
  ASSERT_EQ(b.scene.plates.size(), 1u);
  EXPECT_EQ(a.scene.plates[0].corner_radius_m, b.scene.plates[0].corner_radius_m);
  ASSERT_EQ(b.scene.chessboards.size(), 1u);
  EXPECT_EQ(b.scene.chessboards[0].cols, 7);
  ASSERT_EQ(b.scene.spheres.size(), 1u);
  EXPECT_EQ(a.scene.spheres[0].center_world, b.scene.spheres[0].center_world);
  ASSERT_TRUE(b.scene.wall.has_value());
  EXPECT_EQ(a.scene.wall->offset_m, b.scene.wall->offset_m);
  EXPECT_EQ(a.scene.floor.material.texture_scale_m, b.scene.floor.material.texture_scale_m);
}

TEST(SceneFile, RoundTripYamlAndJson) {
  ScratchDir dir;
  const SceneFile original = rich_scene();
  for (const char* name : {"scene.yaml", "scene.json"}) {
    write_scene_file(dir / name, original);
    expect_same(original, read_scene_file(dir / name));
  }
}

TEST(SceneFile, ExampleScenesLoadAndRender) {
  const fs::path scenes = fs::path(SG_SOURCE_DIR) / "scenes";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(scenes)) {
    if (entry.path().extension() != ".yaml" ||
        entry.path().stem().string().find("rig") != std::string::npos)
      continue;
    SCOPED_TRACE(entry.path().string());
    SceneFile sf = read_scene_file(entry.path());
    sf.render.supersample = 1;
    sf.render.roi = cv::Rect(300, 220, 40, 40);
    const auto images = render_stereo(sf.scene, sf.rig, sf.T_world_left, sf.render);
    EXPECT_EQ(images.left.size(), cv::Size(sf.rig.left.width, sf.rig.left.height));
    ++count;
  }
  EXPECT_GE(count, 3);
}

// Writes `text` as a scene file and expects read_scene_file to throw an Error whose location
// names the file and `key`.
void expect_error(const std::string& text, const std::string& key,
                  const std::string& ext = ".yaml") {
  ScratchDir dir;
  const fs::path path = dir / ("bad" + ext);
  std::ofstream(path) << text;
  try {
    read_scene_file(path);
    ADD_FAILURE() << "no error for key " << key;
  } catch (const Error& e) {
    EXPECT_NE(e.where().find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(e.where().find(key), std::string::npos) << e.what();
  }
}

const std::string kRig =
    "rig:\n"
    "  image_width: 640\n  image_height: 480\n"
    "  M1: [600, 0, 319.5, 0, 600, 239.5, 0, 0, 1]\n  D1: [0, 0, 0, 0, 0]\n"
    "  M2: [600, 0, 319.5, 0, 600, 239.5, 0, 0, 1]\n  D2: [0, 0, 0, 0, 0]\n"
    "  R: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n  T: [-0.09, 0, 0]\n";
const std::string kCamera = "camera:\n  position_m: [0, 0, 1.6]\n  pitch_down_deg: 28\n";

TEST(SceneFile, MinimalSceneWithFlatListsIsAccepted) {
  ScratchDir dir;
  std::ofstream(dir / "s.yaml") << "%YAML:1.0\n---\n"
                                << kRig << kCamera
                                << "stairs:\n  - { position_m: [2, 0, 0], steps: 2 }\n";
  const SceneFile sf = read_scene_file(dir / "s.yaml");
  EXPECT_EQ(sf.scene.stairs.size(), 1u);
  EXPECT_NEAR(sf.rig.baseline_m(), 0.09, 1e-15);
  EXPECT_NEAR(sf.T_world_left.translation().z(), 1.6, 1e-15);
}

TEST(SceneFile, MalformedScenesNameFileAndKey) {
  const std::string head = "%YAML:1.0\n---\n";
  expect_error(head + kRig, "camera");  // missing camera
  expect_error(head + kCamera, "rig");  // missing rig
  expect_error(head + kRig + kCamera + "stairs:\n  - { position_m: [2, 0, 0], rise_m: -0.1 }\n",
               "stairs[0].rise_m");
  expect_error(head + kRig + kCamera + "stairs:\n  - { position_m: [2, 0], steps: 2 }\n",
               "stairs[0].position_m");
  expect_error(
      head + kRig + kCamera +
          "spheres:\n  - { center_m: [2, 0, 0.1], radius_m: 0.1, material: { texture: marble } }\n",
      "spheres[0].material.texture");
  expect_error(head + kRig + kCamera + "boxes:\n  - { position_m: [2, 0, 0], size: [1, 1, 1] }\n",
               "boxes[0].size");
  expect_error(head + kRig + kCamera + "render: { supersample: 0 }\n", "render.supersample");
  expect_error(
      head + kRig + kCamera + "floor: { enabled: 1, material: { albedo_rgb: [2, 0, 0] } }\n",
      "floor.material.albedo_rgb");
  expect_error(head + kRig + kCamera + "wal: { offset_m: 3 }\n", "wal");  // typo: unknown key
  expect_error(head + kRig + kCamera +
                   "plates:\n  - { position_m: [1, 0, 1], width_m: 0.01, corner_radius_m: 0.02 }\n",
               "plates[0].corner_radius_m");
  std::string bad_rig = kRig;
  bad_rig.replace(bad_rig.find("R: [1, 0, 0"), 11, "R: [2, 0, 0");
  expect_error(head + bad_rig + kCamera, "rig");  // R not a rotation
  expect_error(head + kRig + "camera:\n  position_m: [0, 0, 1.6]\n  look_at_m: [0, 0, 1.6]\n",
               "camera.look_at_m");
  expect_error(head + kRig + kCamera + "rig_file: other.yaml\n", "rig");  // both rig forms
  expect_error("{ \"camera\": 3 ", "bad.json", ".json");                  // unparsable JSON
  // Empty matrices reached cv::Mat::reshape, whose cv::Exception escaped (fuzz_scene_reader).
  for (const char* empty :
       {"M1: []", "M1: !!opencv-matrix { rows: 0, cols: 0, dt: d, data: [] }"}) {
    std::string rig = kRig;
    rig.replace(rig.find("M1: [600, 0, 319.5, 0, 600, 239.5, 0, 0, 1]"), 43, empty);
    expect_error(head + rig + kCamera, "rig.M1");
  }
}

// Inputs the reader once let through: a repeated key (FileStorage reads the first, the second was
// silently ignored), a background colour outside [0, 1], a blur of 1e9 px (an OpenCV assertion),
// an ROI that is empty or off the image (a background-only render), a camera under an enabled
// floor (failed late, naming a temporary file), an image too large to render (exhausted memory),
// an empty file ("buf"), a missing rig file (named without the scene file's key).
TEST(SceneFile, RefusesInputsThatWereSilentlyMisreadOrFailedLate) {
  const std::string head = "%YAML:1.0\n---\n";
  expect_error(head + kRig + kCamera + "camera:\n  position_m: [0, 0, 5]\n", "camera");
  expect_error(
      head + kRig + kCamera + "stairs:\n  - { position_m: [2, 0, 0], steps: 2, steps: 3 }\n",
      "stairs[0].steps");
  expect_error(head + kRig + kCamera + "background_rgb: [2, -1, 0.5]\n", "background_rgb");
  expect_error(head + kRig + kCamera + "render: { blur_sigma_px: 1e9 }\n", "render.blur_sigma_px");
  expect_error(head + kRig + kCamera + "wall: { normal: [1e308, 1e308, 0], offset_m: -5 }\n",
               "wall.normal");
  expect_error(head + kRig + kCamera + "render: { roi: [1000, 1000, 10, 10] }\n", "render.roi");
  expect_error(head + kRig + kCamera + "render: { roi: [10, 10, 0, 10] }\n", "render.roi");
  expect_error(head + kRig + kCamera + "render: { roi: [600, 10, 100, 10] }\n",
               "render.roi");  // past the edge
  expect_error(head + kRig + "camera:\n  position_m: [0, 0, -1]\n  pitch_down_deg: 28\n",
               "camera.position_m");
  std::string huge = kRig;
  huge.replace(huge.find("image_width: 640"), 16, "image_width: 20000");
  huge.replace(huge.find("image_height: 480"), 17, "image_height: 20000");
  expect_error(head + huge + kCamera + "render: { supersample: 1 }\n", "rig.image_width");
  expect_error(head + kRig + kCamera + "render: { supersample: 16 }\n",
               "render.supersample");  // 640x480x256
  ScratchDir empty_dir;
  std::ofstream(empty_dir / "empty.yaml").flush();
  try {
    read_scene_file(empty_dir / "empty.yaml");
    ADD_FAILURE() << "no error for an empty file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("empty scene file"), std::string::npos) << e.what();
  }
  expect_error(head + "rig_file: no_such_rig.yaml\n" + kCamera, "rig_file");
  // Still accepted: an ROI on the image edge, a camera under the floor when the floor is off.
  ScratchDir dir;
  std::ofstream(dir / "ok.yaml") << head << kRig << kCamera
                                 << "render: { roi: [540, 380, 100, 100] }\n";
  EXPECT_EQ(read_scene_file(dir / "ok.yaml").render.roi->width, 100);
  std::ofstream(dir / "under.yaml")
      << head << kRig << "camera:\n  position_m: [0, 0, -1]\nfloor: { enabled: 0 }\n";
  EXPECT_NO_THROW(read_scene_file(dir / "under.yaml"));
}

// A rig the rig file cannot hold is reported against DIR/rig.yaml, before anything is written,
// and the output directory the call would have created is not left behind.
TEST(SceneFile, WriteFailureNamesTheTargetAndLeavesNothing) {
  ScratchDir dir;
  SceneFile sf = default_scene_file();
  sf.render.supersample = 1;
  RenderedScene rendered = render_scene_file(sf);
  rendered.rig.ground->d_m = -1;  // what a camera under the floor gave
  try {
    write_rendered_scene(dir / "new" / "out", rendered);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.where().find((dir / "new" / "out" / "rig.yaml").string()), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "new"));
  EXPECT_THROW(write_rendered_scene("", rendered), Error);
}

// truth.json's stair yaw is measured from the camera's forward direction on the floor; a camera
// looking straight down has none, so the yaw is null (it was a silent 0).
TEST(SceneFile, StairYawIsNullForACameraLookingStraightDown) {
  SceneFile sf = default_scene_file();
  sf.render.supersample = 1;
  sf.render.roi = cv::Rect(0, 0, 1, 1);
  sf.T_world_left =
      T_world_camera_from_angles(Eigen::Vector3d(2, 0, 2), 0.0, std::numbers::pi / 2, 0.0);
  const auto down = render_scene_file(sf).truth["stairs"][0]["measurement"];
  EXPECT_TRUE(down["yaw_deg"].is_null()) << down.dump();
  EXPECT_TRUE(down["distance_m"].is_number());
  sf.T_world_left = T_world_camera_from_angles(Eigen::Vector3d(0, 0, 1.6), 0.1, 0.5, 0.0);
  const auto ahead = render_scene_file(sf).truth["stairs"][0]["measurement"];
  EXPECT_NEAR(ahead["yaw_deg"].get<double>(), -0.1 * 180 / std::numbers::pi, 1e-9);
}

TEST(SceneFile, RigFileIsResolvedRelativeToTheSceneFile) {
  ScratchDir dir;
  fs::create_directories(dir / "sub");
  write_rig_file(dir / "sub" / "rig.yaml", humanoid_head_rig());
  std::ofstream(dir / "sub" / "scene.yaml") << "%YAML:1.0\n---\nrig_file: rig.yaml\n" << kCamera;
  const SceneFile sf = read_scene_file(dir / "sub" / "scene.yaml");
  EXPECT_NEAR(sf.rig.baseline_m(), 0.09, 1e-15);
  EXPECT_EQ(sf.rig.right.fx, humanoid_head_rig().right.fx);
}

TEST(SceneFile, RenderedSceneIsWrittenWholeOrNotAtAll) {
  ScratchDir dir;
  SceneFile sf = default_scene_file();
  sf.render.supersample = 1;
  const auto written = write_rendered_scene(dir / "out", render_scene_file(sf));
  ASSERT_EQ(written.size(), 4u);
  for (const auto& p : written) EXPECT_TRUE(fs::is_regular_file(p)) << p;
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "out")) ++entries;
  EXPECT_EQ(entries, 4);  // no staging leftovers
}

}  // namespace
}  // namespace stereoguide::sim
