#include "stereoguide/core/result.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "stereoguide/core/angles.hpp"

namespace stereoguide {
namespace {

enum class ParseFailure { empty, not_a_number };

Result<int, ParseFailure> parse_digit(const std::string& text) {
  if (text.empty()) return Failure{ParseFailure::empty, "no text"};
  if (text.size() != 1 || text[0] < '0' || text[0] > '9')
    return Failure{ParseFailure::not_a_number, "'" + text + "' is not a digit"};
  return text[0] - '0';
}

TEST(Result, HoldsTheValueOrTheFailureWithItsReasonAndMessage) {
  const auto seven = parse_digit("7");
  ASSERT_TRUE(seven.ok());
  EXPECT_EQ(seven.value(), 7);
  EXPECT_EQ(*seven, 7);
  EXPECT_EQ(seven.to_optional(), std::optional<int>(7));

  const auto none = parse_digit("");
  ASSERT_FALSE(none);
  EXPECT_EQ(none.reason(), ParseFailure::empty);
  EXPECT_EQ(none.message(), "no text");
  EXPECT_EQ(none.value_or(-1), -1);
  EXPECT_EQ(none.to_optional(), std::nullopt);

  const auto word = parse_digit("x");
  EXPECT_EQ(word.reason(), ParseFailure::not_a_number);
  EXPECT_EQ(word.message(), "'x' is not a digit");
}

TEST(Result, DefaultReasonsAreTheCoreKindsAndMoveOnlyValuesWork) {
  Result<std::unique_ptr<int>> owned = std::make_unique<int>(3);
  ASSERT_TRUE(owned);
  std::unique_ptr<int> taken = std::move(owned).value();
  EXPECT_EQ(*taken, 3);

  const Result<double> empty = Failure{FailureKind::empty_sample, "no trial converged"};
  EXPECT_EQ(empty.reason(), FailureKind::empty_sample);
  EXPECT_STREQ(to_string(empty.reason()), "empty sample");
}

TEST(ResultDeathTest, ReadingTheValueOfAFailureIsAProgrammingError) {
  const Result<int> failed = Failure{FailureKind::not_found, "nothing"};
  EXPECT_DEATH((void)failed.value(), "precondition");
  const Result<int> fine = 1;
  EXPECT_DEATH((void)fine.failure(), "precondition");
}

TEST(Angles, DegreesAndRadiansRoundTrip) {
  EXPECT_DOUBLE_EQ(to_radians(180), kPi);
  EXPECT_DOUBLE_EQ(to_degrees(kPi / 2), 90);
  EXPECT_DOUBLE_EQ(30 * kDeg, to_radians(30));
}

}  // namespace
}  // namespace stereoguide
