// Stereo video input (issue 5 "bad input"): two video files of different lengths or frame sizes
// are errors naming the files, never a silently truncated or mismatched stream.
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "stereoguide/ball/video_stereo_source.hpp"
#include "stereoguide/core/error.hpp"
#include "support/test_support.hpp"

namespace stereoguide::ball {
namespace {

namespace fs = std::filesystem;

// Writes `frames` MJPG frames of `size` (a moving disc); false if this OpenCV cannot write AVI.
bool write_video(const fs::path& path, int frames, cv::Size size) {
  cv::VideoWriter w(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, size);
  if (!w.isOpened()) return false;
  for (int k = 0; k < frames; ++k) {
    cv::Mat img(size, CV_8UC3, cv::Scalar(120, 130, 140));
    cv::circle(img, {size.width / 2 + 5 * k, size.height / 2}, size.height / 10, cv::Scalar(20, 20, 200), cv::FILLED);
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
  EXPECT_THROW(open_stereo_source((dir / "none_l.avi").string(), (dir / "none_r.avi").string(), 30), Error);
}

}  // namespace
}  // namespace stereoguide::ball
