// The rig reader's FileStorage path (core/document_reader.hpp underneath): what FileStorage would
// silently change is refused with the file and key; what is exact is read exactly; the writer's
// text (rig_file_text) round-trips in every format it writes.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>

#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/sim/default_scenes.hpp"
#include "support/test_support.hpp"

namespace stereoguide {
namespace {

using testing::ScratchDir;
namespace fs = std::filesystem;

std::string matrix(int rows, int cols, const std::string& data, const std::string& dt = "d") {
  return "!!opencv-matrix\n   rows: " + std::to_string(rows) +
         "\n   cols: " + std::to_string(cols) + "\n   dt: " + dt + "\n   data: [ " + data + " ]\n";
}

std::string rig_text(const std::string& m1_dt = "d") {
  return "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\nM1: " +
         matrix(3, 3, "600, 0, 320, 0, 600, 240, 0, 0, 1", m1_dt) +
         "D1: " + matrix(1, 5, "0, 0, 0, 0, 0") +
         "M2: " + matrix(3, 3, "600., 0., 320., 0., 600., 240., 0., 0., 1.") +
         "D2: " + matrix(1, 5, "0., 0., 0., 0., 0.") +
         "R: " + matrix(3, 3, "1., 0., 0., 0., 1., 0., 0., 0., 1.") +
         "T: " + matrix(3, 1, "-0.09, 0., 0.");
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// `text` with its first `from` replaced by `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.substr(0, at) + to + text.substr(at + from.size());
}

fs::path put(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

TEST(RigFileReader, AnIntegerMatrixIsReadExactlyOrRefused) {
  ScratchDir dir;
  // 600 in an 8-bit matrix would read as 255 (stairs then measured a stair at the wrong distance).
  const std::string what = error_of([&] { read_rig_file(put(dir / "u.yaml", rig_text("u"))); });
  EXPECT_NE(what.find("M1: value 600 (element 0) does not fit dt 'u'"), std::string::npos) << what;
  EXPECT_NE(what.find("u.yaml:M1"), std::string::npos) << what;
  // In a 16-bit or 32-bit integer matrix the same values are exact: read as written.
  for (const std::string dt : {"w", "s", "i", "f"}) {
    const StereoRig rig = read_rig_file(put(dir / (dt + ".yaml"), rig_text(dt)));
    EXPECT_EQ(rig.left.fx, 600.0) << dt;
    EXPECT_EQ(rig.left.cx, 320.0) << dt;
  }
}

TEST(RigFileReader, ImageSizesFileStorageWouldWrapAreRefused) {
  ScratchDir dir;
  std::string text = replaced(rig_text(), "image_width: 640", "image_width: 4294967936");
  const std::string what = error_of([&] { read_rig_file(put(dir / "w.yaml", text)); });
  EXPECT_NE(what.find("integer 4294967936 on line 3 is out of range"), std::string::npos) << what;
  // Built piecewise: GCC 12 reports a false -Wstringop-overflow on "(" + string.
  std::string where = (dir / "w.yaml").string();
  where.append(":image_width");
  EXPECT_NE(what.find(where), std::string::npos) << what;
  text = replaced(rig_text(), "image_width: 640", "image_width: 640000");
  EXPECT_NE(error_of([&] {
              read_rig_file(put(dir / "big.yaml", text));
            }).find("image_width must be at most 100000"),
            std::string::npos);
}

TEST(RigFileReader, AKeyGivenTwiceIsRefused) {
  ScratchDir dir;
  const std::string what = error_of([&] {
    read_rig_file(put(dir / "twice.yaml", rig_text() + "T: " + matrix(3, 1, "1, 0, 0")));
  });
  EXPECT_NE(what.find("key given twice"), std::string::npos) << what;
  EXPECT_NE(what.find("twice.yaml:T"), std::string::npos) << what;
}

TEST(RigFileReader, TheWrittenTextRoundTripsInEveryFormat) {
  ScratchDir dir;
  StereoRig rig = sim::humanoid_head_rig();
  rig.ground = sim::ground_plane_in_camera(sim::humanoid_head_pose());
  for (const std::string ext : {".yaml", ".yml", ".json", ".xml"}) {
    const fs::path path = dir / ("rig" + ext);
    put(path, rig_file_text(rig, ext, path.string()));
    const StereoRig back = read_rig_file(path);
    EXPECT_EQ(back.left.fx, rig.left.fx) << ext;
    EXPECT_EQ(back.right.dist, rig.right.dist) << ext;
    EXPECT_TRUE(back.T_right_left.isApprox(rig.T_right_left, 1e-15)) << ext;
    ASSERT_TRUE(back.ground) << ext;
    EXPECT_EQ(back.ground->d_m, rig.ground->d_m) << ext;
  }
  // A device or `-` has no extension: YAML.
  EXPECT_EQ(rig_file_text(rig, "", "-").rfind("%YAML:1.0", 0), 0u);
}

TEST(RigFileReader, AnEmptyOrUnreadableFileIsNamedAsSuch) {
  ScratchDir dir;
  EXPECT_NE(error_of([&] { read_rig_file(put(dir / "empty.yaml", "\n")); }).find("empty file"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_rig_file(dir / "none.yaml"); }).find("file not found"),
            std::string::npos);
  fs::create_directory(dir / "d.yaml");
  EXPECT_NE(error_of([&] { read_rig_file(dir / "d.yaml"); }).find("not a regular file"),
            std::string::npos);
}

}  // namespace
}  // namespace stereoguide
