// The frame-source layer on files the tests write: image globs, two MJPG videos, one side-by-side
// video, an EuRoC recording paired by timestamp; and the fault cases (a corrupt frame is an error
// item and the stream goes on; different frame rates refused; different lengths stop at the
// shorter; an odd or rig-mismatched side-by-side frame is an error).
#include "stereoguide/stream/pair_stream.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "stereoguide/core/error.hpp"
#include "stereoguide/core/output_files.hpp"
#include "stereoguide/stream/euroc_recording.hpp"
#include "stereoguide/stream/stereo_split.hpp"
#include "stereoguide/stream/stream_runner.hpp"
#include "support/test_support.hpp"

namespace stereoguide::stream {
namespace {

namespace fs = std::filesystem;
using stereoguide::testing::ScratchDir;

const cv::Size kSize{64, 48};

// A frame whose mean grey level encodes (k, side): the test can tell which frame it got.
cv::Mat frame_image(int k, int side, cv::Size size = kSize) {
  return cv::Mat(size, CV_8UC3, cv::Scalar::all(20 + 10 * k + 100 * side));
}

int frame_of(const cv::Mat& image, int side) {
  return static_cast<int>(std::lround((cv::mean(image)[0] - 20 - 100 * side) / 10));
}

bool write_video(const fs::path& path, int frames, cv::Size size, double fps, int side) {
  cv::VideoWriter w(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, size);
  if (!w.isOpened()) return false;
  for (int k = 0; k < frames; ++k) w.write(frame_image(k, side, size));
  return true;
}

std::vector<StreamPair> read_all(PairStream& s) {
  std::vector<StreamPair> out;
  while (auto p = s.next()) out.push_back(std::move(*p));
  return out;
}

TEST(PairStream, ImageGlobsPairInNaturalOrder) {
  ScratchDir dir;
  for (int k : {0, 1, 2, 10})  // l_10 after l_2: natural order, not lexicographic
    for (int side : {0, 1})
      cv::imwrite((dir / ((side ? "r_" : "l_") + std::to_string(k) + ".png")).string(),
                  frame_image(k == 10 ? 3 : k, side));
  auto s = open_pair_stream({.left = (dir / "l_*.png").string(),
                             .right = (dir / "r_*.png").string(),
                             .image_size = kSize});
  ASSERT_EQ(s->size(), 4);
  const auto pairs = read_all(*s);
  ASSERT_EQ(pairs.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(pairs[k].frame, k);
    EXPECT_FALSE(pairs[k].t_s);  // an image sequence has no timestamps
    ASSERT_TRUE(pairs[k].images) << pairs[k].images.message();
    EXPECT_EQ(frame_of(pairs[k].images->left, 0), k);
    EXPECT_EQ(frame_of(pairs[k].images->right, 1), k);
  }
}

TEST(PairStream, CorruptImageIsAnErrorItemAndTheStreamGoesOn) {
  ScratchDir dir;
  for (int k = 0; k < 3; ++k)
    for (int side : {0, 1})
      cv::imwrite((dir / ((side ? "r_" : "l_") + std::to_string(k) + ".png")).string(),
                  frame_image(k, side));
  std::ofstream(dir / "l_1.png", std::ios::trunc) << "not a png";
  auto s =
      open_pair_stream({.left = (dir / "l_*.png").string(), .right = (dir / "r_*.png").string()});
  const auto pairs = read_all(*s);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_TRUE(pairs[0].images);
  ASSERT_FALSE(pairs[1].images);
  EXPECT_EQ(pairs[1].images.reason(), PairFault::unreadable);
  EXPECT_NE(pairs[1].images.message().find("l_1.png"), std::string::npos);
  ASSERT_TRUE(pairs[2].images);
  EXPECT_EQ(frame_of(pairs[2].images->left, 0), 2);  // no shift after the bad frame
}

TEST(PairStream, RigSizeMismatchIsAnErrorItem) {
  ScratchDir dir;
  cv::imwrite((dir / "l_0.png").string(), frame_image(0, 0));
  cv::imwrite((dir / "r_0.png").string(), frame_image(0, 1));
  auto s = open_pair_stream({.left = (dir / "l_*.png").string(),
                             .right = (dir / "r_*.png").string(),
                             .image_size = cv::Size(640, 480)});
  const auto pair = s->next();
  ASSERT_TRUE(pair);
  ASSERT_FALSE(pair->images);
  EXPECT_EQ(pair->images.reason(), PairFault::size_mismatch);
  EXPECT_NE(pair->images.message().find("640x480"), std::string::npos);
}

TEST(PairStream, SourceOptionsAreCheckedBeforeReading) {
  ScratchDir dir;
  EXPECT_THROW(open_pair_stream({}), Error);
  EXPECT_THROW(open_pair_stream({.left = "a.avi", .stereo = "b.avi"}), Error);
  EXPECT_THROW(open_pair_stream({.left = (dir / "l_*.png").string(), .right = "1"}), Error);
  EXPECT_THROW(open_pair_stream({.left = (dir / "none_*.png").string(),
                                 .right = (dir / "none2_*.png").string()}),
               Error);
  EXPECT_THROW(open_pair_stream({.recording = (dir / "missing").string()}), Error);
  EXPECT_THROW(parse_stereo_layout("left-right"), Error);
  EXPECT_EQ(parse_stereo_layout("top-bottom"), StereoLayout::top_bottom);
  EXPECT_TRUE(is_single_pair({.left = "l.png", .right = "r.png"}));
  EXPECT_FALSE(is_single_pair({.left = "l_*.png", .right = "r_*.png"}));
  EXPECT_FALSE(is_single_pair({.left = "l.avi", .right = "r.avi"}));
}

TEST(PairStream, TwoVideosGiveSimultaneousPairsWithTimestamps) {
  ScratchDir dir;
  if (!write_video(dir / "l.avi", 4, kSize, 20, 0) || !write_video(dir / "r.avi", 4, kSize, 20, 1))
    GTEST_SKIP() << "no MJPG writer in this OpenCV build";
  auto s = open_pair_stream(
      {.left = (dir / "l.avi").string(), .right = (dir / "r.avi").string(), .image_size = kSize});
  const auto pairs = read_all(*s);
  ASSERT_EQ(pairs.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(pairs[k].images) << pairs[k].images.message();
    ASSERT_TRUE(pairs[k].t_s);
    EXPECT_NEAR(*pairs[k].t_s, k / 20.0, 1e-9);
    EXPECT_EQ(frame_of(pairs[k].images->left, 0), k);
    EXPECT_EQ(frame_of(pairs[k].images->right, 1), k);
  }
  EXPECT_TRUE(s->notes().empty());
}

TEST(PairStream, VideosOfDifferentLengthStopAtTheShorterWithANote) {
  ScratchDir dir;
  if (!write_video(dir / "l.avi", 5, kSize, 30, 0) || !write_video(dir / "r.avi", 3, kSize, 30, 1))
    GTEST_SKIP() << "no MJPG writer in this OpenCV build";
  auto s = open_pair_stream({.left = (dir / "l.avi").string(), .right = (dir / "r.avi").string()});
  EXPECT_EQ(read_all(*s).size(), 3u);
  ASSERT_EQ(s->notes().size(), 1u);
  EXPECT_NE(s->notes()[0].find("5 vs 3"), std::string::npos) << s->notes()[0];
}

TEST(PairStream, VideosOfDifferentFrameRatesAreRefused) {
  ScratchDir dir;
  if (!write_video(dir / "l.avi", 3, kSize, 30, 0) || !write_video(dir / "r.avi", 3, kSize, 15, 1))
    GTEST_SKIP() << "no MJPG writer in this OpenCV build";
  try {
    open_pair_stream({.left = (dir / "l.avi").string(), .right = (dir / "r.avi").string()});
    FAIL() << "different frame rates accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame rates"), std::string::npos) << e.what();
  }
}

