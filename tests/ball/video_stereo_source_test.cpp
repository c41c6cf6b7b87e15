// Stereo video input (issue 5 "bad input"): two video files of different lengths or frame sizes
// are errors naming the files, never a silently truncated or mismatched stream.
#include "stereoguide/ball/video_stereo_source.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "stereoguide/core/error.hpp"
#include "support/test_support.hpp"

namespace stereoguide::ball {
namespace {

namespace fs = std::filesystem;

// Writes `frames` MJPG frames of `size` (a moving disc); false if this OpenCV cannot write AVI.
bool write_video(const fs::path& path, int frames, cv::Size size, double fps = 30.0) {
  cv::VideoWriter w(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, size);
  if (!w.isOpened()) return false;
  for (int k = 0; k < frames; ++k) {
    cv::Mat img(size, CV_8UC3, cv::Scalar(120, 130, 140));
    cv::circle(img, {size.width / 2 + 5 * k, size.height / 2}, size.height / 10,
               cv::Scalar(20, 20, 200), cv::FILLED);
    w.write(img);
  }
  return true;
}

TEST(VideoStereoSource, EqualVideosGiveAllFramePairs) {
  stereoguide::testing::ScratchDir dir;
  if (!write_video(dir / "l.avi", 3, {320, 240}) || !write_video(dir / "r.avi", 3, {320, 240}))
    GTEST_SKIP() << "no MJPG/AVI writer in this OpenCV build";
  auto src = open_stereo_source((dir / "l.avi").string(), (dir / "r.avi").string(), 30);
  int n = 0;
  while (auto f = src->next()) {
    EXPECT_EQ(f->index, n);
    EXPECT_EQ(f->left.size(), cv::Size(320, 240));
    ++n;
  }
  EXPECT_EQ(n, 3);
}

TEST(VideoStereoSource, DifferentLengthsOrSizesAreErrors) {
  stereoguide::testing::ScratchDir dir;
  if (!write_video(dir / "l3.avi", 3, {320, 240}) || !write_video(dir / "r2.avi", 2, {320, 240}) ||
      !write_video(dir / "r3_small.avi", 3, {160, 120}))
    GTEST_SKIP() << "no MJPG/AVI writer in this OpenCV build";
  // Lengths: refused when opening (both report a frame count) — or at the latest when one ends.
  EXPECT_THROW(
      {
        auto src = open_stereo_source((dir / "l3.avi").string(), (dir / "r2.avi").string(), 30);
        while (src->next()) {
        }
      },
      Error);
  // Sizes: refused at the first frame pair.
  auto src = open_stereo_source((dir / "l3.avi").string(), (dir / "r3_small.avi").string(), 30);
  EXPECT_THROW(src->next(), Error);
  // Missing files.
  EXPECT_THROW(open_stereo_source((dir / "none_l.avi").string(), (dir / "none_r.avi").string(), 30),
               Error);
}

// Black-box finding: l_0 … l_14 were paired and tracked in the order l_0, l_1, l_10, …, l_14, l_2,
// … (lexicographic): jumps of the ball, wrong velocities, gated frames. Natural order now.
TEST(ImageSequenceSource, NumberedFilesComeInNumericOrder) {
  stereoguide::testing::ScratchDir dir;
  const cv::Mat img(8, 8, CV_8UC3, cv::Scalar(1, 2, 3));
  const std::vector<std::string> names{"l_0.png",  "l_1.png",  "l_2.png",  "l_9.png",
                                       "l_10.png", "l_11.png", "l_100.png"};
  auto right_of = [](std::string n) {
    n[0] = 'r';
    return n;
  };
  for (const auto& n : names) {
    cv::imwrite((dir / n).string(), img);
    cv::imwrite((dir / right_of(n)).string(), img);
  }
  const auto files = robot::glob_files((dir / "l_*.png").string(), "--left");
  ASSERT_EQ(files.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(files[i].filename().string(), names[i]);
  // Zero-padded names keep their order; text around the numbers still sorts as text.
  const std::vector<std::string> padded{"a007_x.png", "a010_x.png", "b002_x.png"};
  for (const auto& n : padded) cv::imwrite((dir / n).string(), img);
  const auto p = robot::glob_files((dir / "*_x.png").string(), "x");
  ASSERT_EQ(p.size(), 3u);
  for (std::size_t i = 0; i < padded.size(); ++i) EXPECT_EQ(p[i].filename().string(), padded[i]);
  // The stereo source pairs them in that order.
  auto src = open_stereo_source((dir / "l_*.png").string(), (dir / "r_*.png").string(), 30);
  for (const auto& n : names) {
    const auto f = src->next();
    ASSERT_TRUE(f);
    EXPECT_EQ(fs::path(f->left_name).filename().string(), n);
    EXPECT_EQ(fs::path(f->right_name).filename().string(), right_of(n));
  }
}

// Black-box findings: the same source twice gave silent "rejected_shape" on every frame (zero
// disparity); an empty argument said only "video file not found"; a directory produced a dozen
// OpenCV backend errors before ours; videos of different frame rates were paired frame by frame.
TEST(VideoStereoSource, SameSourceEmptyOrDirectoryArgumentsAreNamedErrors) {
  stereoguide::testing::ScratchDir dir;
  if (!write_video(dir / "l.avi", 2, {64, 48}))
    GTEST_SKIP() << "no MJPG/AVI writer in this OpenCV build";
  auto message = [](const std::string& l, const std::string& r) -> std::string {
    try {
      open_stereo_source(l, r, 30);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_NE(message((dir / "l.avi").string(), (dir / "l.avi").string()).find("same source"),
            std::string::npos);
  EXPECT_NE(message("3", "3").find("same source"), std::string::npos);
  // ... also when spelt two ways.
  EXPECT_NE(message("3", "03").find("same source"), std::string::npos);
  EXPECT_NE(message((dir / "l.avi").string(), (dir / "." / "l.avi").string()).find("same source"),
            std::string::npos);
  ASSERT_TRUE(cv::imwrite((dir / "f_0.png").string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(90))));
  EXPECT_NE(
      message((dir / "f_*.png").string(), (dir / "." / "f_*.png").string()).find("same source"),
      std::string::npos);
  EXPECT_NE(message("", (dir / "l.avi").string()).find("--left"), std::string::npos);
  EXPECT_NE(message(dir.path().string(), (dir / "l.avi").string()).find("is a directory"),
            std::string::npos);
  EXPECT_NE(message("0", "123456789012").find("out of range"), std::string::npos);
  // Same length, different frame rates: the n-th frames are not simultaneous.
  ASSERT_TRUE(write_video(dir / "r15.avi", 2, {64, 48}, 15.0));
  EXPECT_NE(message((dir / "l.avi").string(), (dir / "r15.avi").string()).find("frame rates"),
            std::string::npos);
}

}  // namespace
}  // namespace stereoguide::ball
