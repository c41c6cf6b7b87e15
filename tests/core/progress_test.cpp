#include "stereoguide/core/progress.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <thread>
#include <vector>

namespace stereoguide {
namespace {

TEST(ProgressBar, DrawsCountAndFinishesTheLine) {
  std::ostringstream out;
  {
    ProgressBar bar("trials", 4, true, &out);
    bar.tick();
    EXPECT_NE(bar.line().find("1/4"), std::string::npos) << bar.line();
    EXPECT_NE(bar.line().find("ETA"), std::string::npos) << bar.line();
    bar.tick(3);
    EXPECT_NE(bar.line().find("4/4  done in"), std::string::npos) << bar.line();
  }
  const std::string text = out.str();
  EXPECT_EQ(text.front(), '\r');
  EXPECT_EQ(text.back(), '\n');  // the destructor ends the redrawn line
}

TEST(ProgressBar, QuietWhenDisabled) {
  std::ostringstream out;
  {
    ProgressBar bar("trials", 3, false, &out);
    bar.tick(3);
  }
  EXPECT_TRUE(out.str().empty());
}

TEST(ProgressBar, CountsNeverExceedTotalOrGoBackwards) {
  std::ostringstream out;
  ProgressBar bar("x", 10, true, &out);
  auto callback = bar.callback();
  callback(7, 10);
  callback(5, 10);  // a late report from another thread
  EXPECT_NE(bar.line().find("7/10"), std::string::npos) << bar.line();
  bar.tick(100);
  EXPECT_NE(bar.line().find("10/10"), std::string::npos) << bar.line();
}

TEST(ProgressBar, ThreadSafeTicks) {
  std::ostringstream out;
  ProgressBar bar("x", 4000, true, &out);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&bar] {
      for (int i = 0; i < 1000; ++i) bar.tick();
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_NE(bar.line().find("4000/4000"), std::string::npos) << bar.line();
}

TEST(FormatDuration, ReadableUnits) {
  EXPECT_EQ(format_duration(0.42), "0.4 s");
  EXPECT_EQ(format_duration(12.4), "12 s");
  EXPECT_EQ(format_duration(65), "1 min 05 s");
  EXPECT_EQ(format_duration(-1), "?");
}

}  // namespace
}  // namespace stereoguide
