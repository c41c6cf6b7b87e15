#include "stereoguide/core/natural_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace stereoguide {
namespace {

TEST(NaturalOrder, NumbersCompareByValueAndTheRestAsText) {
  EXPECT_TRUE(natural_less("l_2.png", "l_10.png"));
  EXPECT_FALSE(natural_less("l_10.png", "l_2.png"));
  EXPECT_TRUE(natural_less("a/img10.png", "b/img2.png"));  // the directory decides first
  EXPECT_TRUE(natural_less("left9", "left10"));
  EXPECT_TRUE(natural_less("img", "img1"));
  // Leading zeros do not change the value; the tie is broken by the text, consistently.
  EXPECT_NE(natural_less("l_01", "l_1"), natural_less("l_1", "l_01"));
  // Digit runs longer than any integer type still compare by value.
  EXPECT_TRUE(natural_less("f99999999999999999999", "f100000000000000000000"));
  EXPECT_FALSE(natural_less("x", "x"));
}

TEST(NaturalOrder, SortsUnpaddedFrameNumbersAsAPersonCounts) {
  std::vector<std::string> names;
  for (int i = 14; i >= 0; --i) names.push_back("r_" + std::to_string(i) + ".png");
  std::sort(names.begin(), names.end(),
            [](const std::string& a, const std::string& b) { return natural_less(a, b); });
  for (int i = 0; i < 15; ++i)
    EXPECT_EQ(names[static_cast<std::size_t>(i)], "r_" + std::to_string(i) + ".png");
}

}  // namespace
}  // namespace stereoguide
