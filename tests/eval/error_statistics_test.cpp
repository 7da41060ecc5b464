#include "stillslam/eval/error_statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

TEST(ErrorStatistics, EvenCountUsesTheMeanOfTheTwoMiddleValues) {
  const std::vector<double> errors{4.0, 1.0, 3.0, 2.0};
  const ErrorStatistics s = compute_error_statistics(errors);
  EXPECT_EQ(s.pairs, 4U);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population std (numpy ddof = 0)
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
}

TEST(ErrorStatistics, OddCountUsesTheMiddleValue) {
  const std::vector<double> errors{3.0, 10.0, 1.0};
  const ErrorStatistics s = compute_error_statistics(errors);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_DOUBLE_EQ(s.mean, 14.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(110.0 / 3.0));
  const double m = 14.0 / 3.0;
  EXPECT_DOUBLE_EQ(s.std,
                   std::sqrt(((3 - m) * (3 - m) + (10 - m) * (10 - m) + (1 - m) * (1 - m)) / 3));
}

TEST(ErrorStatistics, SingleValueHasZeroSpread) {
  const std::vector<double> errors{0.25};
  const ErrorStatistics s = compute_error_statistics(errors);
  EXPECT_EQ(s.pairs, 1U);
  EXPECT_DOUBLE_EQ(s.rmse, 0.25);
  EXPECT_DOUBLE_EQ(s.median, 0.25);
  EXPECT_DOUBLE_EQ(s.std, 0.0);
}

TEST(ErrorStatistics, EmptySeriesIsAnError) {
  EXPECT_THROW(compute_error_statistics(std::vector<double>{}), Error);
}

}  // namespace
}  // namespace stillslam
