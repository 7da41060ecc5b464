// Detections for tracking, with their instance masks: inline, and on a detection thread that
// never makes tracking wait longer than its budget and hands back older results (the newest and
// the one before it) for the caller to carry forward.
#include "stillslam/semantics/detection_provider.hpp"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "stillslam/semantics/mask_warp.hpp"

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

DetectionFrame frame_at(double timestamp, const cv::Mat& depth = {}) {
  return {cv::Mat(480, 640, CV_8UC3, cv::Scalar(0)), depth, timestamp};
}

TEST(InlineDetection, DetectsEveryFrameItself) {
  InlineDetection provider(std::make_unique<ScriptedDetector>(0), {});
  const FrameDetections first = provider.detections_for(frame_at(1.0));
  const FrameDetections second = provider.detections_for(frame_at(2.0));
  EXPECT_TRUE(second.own_frame);
  EXPECT_EQ(second.newest.timestamp, 2.0);
  ASSERT_EQ(second.newest.detections.size(), 1U);
  EXPECT_FLOAT_EQ(second.newest.detections[0].box.x - first.newest.detections[0].box.x, 10.0f);
}

// A person 1.5 m away in front of a wall at 4 m, inside the scripted detector's first box.
cv::Mat person_depth() {
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(4.0F));
  depth(cv::Rect(110, 110, 30, 100)).setTo(1.5F);
  return depth;
}

TEST(InlineDetection, CutsTheMasksFromTheFramesOwnDepth) {
  InlineDetection provider(std::make_unique<ScriptedDetector>(0), {});
  const cv::Mat depth = person_depth();
  const FrameDetections found = provider.detections_for(frame_at(1.0, depth));
  ASSERT_EQ(found.newest.detections.size(), 1U);
  // The same masks as attach_instance_masks on that depth: what the dynamics stage used to cut.
  std::vector<Detection> expected = ScriptedDetector(0).detect({});
  attach_instance_masks(expected, depth, {640, 480}, {});
  const Detection& got = found.newest.detections[0];
  ASSERT_TRUE(got.has_mask());
  EXPECT_EQ(got.mask_roi, expected[0].mask_roi);
  EXPECT_EQ(cv::countNonZero(got.mask != expected[0].mask), 0);
  EXPECT_GT(cv::countNonZero(got.mask), 9 * 30 * 100 / 10);  // the person, not the wall
  EXPECT_LE(cv::countNonZero(got.mask), 30 * 100);
  EXPECT_EQ(found.newest.depth.data, depth.data);  // shared, for carrying it later
}

TEST(ThreadedDetection, UsesItsOwnFrameWhenTheNetworkIsFastEnough) {
  ThreadedDetection provider(std::make_unique<ScriptedDetector>(2), {}, 500.0);
  for (int i = 0; i < 5; ++i) {
    const DetectionFrame frame = frame_at(i * 0.1);
    if (i % 2 == 0) {
      provider.submit(frame);  // early, as tracking does before extracting features
    }
    const FrameDetections result = provider.detections_for(frame);
    EXPECT_TRUE(result.own_frame) << i;
    EXPECT_EQ(result.newest.timestamp, i * 0.1);
  }
}

TEST(ThreadedDetection, NeverWaitsLongerThanItsBudgetForASlowNetwork) {
  ThreadedDetection provider(std::make_unique<ScriptedDetector>(60), {}, 5.0);
  (void)provider.detections_for(frame_at(0.0));  // the first frame waits for its first result
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  for (int i = 1; i < 6; ++i) {
    // Tracking did not wait for the network (60 ms per frame): it got an earlier frame's
    // result, and the one before it when there was one, to carry forward.
    const FrameDetections result = provider.detections_for(frame_at(i * 0.033));
    EXPECT_FALSE(result.own_frame) << i;
    EXPECT_LT(result.newest.timestamp, i * 0.033);
    if (result.has_previous) {
      EXPECT_LT(result.previous.timestamp, result.newest.timestamp);
    }
  }
}

TEST(ThreadedDetection, PublishesEachObjectsDepthWithItsMask) {
  ThreadedDetection provider(std::make_unique<ScriptedDetector>(0), {}, 500.0);
  const cv::Mat depth = person_depth();
  const FrameDetections found = provider.detections_for(frame_at(1.0, depth));
  ASSERT_TRUE(found.own_frame);
  ASSERT_EQ(found.newest.detections.size(), 1U);
  // Taken once on the detection thread, the median a frame it is carried to would take.
  ASSERT_EQ(found.newest.object_depths.size(), 1U);
  ASSERT_TRUE(found.newest.object_depths[0].has_value());
  EXPECT_EQ(found.newest.object_depths[0],
            object_depth(found.newest.detections[0], found.newest.depth));
  EXPECT_FLOAT_EQ(*found.newest.object_depths[0], 1.5F);  // the person, not the wall

  // A frame published without them computes the same on demand.
  DetectedFrame bare = found.newest;
  bare.object_depths.clear();
  EXPECT_EQ(bare.object_depth_of(0), found.newest.object_depth_of(0));
}

}  // namespace
}  // namespace stillslam
