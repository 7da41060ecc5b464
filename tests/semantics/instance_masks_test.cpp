// Depth-layer instance masks and the eq. 4 fusion, on a synthetic scene and on the real TUM
// walking_xyz frame (two people), against the people's hand-checked masks
// (support/reference_masks.hpp); a person half hidden in another's box as a layer of its own.
#include "stillslam/semantics/instance_masks.hpp"

#include <filesystem>
#include <iostream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/semantics/class_policy.hpp"
#include "stillslam/semantics/object_detector.hpp"
#include "support/reference_masks.hpp"
#include "support/shared_data.hpp"

namespace stillslam {
namespace {

namespace fs = std::filesystem;

using test::full_image_mask;
using test::mask_iou;

TEST(DepthLayerMask, SeparatesAPersonFromTheWallBehindHim) {
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(4.0F));  // wall
  cv::Mat truth(480, 640, CV_8U, cv::Scalar(0));
  cv::ellipse(truth, {320, 260}, {60, 170}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
  depth.setTo(2.0F, truth);                     // the person, 2 m away
  depth(cv::Rect(300, 200, 4, 4)).setTo(0.0F);  // a hole in his depth
  Detection person;
  person.class_name = "person";
  person.box = cv::Rect2f(250, 80, 140, 360);
  std::vector<Detection> detections{person};
  attach_instance_masks(detections, depth, depth.size(), InstanceMaskSettings{});
  ASSERT_TRUE(detections[0].has_mask());
  EXPECT_GT(mask_iou(full_image_mask(detections[0], depth.size()), truth), 0.97);
  EXPECT_EQ(detections.size(), 1U);  // the wall is the background, not a hidden layer
}

TEST(HiddenLayer, APersonHalfHiddenInTheSameBoxBecomesADetectionOfItsOwn) {
  // One box over two people: the nearer at 1 m on the right, the other at 2 m on the left,
  // partly behind him; a wall at 4 m.
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(4.0F));
  cv::Mat far_person(480, 640, CV_8U, cv::Scalar(0));
  cv::ellipse(far_person, {250, 250}, {70, 190}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
  cv::Mat near_person(480, 640, CV_8U, cv::Scalar(0));
  cv::ellipse(near_person, {360, 250}, {90, 220}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
  depth.setTo(2.0F, far_person);
  depth.setTo(1.0F, near_person);
  const cv::Mat far_visible = far_person & ~near_person;
  Detection both;
  both.class_name = "person";
  both.box = cv::Rect2f(170, 20, 290, 450);

  std::vector<Detection> detections{both};
  attach_instance_masks(detections, depth, depth.size(), InstanceMaskSettings{});
  ASSERT_EQ(detections.size(), 2U);
  ASSERT_TRUE(detections[0].has_mask());
  EXPECT_GT(mask_iou(full_image_mask(detections[0], depth.size()), near_person & 255), 0.95);
  const Detection& hidden = detections[1];
  EXPECT_EQ(hidden.class_name, kHiddenLayerClass);
  ASSERT_TRUE(hidden.has_mask());
  EXPECT_GT(mask_iou(full_image_mask(hidden, depth.size()), far_visible), 0.9);
  // Its region is judged by the epipolar test, as a chair's is.
  EXPECT_EQ(ClassPolicy::ypl().lookup(kHiddenLayerClass).category,
            MotionCategory::potentially_dynamic);

  // Off: the person's mask only.
  InstanceMaskSettings off;
  off.depth.hidden.enabled = false;
  std::vector<Detection> without{both};
  attach_instance_masks(without, depth, depth.size(), off);
  EXPECT_EQ(without.size(), 1U);

  // A layer too short for a person (a table top's edge behind him) is not one.
  cv::Mat low = cv::Mat(480, 640, CV_32F, cv::Scalar(4.0F));
  low(cv::Rect(170, 400, 290, 70)).setTo(2.0F);
  low.setTo(1.0F, near_person);
  std::vector<Detection> with_table{both};
  attach_instance_masks(with_table, low, low.size(), InstanceMaskSettings{});
  EXPECT_EQ(with_table.size(), 1U);
}

cv::Mat seated_person_with_chair_base_mask(const InstanceMaskSettings& settings) {
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(5.0F));  // far wall
  cv::Mat person(480, 640, CV_8U, cv::Scalar(0));
  cv::rectangle(person, cv::Rect(265, 80, 110, 300), cv::Scalar(255), cv::FILLED);  // body, legs
  cv::rectangle(person, cv::Rect(375, 365, 25, 15), cv::Scalar(255), cv::FILLED);   // a foot
  depth.setTo(2.0F, person);
  // A chair's star base at the person's depth under the feet, 14 rows tall, across the box.
  depth(cv::Rect(100, 378, 390, 14)).setTo(2.0F);
  Detection detection;
  detection.class_name = "person";
  detection.box = cv::Rect2f(100, 75, 390, 325);
  std::vector<Detection> detections{detection};
  attach_instance_masks(detections, depth, depth.size(), settings);
  return detections[0].has_mask() ? full_image_mask(detections[0], depth.size()) : cv::Mat();
}

TEST(DepthLayerMask, DropsAChairBaseSpreadAtTheFeetButKeepsAFootSteppingForward) {
  const cv::Mat mask = seated_person_with_chair_base_mask(InstanceMaskSettings{});
  ASSERT_FALSE(mask.empty());
  // The base's rows clear of the depth jumps above and below it (the floor-slope test takes
  // those), left of the legs: the piece spreading over more than 40 % of the box.
  const cv::Rect base_left(100, 382, 160, 6);
  EXPECT_EQ(cv::countNonZero(mask(base_left)), 0);
  // The foot standing on the base is kept, below its top rows (the floor-slope test takes rows
  // within 3 of a jump to the far wall, as at the base's edges).
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(377, 368, 20, 8))), 160) << "the foot";
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(280, 200, 80, 100))), 8000) << "the body";

  // Without the strip step the base stays in the person's mask.
  InstanceMaskSettings without;
  without.depth.floor_min_vertical_run = 0.0;
  const cv::Mat kept = seated_person_with_chair_base_mask(without);
  ASSERT_FALSE(kept.empty());
  EXPECT_GT(cv::countNonZero(kept(base_left)), 500);
}

