// Depth-layer masks grown past their boxes: a close person the box cuts, a person cut by the
// image border, two people at different depths overlapping, and the floor the feet stand on.
#include "stillslam/semantics/mask_growth.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "stillslam/semantics/instance_masks.hpp"
#include "support/reference_masks.hpp"

namespace stillslam {
namespace {

using test::full_image_mask;
using test::mask_iou;

constexpr float kGrowthWallDepth = 4.0F;

Detection person_box(const cv::Rect2f& box) {
  Detection person;
  person.class_name = "person";
  person.box = box;
  return person;
}

// Growth and the surface test, off by default, on.
InstanceMaskSettings growing() {
  InstanceMaskSettings settings;
  settings.growth.max_share = 0.25;
  settings.depth.surface_step_relative = 0.03;
  return settings;
}

std::vector<Detection> masked(std::vector<Detection> detections, const cv::Mat& depth,
                              const InstanceMaskSettings& settings = growing()) {
  attach_instance_masks(detections, depth, depth.size(), settings);
  return detections;
}

TEST(MaskGrowth, ACloseTorsoTheBoxCutsIsCoveredToItsOutline) {
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(kGrowthWallDepth));
  cv::Mat truth(480, 640, CV_8U, cv::Scalar(0));
  // Cut by the image bottom (no feet, no floor in view).
  cv::rectangle(truth, cv::Rect(150, 40, 300, 440), cv::Scalar(255), cv::FILLED);
  depth.setTo(0.9F, truth);
  // The detector's box holds the middle of the body only; the arms and shoulders lie beyond it.
  const auto found = masked({person_box({200, 100, 200, 380})}, depth);
  ASSERT_TRUE(found[0].has_mask());
  EXPECT_GT(mask_iou(full_image_mask(found[0], depth.size()), truth), 0.97);
  EXPECT_EQ(found[0].mask_roi, pixel_rect(found[0].box, depth.size())) << "box and mask agree";

  InstanceMaskSettings without = growing();
  without.growth.max_share = 0.0;
  const auto boxed = masked({person_box({200, 100, 200, 380})}, depth, without);
  EXPECT_LT(mask_iou(full_image_mask(boxed[0], depth.size()), truth), 0.6);
}

TEST(MaskGrowth, APersonCutByTheImageBorderIsCoveredUpToTheBorder) {
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(kGrowthWallDepth));
  cv::Mat truth(480, 640, CV_8U, cv::Scalar(0));
  // Half a torso reaching in over the left border, rows 40..300; the box stops short of the
  // border and of the shoulder.
  cv::ellipse(truth, {20, 170}, {110, 130}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
  depth.setTo(1.4F, truth);
  const auto found = masked({person_box({10, 80, 100, 220})}, depth);
  ASSERT_TRUE(found[0].has_mask());
  const cv::Mat mask = full_image_mask(found[0], depth.size());
  // Above the box's floor rows (the lowest 30 %, from row 234) the mask reaches the border.
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(0, 0, 1, 234))),
            cv::countNonZero(truth(cv::Rect(0, 0, 1, 234))));
  EXPECT_EQ(cv::countNonZero(mask & ~truth), 0) << "nothing of the wall";
  EXPECT_GT(mask_iou(mask, truth), 0.9);
}

TEST(MaskGrowth, TwoOverlappingPeopleAtDifferentDepthsKeepTheirOwnPixels) {
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(kGrowthWallDepth));
  cv::Mat far_person(480, 640, CV_8U, cv::Scalar(0));
  cv::Mat near_person(480, 640, CV_8U, cv::Scalar(0));
  cv::rectangle(far_person, cv::Rect(200, 60, 160, 360), cv::Scalar(255), cv::FILLED);
  cv::rectangle(near_person, cv::Rect(300, 40, 180, 400), cv::Scalar(255), cv::FILLED);
  depth.setTo(2.4F, far_person);
  depth.setTo(1.2F, near_person);  // in front: hides the far person's right part
  const cv::Mat far_visible = far_person & ~near_person;
  // Both boxes too small (the detector saw parts of each), overlapping.
  const auto found =
      masked({person_box({220, 100, 110, 300}), person_box({330, 80, 130, 360})}, depth);
  ASSERT_TRUE(found[0].has_mask());
  ASSERT_TRUE(found[1].has_mask());
  const cv::Mat far_mask = full_image_mask(found[0], depth.size());
  const cv::Mat near_mask = full_image_mask(found[1], depth.size());
  EXPECT_EQ(cv::countNonZero(far_mask & near_person), 0) << "the far mask stops at the near one";
  EXPECT_EQ(cv::countNonZero(near_mask & far_visible), 0) << "the near mask stops at its edge";
  EXPECT_GT(mask_iou(far_mask, far_visible), 0.85);
  EXPECT_GT(mask_iou(near_mask, near_person), 0.9);
}

