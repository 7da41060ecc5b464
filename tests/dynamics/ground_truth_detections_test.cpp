// Dynamics.strategy=ground_truth: the sequence's own masks stand in for the detector, and every
// keypoint on them (and only those) is rejected; the moving objects' mask reaches the lines.
#include "stillslam/dynamics/ground_truth_detections.hpp"

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "features_at.hpp"
#include "stillslam/dynamics/dynamic_rejection.hpp"
#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

TEST(GroundTruthDetections, OneDetectionPerObjectValueWithItsExactMask) {
  cv::Mat mask(480, 640, CV_8U, cv::Scalar(0));
  mask(cv::Rect(100, 50, 40, 80)).setTo(3);
  mask(cv::Rect(400, 300, 20, 10)).setTo(255);
  const std::vector<Detection> detections = detections_from_mask(mask);
  ASSERT_EQ(detections.size(), 2U);
  EXPECT_EQ(detections[0].class_name, "person");
  EXPECT_EQ(detections[0].box, cv::Rect2f(100, 50, 40, 80));
  EXPECT_EQ(detections[0].mask_roi, pixel_rect(detections[0].box, mask.size()));
  EXPECT_EQ(cv::countNonZero(detections[0].mask), 40 * 80);
  EXPECT_EQ(detections[1].box, cv::Rect2f(400, 300, 20, 10));
  EXPECT_TRUE(detections_from_mask(cv::Mat(480, 640, CV_8U, cv::Scalar(0))).empty());
}

TEST(GroundTruthDetections, AFolderWithoutMasksIsAnErrorNamingIt) {
  const test::TempDir dir;
  try {
    GroundTruthMaskDetector detector(dir.path());
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(dir.path().string()), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("masks.txt"), std::string::npos);
  }
}

TEST(GroundTruthDetections, TheStrategyRejectsExactlyTheKeypointsOnTheMask) {
  const test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "masks");
  cv::Mat mask(480, 640, CV_8U, cv::Scalar(0));
  mask(cv::Rect(100, 100, 100, 200)).setTo(255);
  ASSERT_TRUE(cv::imwrite((dir.path() / "masks" / "1.000000.png").string(), mask));
  std::ofstream(dir.path() / "masks.txt") << "# timestamp filename\n1.000000 masks/1.000000.png\n";

  DynamicRejectionSettings settings;
  settings.dynamics.strategy = DynamicStrategy::ground_truth;
  settings.dynamics.ground_truth_folder = dir.path();
  settings.dynamics.reextract_radius_px = 0;
  DynamicRejection rejection(settings, PinholeCamera(500, 500, 320, 240, 640, 480),
                             std::make_unique<InlineDetection>(make_detector_for(settings)));
  RgbdFrame image;
  image.colour = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  image.grey = cv::Mat(480, 640, CV_8U, cv::Scalar(90));
  image.depth = cv::Mat(480, 640, CV_32F, cv::Scalar(2.0F));
  const auto no_second_extraction = [](const cv::Mat&) -> OrbFeatures {
    ADD_FAILURE() << "no second extraction was asked for";
    return {};
  };
  // Two keypoints on the mover, one just outside its margin, two far off.
  const std::vector<cv::Point2f> points{{150, 200}, {120, 280}, {205, 200}, {400, 200}, {600, 50}};
  image.timestamp = 1.0;
  const RejectionOutcome masked =
      rejection.process(image, test::features_at(points), no_second_extraction);
  EXPECT_EQ(masked.dynamic_pixels.size(), 2U);
  EXPECT_EQ(masked.kept.size(), 3U);
  EXPECT_TRUE(masked.semantics.dynamic_frame);
  ASSERT_FALSE(masked.semantics.dynamic_mask.empty());
  EXPECT_NE(masked.semantics.dynamic_mask.at<std::uint8_t>(200, 150), 0);
  EXPECT_EQ(masked.semantics.dynamic_mask.at<std::uint8_t>(200, 400), 0);

  image.timestamp = 2.0;  // no mask listed: nothing moves
  const RejectionOutcome unmasked =
      rejection.process(image, test::features_at(points), no_second_extraction);
  EXPECT_TRUE(unmasked.dynamic_pixels.empty());
  EXPECT_EQ(unmasked.kept.size(), points.size());
  EXPECT_FALSE(unmasked.semantics.dynamic_frame);
}

}  // namespace
}  // namespace stillslam
