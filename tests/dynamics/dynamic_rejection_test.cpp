// The dynamics stage with detections carried from an earlier frame (real-time mode when the
// detector is behind): used while younger than the expiry age, not used at all once older.
#include "stillslam/dynamics/dynamic_rejection.hpp"

#include <gtest/gtest.h>

#include "features_at.hpp"

namespace stillslam {
namespace {

// Always answers with one person detected at `source_time`, as a provider whose detector is
// behind does.
class BehindProvider final : public DetectionProvider {
 public:
  explicit BehindProvider(double source_time) : source_time_(source_time) {}
  void submit(const DetectionFrame&) override {}
  FrameDetections detections_for(const DetectionFrame& frame) override {
    FrameDetections found;
    found.own_frame = false;
    Detection person;
    person.class_id = 0;
    person.class_name = "person";
    person.score = 0.9F;
    person.box = cv::Rect2f(100, 100, 100, 200);
    person.mask_roi = pixel_rect(person.box, frame.colour.size());
    person.mask = cv::Mat(person.mask_roi.size(), CV_8U, cv::Scalar(255));
    found.newest.detections = {person};
    found.newest.timestamp = source_time_;
    found.newest.depth = frame.depth;
    return found;
  }

 private:
  double source_time_;
};

using test::features_at;

RejectionOutcome process_at(double time, double source_time) {
  DynamicRejectionSettings settings;
  settings.dynamics.mobility.min_static_points = 1;
  settings.dynamics.reextract_radius_px = 0;
  settings.dynamics.carried_max_age_ms = 150.0;
  DynamicRejection rejection(settings, PinholeCamera(500, 500, 320, 240, 640, 480),
                             std::make_unique<BehindProvider>(source_time));
  RgbdFrame image;
  image.timestamp = time;
  image.colour = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  image.grey = cv::Mat(480, 640, CV_8U, cv::Scalar(90));
  image.depth = cv::Mat(480, 640, CV_32F, cv::Scalar(2.0F));
  // Two keypoints on the person, two on the background.
  return rejection.process(image, features_at({{150, 200}, {120, 280}, {400, 200}, {600, 50}}),
                           [](const cv::Mat&) -> OrbFeatures {
                             ADD_FAILURE() << "no second extraction was asked for";
                             return {};
                           });
}

TEST(DynamicRejection, UsesCarriedDetectionsYoungerThanTheExpiryAge) {
  const RejectionOutcome outcome = process_at(1.1, 1.0);
  EXPECT_FALSE(outcome.detections_own_frame);
  EXPECT_FALSE(outcome.detections_expired);
  ASSERT_EQ(outcome.regions.size(), 1U);
  EXPECT_EQ(outcome.classification.dynamic, (std::vector<bool>{true, true, false, false}));
  EXPECT_EQ(outcome.kept.size(), 2U);
}

TEST(DynamicRejection, DoesNotUseCarriedDetectionsPastTheExpiryAge) {
  const RejectionOutcome outcome = process_at(1.2, 1.0);
  EXPECT_TRUE(outcome.detections_expired);
  EXPECT_TRUE(outcome.regions.empty());
  EXPECT_EQ(outcome.classification.dynamic_count(), 0);
  EXPECT_EQ(outcome.kept.size(), 4U);
}

}  // namespace
}  // namespace stillslam
