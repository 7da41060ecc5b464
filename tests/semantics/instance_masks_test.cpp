// Depth-layer instance masks and the eq. 4 fusion, on a synthetic scene and on the real TUM
// walking_xyz frame (two people), against the people's hand-checked masks
// (support/reference_masks.hpp).
#include "stillslam/semantics/instance_masks.hpp"

#include <filesystem>
#include <iostream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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
}

TEST(DepthLayerMask, DropsAChairBaseSpreadAtTheFeetButKeepsAFootSteppingForward) {
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(5.0F));  // far wall
  cv::Mat person(480, 640, CV_8U, cv::Scalar(0));
  cv::rectangle(person, cv::Rect(290, 80, 60, 300), cv::Scalar(255), cv::FILLED);  // body, legs
  cv::rectangle(person, cv::Rect(350, 365, 25, 15), cv::Scalar(255), cv::FILLED);  // a foot
  depth.setTo(2.0F, person);
  // A chair's star base at the person's depth, 14 rows tall, across the whole box.
  const cv::Rect base(240, 384, 160, 14);
  depth(base).setTo(2.0F);
  Detection detection;
  detection.class_name = "person";
  detection.box = cv::Rect2f(240, 75, 160, 325);
  std::vector<Detection> detections{detection};
  attach_instance_masks(detections, depth, depth.size(), InstanceMaskSettings{});
  ASSERT_TRUE(detections[0].has_mask());
  const cv::Mat mask = full_image_mask(detections[0], depth.size());
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(240, 386, 40, 10))), 0) << "base left of the legs";
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(380, 386, 20, 10))), 0) << "base right of the foot";
  // The foot's lowest rows meet the jump to the far wall, which the floor-slope test takes as
  // floor (as it does for the legs' last rows); above them the foot is kept whole.
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(352, 368, 20, 8))), 160) << "the foot";
  EXPECT_GT(mask_iou(mask, person), 0.9);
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
