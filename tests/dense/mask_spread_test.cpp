// The dense step's spread of a dynamic mask over the rest of the person: over what continues
// the masked surface in depth, never across the jump to what is behind, and no farther than
// its radius into a still surface that touches the person.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "stillslam/dense/mask_spread.hpp"

namespace stillslam {
namespace {

constexpr float kSpreadWallDepth = 3.0F;
constexpr float kPerson = 2.0F;
const cv::Rect kBody(40, 20, 20, 60);  // the person, in front of the wall

cv::Mat wall_with_person() {
  cv::Mat depth(120, 100, CV_32FC1, cv::Scalar(kSpreadWallDepth));
  depth(kBody).setTo(kPerson);
  return depth;
}

int set_in(const cv::Mat& mask, const cv::Rect& area) {
  return cv::countNonZero(mask(area));
}

TEST(MaskSpread, CoversTheRestOfThePersonAndNotTheWallBehind) {
  const cv::Mat depth = wall_with_person();
  cv::Mat mask(depth.size(), CV_8UC1, cv::Scalar(0));
  // The upper body, drawn 2 px wider than the person (tracking's margin): on the wall there.
  mask(cv::Rect(38, 18, 24, 37)).setTo(255);
  const cv::Mat spread = spread_mask(mask, depth, MaskSpreadSettings{});
  EXPECT_EQ(set_in(spread, kBody), kBody.area());  // the legs too (25 rows < the radius)
  // Nothing of the wall beyond what the mask itself covered.
  EXPECT_EQ(cv::countNonZero(spread) - kBody.area(), cv::countNonZero(mask) - 20 * 35);
}

TEST(MaskSpread, StopsWithinItsRadiusOnAFloorThatTouchesTheFeet) {
  cv::Mat depth = wall_with_person();
  // A floor from the feet down, nearer a row at a time (0.5 % of the depth: one surface).
  for (int v = kBody.br().y; v < depth.rows; ++v) {
    depth.row(v).setTo(kPerson * static_cast<float>(std::pow(0.995, v - kBody.br().y + 1)));
  }
  cv::Mat mask(depth.size(), CV_8UC1, cv::Scalar(0));
  mask(kBody).setTo(255);
  MaskSpreadSettings settings;
  settings.radius_px = 10;
  const cv::Mat spread = spread_mask(mask, depth, settings);
  const cv::Rect floor(0, kBody.br().y, depth.cols, depth.rows - kBody.br().y);
  EXPECT_GT(set_in(spread, floor), 0);  // it did reach the floor ...
  // ... but no pixel more than 10 steps (4-connected) from the body.
  for (int v = floor.y; v < floor.br().y; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const int steps = (v - kBody.br().y + 1) + std::max({0, kBody.x - u, u - (kBody.br().x - 1)});
      if (steps > settings.radius_px) {
        ASSERT_EQ(spread.at<std::uint8_t>(v, u), 0) << u << ", " << v;
      }
    }
  }
  EXPECT_EQ(set_in(spread, cv::Rect(0, 0, depth.cols, kBody.br().y)), kBody.area());  // no wall
}

TEST(MaskSpread, ABoxMostlyOnTheWallSeedsOnlyFromThePerson) {
  const cv::Mat depth = wall_with_person();
  cv::Mat mask(depth.size(), CV_8UC1, cv::Scalar(0));
  // A box 2.5 times the person's width: 60 % of it is the wall behind them.
  const cv::Rect box(25, 20, 50, 40);
  mask(box).setTo(255);
  const cv::Mat spread = spread_mask(mask, depth, MaskSpreadSettings{});
  EXPECT_EQ(set_in(spread, kBody), kBody.area());
  EXPECT_EQ(cv::countNonZero(spread), box.area() + 20 * 20);  // the box and the legs
}

TEST(MaskSpread, OffOrWithoutAMaskItChangesNothing) {
  const cv::Mat depth = wall_with_person();
  cv::Mat mask(depth.size(), CV_8UC1, cv::Scalar(0));
  EXPECT_EQ(cv::countNonZero(spread_mask(mask, depth, MaskSpreadSettings{})), 0);
  mask(cv::Rect(40, 20, 10, 10)).setTo(255);
  MaskSpreadSettings off;
  off.enabled = false;
  EXPECT_EQ(cv::countNonZero(spread_mask(mask, depth, off)), 100);
}

}  // namespace
}  // namespace stillslam