TEST(MaskGrowth, DoesNotSpreadIntoTheFloorBesideTheFeet) {
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(kGrowthWallDepth));
  // A floor rising to meet the person's feet: at the feet's depth where they stand.
  for (int v = 300; v < 480; ++v) {
    depth.row(v).setTo(1.8F - 0.004F * static_cast<float>(v - 420));
  }
  cv::Mat truth(480, 640, CV_8U, cv::Scalar(0));
  cv::rectangle(truth, cv::Rect(270, 60, 100, 360), cv::Scalar(255), cv::FILLED);
  depth.setTo(1.8F, truth);
  const auto found = masked({person_box({260, 50, 120, 375})}, depth);
  ASSERT_TRUE(found[0].has_mask());
  const cv::Mat mask = full_image_mask(found[0], depth.size());
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(0, 340, 240, 140))), 0);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(400, 340, 240, 140))), 0);
}

TEST(DepthLayerMask, StopsAtTheStepToACounterInsideTheDepthBand) {
  // A counter 0.3 m behind the person (inside the layer's +-0.4 m band) fills the box around
  // him; a one-pixel dropout rim around his outline, as Kinect and dynaug leave.
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(kGrowthWallDepth));
  depth(cv::Rect(150, 100, 340, 380)).setTo(2.3F);
  cv::Mat truth(480, 640, CV_8U, cv::Scalar(0));
  cv::rectangle(truth, cv::Rect(280, 60, 80, 360), cv::Scalar(255), cv::FILLED);
  depth.setTo(2.0F, truth);
  cv::Mat rim;
  cv::dilate(truth, rim, cv::Mat());
  depth.setTo(0.0F, rim & ~truth);
  InstanceMaskSettings settings = growing();
  settings.growth.max_share = 0.0;  // the segmentation in the box alone
  const auto found = masked({person_box({240, 50, 160, 380})}, depth, settings);
  ASSERT_TRUE(found[0].has_mask());
  const cv::Mat mask = full_image_mask(found[0], depth.size());
  EXPECT_GT(mask_iou(mask, truth), 0.95);
  // Of what is not the person only the dropout rim (closed into the silhouette) is kept.
  EXPECT_LE(cv::countNonZero(mask & ~truth), cv::countNonZero(rim & ~truth)) << "the counter";

  // Without the step test and the support plane (the defaults) the band takes the counter too.
  settings.depth.surface_step_relative = 0.0;
  const auto banded = masked({person_box({240, 50, 160, 380})}, depth, settings);
  ASSERT_TRUE(banded[0].has_mask());
  EXPECT_GT(cv::countNonZero(full_image_mask(banded[0], depth.size()) & ~truth),
            cv::countNonZero(truth) / 4);

  // The support plane removes it without the step test: the counter is a plane in the box's
  // lowest rows that the person's core is not on (support_plane.hpp).
  settings.depth.support.sigmas = 3.0;
  const auto supported = masked({person_box({240, 50, 160, 380})}, depth, settings);
  ASSERT_TRUE(supported[0].has_mask());
  EXPECT_LE(cv::countNonZero(full_image_mask(supported[0], depth.size()) & ~truth),
            cv::countNonZero(rim & ~truth));
}

TEST(MaskGrowth, LeavesADetectionWithoutAMaskAlone) {
  const cv::Mat depth(100, 100, CV_32F, cv::Scalar(1.0F));
  Detection boxed = person_box({10, 10, 20, 20});
  boxed.mask_roi = pixel_rect(boxed.box, depth.size());
  const InstanceMaskSettings settings = growing();
  grow_mask_past_box(boxed, depth, settings.growth, settings.depth.surface_step_relative,
                     settings.depth.floor_rows_fraction);
  EXPECT_FALSE(boxed.has_mask());
  EXPECT_EQ(boxed.box, cv::Rect2f(10, 10, 20, 20));
}

}  // namespace
}  // namespace stillslam