TEST(PairStream, SideBySideAndTopBottomVideosSplitIntoTheTwoViews) {
  ScratchDir dir;
  for (const auto layout : {StereoLayout::side_by_side, StereoLayout::top_bottom}) {
    const bool sbs = layout == StereoLayout::side_by_side;
    const fs::path path = dir / (sbs ? "sbs.avi" : "tb.avi");
    const cv::Size combined =
        sbs ? cv::Size(2 * kSize.width, kSize.height) : cv::Size(kSize.width, 2 * kSize.height);
    cv::VideoWriter w(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, combined);
    if (!w.isOpened()) GTEST_SKIP() << "no MJPG writer in this OpenCV build";
    for (int k = 0; k < 3; ++k) {
      cv::Mat both;
      if (sbs)
        cv::hconcat(frame_image(k, 0), frame_image(k, 1), both);
      else
        cv::vconcat(frame_image(k, 0), frame_image(k, 1), both);
      w.write(both);
    }
    w.release();
    auto s = open_pair_stream({.stereo = path.string(), .layout = layout, .image_size = kSize});
    const auto pairs = read_all(*s);
    ASSERT_EQ(pairs.size(), 3u);
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(pairs[k].images) << pairs[k].images.message();
      EXPECT_EQ(pairs[k].images->left.size(), kSize);
      EXPECT_EQ(frame_of(pairs[k].images->left, 0), k);
      EXPECT_EQ(frame_of(pairs[k].images->right, 1), k);
    }
    // The wrong rig: each half is 64x48, not 32x48.
    auto wrong = open_pair_stream(
        {.stereo = path.string(), .layout = layout, .image_size = cv::Size(32, 48)});
    EXPECT_THROW(wrong->next(), Error);
  }
}

