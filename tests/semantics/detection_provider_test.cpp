// Detections for tracking: inline, and on a detection thread that never makes tracking wait
// longer than its budget and carries older results forward.
#include "stillslam/semantics/detection_provider.hpp"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace stillslam {
namespace {

// A detector that takes a fixed time and reports one person whose box moves 10 px per call.
class ScriptedDetector final : public ObjectDetector {
 public:
  explicit ScriptedDetector(int delay_ms) : delay_ms_(delay_ms) {}
  std::vector<Detection> detect(const cv::Mat&) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms_));
    Detection person;
    person.class_id = 0;
    person.class_name = "person";
    person.score = 0.9f;
    person.box = cv::Rect2f(100.0f + 10.0f * static_cast<float>(calls_++), 100, 50, 120);
    return {person};
  }
  [[nodiscard]] const ModelSpec& model() const override { return spec_; }
  [[nodiscard]] const std::vector<std::string>& class_names() const override { return names_; }
  [[nodiscard]] cv::Size input_size() const override { return {64, 64}; }

 private:
  int delay_ms_;
  int calls_ = 0;
  ModelSpec spec_{};
  std::vector<std::string> names_{"person"};
};

TEST(InlineDetection, DetectsEveryFrameItself) {
  InlineDetection provider(std::make_unique<ScriptedDetector>(0));
  const cv::Mat image(48, 64, CV_8UC3, cv::Scalar(0));
  const FrameDetections first = provider.detections_for(image, 1.0);
  const FrameDetections second = provider.detections_for(image, 2.0);
  EXPECT_TRUE(second.own_frame);
  EXPECT_EQ(second.source_timestamp, 2.0);
  ASSERT_EQ(second.detections.size(), 1U);
  EXPECT_FLOAT_EQ(second.detections[0].box.x - first.detections[0].box.x, 10.0f);
}

TEST(CarryForward, MovesABoxByItsImageVelocity) {
  Detection earlier;
  earlier.class_id = 0;
  earlier.box = cv::Rect2f(100, 100, 50, 100);
  Detection later = earlier;
  later.box.x = 110;  // +10 px in 0.1 s
  const auto moved = carry_forward({later}, 1.1, {earlier}, 1.0, 1.15, {640, 480});
  ASSERT_EQ(moved.size(), 1U);
  // Centre moved +5 px; widened by max(5, 2.5) px left and right, 5 px (5 %) up and down.
  EXPECT_NEAR(moved[0].box.x, 115.0f - 5.0f, 1e-3);
  EXPECT_NEAR(moved[0].box.width, 50.0f + 10.0f, 1e-3);
  EXPECT_NEAR(moved[0].box.y, 100.0f - 5.0f, 1e-3);
  EXPECT_NEAR(moved[0].box.height, 100.0f + 10.0f, 1e-3);
}

TEST(ThreadedDetection, UsesItsOwnFrameWhenTheNetworkIsFastEnough) {
  ThreadedDetection provider(std::make_unique<ScriptedDetector>(2), 500.0);
  const cv::Mat image(48, 64, CV_8UC3, cv::Scalar(0));
  for (int i = 0; i < 5; ++i) {
    const FrameDetections result = provider.detections_for(image, i * 0.1);
    EXPECT_TRUE(result.own_frame) << i;
    EXPECT_EQ(result.source_timestamp, i * 0.1);
  }
}

TEST(ThreadedDetection, NeverWaitsLongerThanItsBudgetForASlowNetwork) {
  ThreadedDetection provider(std::make_unique<ScriptedDetector>(60), 5.0);
  const cv::Mat image(48, 64, CV_8UC3, cv::Scalar(0));
  (void)provider.detections_for(image, 0.0);  // the first frame waits for its first result
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  for (int i = 1; i < 6; ++i) {
    // Tracking did not wait for the network (60 ms per frame): it got an earlier frame's
    // result, carried forward.
    const FrameDetections result = provider.detections_for(image, i * 0.033);
    EXPECT_FALSE(result.own_frame) << i;
    EXPECT_LT(result.source_timestamp, i * 0.033);
  }
}

}  // namespace
}  // namespace stillslam
