#include "stillslam/eval/keypoint_errors.hpp"

#include <gtest/gtest.h>

namespace stillslam {
namespace {

// Object 1: a standing 50 x 100 px person; object 2: one no box covers.
cv::Mat two_objects() {
  cv::Mat truth(480, 640, CV_8U, cv::Scalar(0));
  truth(cv::Rect(100, 100, 50, 100)).setTo(1);
  truth(cv::Rect(400, 300, 50, 50)).setTo(2);
  return truth;
}

TEST(KeypointErrors, FalsePositivesByWhereTheyLie) {
  const cv::Mat truth = two_objects();
  const std::vector<cv::Point2f> rejected = {
      {125, 150},  // on the person: not an error
      {152, 150},  // 3 px right of his outline
      {157, 120},  // 8 px
      {170, 120},  // 21 px
      {300, 50},   // far from everyone
      {125, 215},  // 16 px below his lowest row
      {160, 195},  // beside his lowest rows
  };
  const KeypointErrors errors = explain_keypoint_errors(truth, rejected, {}, {});
  EXPECT_EQ(errors.rim_3px, 1);
  EXPECT_EQ(errors.rim_10px, 1);
  EXPECT_EQ(errors.rim_30px, 1);
  EXPECT_EQ(errors.farther, 1);
  EXPECT_EQ(errors.at_feet, 2);
  EXPECT_EQ(errors.undetected + errors.outside_box + errors.outside_mask + errors.judged_static +
                errors.inside_mask,
            0);
}

TEST(KeypointErrors, MissesByTheStepThatLetThemThrough) {
  const cv::Mat truth = two_objects();
  RejectionRegions regions;
  // A moving box (its mask covers the person's upper part) and a still one (no mask in it).
  regions.boxes = {cv::Rect2f(95, 95, 60, 75), cv::Rect2f(95, 175, 60, 15)};
  regions.moving_mask = cv::Mat(truth.size(), CV_8U, cv::Scalar(0));
  regions.moving_mask(cv::Rect(100, 100, 50, 60)).setTo(255);
  const std::vector<cv::Point2f> kept = {
      {120, 120},  // inside the moving mask
      {120, 165},  // in the moving box, below the mask
      {120, 185},  // in the still box only
      {120, 195},  // below both boxes
      {420, 320},  // on the object no box covers
      {300, 50},   // static: not an error
  };
  const KeypointErrors errors = explain_keypoint_errors(truth, {}, kept, regions);
  EXPECT_EQ(errors.inside_mask, 1);
  EXPECT_EQ(errors.outside_mask, 1);
  EXPECT_EQ(errors.judged_static, 1);
  EXPECT_EQ(errors.outside_box, 1);
  EXPECT_EQ(errors.undetected, 1);
}

TEST(KeypointErrors, SumsFrames) {
  KeypointErrors total;
  KeypointErrors frame;
  frame.rim_3px = 2;
  frame.undetected = 3;
  total += frame;
  total += frame;
  EXPECT_EQ(total.rim_3px, 4);
  EXPECT_EQ(total.undetected, 6);
}

}  // namespace
}  // namespace stillslam