TEST(MaskFusion, KeepsTheBoxWhenTheSegmentationCoversTooLittleOfIt) {
  Detection detection;
  detection.box = cv::Rect2f(0, 0, 100, 100);
  cv::Mat small(100, 100, CV_8U, cv::Scalar(0));
  small(cv::Rect(0, 0, 40, 50)).setTo(255);  // s_o = 0.2 <= t_o = 0.25: the box
  fuse_instance_mask(detection, small, {640, 480}, MaskFusionSettings{});
  EXPECT_FALSE(detection.has_mask());
  EXPECT_EQ(mask_area(detection), 10000);
  cv::Mat large(100, 100, CV_8U, cv::Scalar(0));
  large(cv::Rect(0, 0, 60, 50)).setTo(255);  // s_o = 0.3 > 0.25: the segmentation
  fuse_instance_mask(detection, large, {640, 480}, MaskFusionSettings{});
  EXPECT_TRUE(detection.has_mask());
  EXPECT_EQ(mask_area(detection), 3000);
}

TEST(DepthLayerMask, MatchesTheHandCheckedMasksOfBothPeopleInWalkingXyz) {
  STILLSLAM_REQUIRE_SHARED(frame, test::kWalkingXyzFrame);
  STILLSLAM_REQUIRE_SHARED(sprites, "data/sprites");
  STILLSLAM_REQUIRE_SHARED(models, "models/yolox_nano");
  const cv::Mat colour = cv::imread((frame / test::kWalkingXyzColour).string());
  const cv::Mat raw_depth =
      cv::imread((frame / test::kWalkingXyzDepth).string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(colour.empty());
  ASSERT_FALSE(raw_depth.empty());
  cv::Mat depth;
  raw_depth.convertTo(depth, CV_32F, 1.0 / 5000.0);

  const auto detector =
      make_detector(DetectorSettings{.models_dir = test::shared_dir() / "models"});
  std::vector<Detection> people;
  for (Detection& detection : detector->detect(colour)) {
    if (detection.class_name == "person") {
      people.push_back(std::move(detection));
    }
  }
  attach_instance_masks(people, depth, colour.size(), InstanceMaskSettings{});

  for (const char* name : {"wxyz_p0", "wxyz_p1"}) {
    const cv::Mat truth = test::reference_mask(sprites, name, colour.size());
    ASSERT_FALSE(truth.empty()) << name;

    double best = 0.0;
    for (const Detection& person : people) {
      best = std::max(best, mask_iou(full_image_mask(person, colour.size()), truth));
    }
    std::cout << "[ mask IoU ] " << name << ": " << best << "\n";
    EXPECT_GE(best, 0.8) << name;
  }
}

}  // namespace
}  // namespace stillslam