TEST(StereoSplit, OddWidthIsAClearError) {
  const cv::Mat odd(48, 129, CV_8UC3, cv::Scalar::all(0));
  try {
    split_stereo_frame(odd, StereoLayout::side_by_side, std::nullopt, "cam");
    FAIL() << "odd width accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("odd"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(split_stereo_frame(odd, StereoLayout::top_bottom, std::nullopt, "cam"));
  EXPECT_THROW(
      split_stereo_frame(cv::Mat(47, 64, CV_8UC3), StereoLayout::top_bottom, std::nullopt, "cam"),
      Error);
}

TEST(EurocRecording, PairsByTimestampAndCountsTheUnmatched) {
  // Left at 0, 100, 200, 300, 400 ms; right misses 200 and has an extra at 250, and 301 jitters.
  const std::int64_t ms = 1'000'000;
  const std::vector<std::int64_t> l{0, 100 * ms, 200 * ms, 300 * ms, 400 * ms};
  const std::vector<std::int64_t> r{0, 100 * ms, 250 * ms, 301 * ms, 400 * ms};
  const auto p = pair_by_timestamp(l, r, 5 * ms);
  const std::vector<std::pair<std::size_t, std::size_t>> expected{{0, 0}, {1, 1}, {3, 3}, {4, 4}};
  EXPECT_EQ(p.pairs, expected);
  EXPECT_EQ(p.unmatched_left, 1);
  EXPECT_EQ(p.unmatched_right, 1);
  EXPECT_EQ(pair_by_timestamp(l, r, 0).pairs.size(), 3u);  // 301 ms no longer pairs with 300
}

// Writes an EuRoC recording; `skip_right` frames are missing on the right.
void write_recording(const fs::path& dir, int frames, const std::vector<int>& skip_right) {
  for (int side : {0, 1}) {
    const fs::path cam = dir / (side ? "cam1" : "cam0");
    fs::create_directories(cam / "data");
    std::vector<std::pair<std::int64_t, std::string>> listed;
    for (int k = 0; k < frames; ++k) {
      if (side == 1 && std::count(skip_right.begin(), skip_right.end(), k)) continue;
      // 1.4e18 ns, as real EuRoC stamps; the right camera 1 ms late (within the tolerance).
      const std::int64_t t = 1'403'636'579'763'555'584 + k * 50'000'000LL + side * 1'000'000;
      const std::string name = std::to_string(t) + ".png";
      cv::imwrite((cam / "data" / name).string(), frame_image(k, side));
      listed.emplace_back(t, name);
    }
    std::ofstream(cam / "data.csv") << euroc_csv_text(listed);
  }
}

TEST(EurocRecording, StreamPairsMatchingTimestampsNeverShifted) {
  ScratchDir dir;
  write_recording(dir.path(), 5, {2});
  auto s = open_pair_stream({.recording = dir.path().string(), .image_size = kSize});
  const auto pairs = read_all(*s);
  ASSERT_EQ(pairs.size(), 4u);
  const std::vector<int> expected{0, 1, 3, 4};
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    ASSERT_TRUE(pairs[i].images) << pairs[i].images.message();
    EXPECT_EQ(frame_of(pairs[i].images->left, 0), expected[i]);
    EXPECT_EQ(frame_of(pairs[i].images->right, 1), expected[i]);
    ASSERT_TRUE(pairs[i].t_s);
    EXPECT_NEAR(*pairs[i].t_s, 1'403'636'579.763555584 + expected[i] * 0.05, 1e-6);
  }
  ASSERT_EQ(s->notes().size(), 1u);
  EXPECT_NE(s->notes()[0].find("1 left and 0 right"), std::string::npos) << s->notes()[0];
}

TEST(EurocRecording, WriterRoundTripsThroughTheStream) {
  ScratchDir dir;
  {
    OutputFiles outputs;
    EurocRecordingWriter writer(outputs, dir / "rec", "--out");
    for (int k = 0; k < 3; ++k)
      writer.add_pair(1'000 + k * 33'333'333LL, frame_image(k, 0), frame_image(k, 1));
    writer.finish();
    outputs.commit();
  }
  auto s = open_pair_stream({.recording = (dir / "rec").string(), .image_size = kSize});
  const auto pairs = read_all(*s);
  ASSERT_EQ(pairs.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(pairs[k].images) << pairs[k].images.message();
    EXPECT_EQ(frame_of(pairs[k].images->left, 0), k);
    EXPECT_EQ(frame_of(pairs[k].images->right, 1), k);
    EXPECT_NEAR(*pairs[k].t_s, (1'000 + k * 33'333'333LL) / 1e9, 1e-12);
  }
  EXPECT_TRUE(s->notes().empty());
  // A writer whose command fails before commit leaves nothing behind.
  {
    OutputFiles outputs;
    EurocRecordingWriter writer(outputs, dir / "failed", "--out");
    writer.add_pair(0, frame_image(0, 0), frame_image(0, 1));
  }
  EXPECT_FALSE(fs::exists(dir / "failed"));
}

TEST(EurocRecording, MalformedCsvNamesTheLine) {
  ScratchDir dir;
  write_recording(dir.path(), 2, {});
  std::ofstream(dir / "cam1/data.csv", std::ios::trunc)
      << "#timestamp [ns],filename\n123,a.png\nabc,b.png\n";
  try {
    open_pair_stream({.recording = dir.path().string()});
    FAIL() << "malformed data.csv accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("data.csv:3"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "cam1/data.csv", std::ios::trunc) << "1,../../etc/passwd\n";
  EXPECT_THROW(open_pair_stream({.recording = dir.path().string()}), Error);
}

TEST(StreamRunner, EveryMaxFramesAndSummary) {
  ScratchDir dir;
  for (int k = 0; k < 6; ++k)
    for (int side : {0, 1})
      cv::imwrite((dir / ((side ? "r_" : "l_") + std::to_string(k) + ".png")).string(),
                  frame_image(k, side));
  auto s =
      open_pair_stream({.left = (dir / "l_*.png").string(), .right = (dir / "r_*.png").string()});
  std::vector<int> seen;
  const auto summary = run_stream(*s, {.every = 2, .max_frames = 2}, [&](const StreamPair& p) {
    seen.push_back(p.frame);
    return PairOutcome{.detection = p.frame == 0};
  });
  EXPECT_EQ(seen, (std::vector<int>{0, 2}));
  EXPECT_EQ(summary.read, 3);
  EXPECT_EQ(summary.processed, 2);
  EXPECT_EQ(summary.used, 2);
  EXPECT_EQ(summary.with_detection, 1);
  EXPECT_EQ(summary.latency_ms.size(), 2u);
  EXPECT_NE(summary_text(summary).find("latency p50"), std::string::npos);
  std::atomic<bool> stop{true};
  auto again =
      open_pair_stream({.left = (dir / "l_*.png").string(), .right = (dir / "r_*.png").string()});
  const auto stopped =
      run_stream(*again, {.stop = &stop}, [](const StreamPair&) { return PairOutcome{}; });
  EXPECT_EQ(stopped.read, 0);
  EXPECT_TRUE(stopped.stopped);
}

TEST(StreamRunner, Percentile) {
  EXPECT_FALSE(percentile({}, 50));
  EXPECT_DOUBLE_EQ(*percentile({3, 1, 2}, 50), 2.0);
  EXPECT_DOUBLE_EQ(*percentile({1, 2, 3, 4}, 100), 4.0);
  EXPECT_DOUBLE_EQ(*percentile({0, 10}, 95), 9.5);
}

}  // namespace
}  // namespace stereoguide::stream
