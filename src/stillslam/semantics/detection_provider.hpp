#pragma once
// Where tracking gets each frame's detections, with their instance masks cut from the depth of
// the frame the detector saw. Inline: the detector runs on the frame, in step (deterministic
// mode). Threaded: a detection thread takes each new frame as it arrives (the newest replaces
// one still waiting), runs the network and cuts the masks, and publishes the result tagged with
// the frame's timestamp; tracking takes its own frame's result when it is ready within the wait
// budget, and otherwise the newest one as it is, with the one before it, for the caller to carry
// to its frame (dynamics/carried_detections.hpp). So tracking never waits longer than the budget
// for the network, and does not wait at all when the network (busy, or slower than the budget)
// cannot deliver its frame in time.
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/semantics/depth_segments.hpp"
#include "stillslam/semantics/detection.hpp"
#include "stillslam/semantics/instance_masks.hpp"
#include "stillslam/semantics/object_detector.hpp"
#include "stillslam/semantics/portrait_segmenter.hpp"

namespace stillslam {

// One frame as the detector needs it. The images are shared, not copied: they must not be
// modified afterwards.
struct DetectionFrame {
  cv::Mat colour;  // CV_8UC3 BGR
  cv::Mat depth;   // CV_32F metres in the colour grid; empty without depth
  double timestamp = 0.0;
};

// One frame's detections, boxes with their fused instance masks.
struct DetectedFrame {
  std::vector<Detection> detections;
  double timestamp = 0.0;
  cv::Mat depth;  // the depth the masks were cut from
  // Per detection, object_depth() on `depth` (semantics/mask_warp.hpp), the plane a carried
  // mask is warped by. The detection thread fills it once when it publishes the frame, so the
  // frames the detections are carried to do not take the median again; empty otherwise.
  std::vector<std::optional<float>> object_depths;

  // object_depths[i] when filled, else computed now.
  [[nodiscard]] std::optional<float> object_depth_of(std::size_t i) const;
};

// Fills frame.object_depths, as the detection thread does before it publishes a frame.
void fill_object_depths(DetectedFrame& frame);

struct FrameDetections {
  DetectedFrame newest;    // the asked frame's own, or the newest earlier frame's
  DetectedFrame previous;  // when not own_frame: the result before `newest`, if any
  bool own_frame = true;   // false: `newest` comes from an earlier frame
  bool has_previous = false;
  double detect_ms = 0.0;  // the network's time on newest's frame (0 when not own_frame)
  double masks_ms = 0.0;   // the masks' time on the caller's thread (inline detection only)
};

// What a provider runs on each frame: objects with their instance masks, from that frame.
class FrameObjectDetector {
 public:
  FrameObjectDetector() = default;
  FrameObjectDetector(const FrameObjectDetector&) = delete;
  FrameObjectDetector& operator=(const FrameObjectDetector&) = delete;
  virtual ~FrameObjectDetector() = default;
  // `detect_ms`: the time finding the objects; `masks_ms`: the time cutting their masks.
  virtual DetectedFrame detect(const DetectionFrame& frame, double& detect_ms,
                               double& masks_ms) = 0;
};

// The network, then the instance masks on the same frame's depth; on a frame without depth,
// people's masks from `portrait` when given (eq. 4 then picks it or the box). Both run on
// the thread that calls detect(): the detection thread in real-time mode.
class MaskedDetector final : public FrameObjectDetector {
 public:
  MaskedDetector(std::unique_ptr<ObjectDetector> detector, InstanceMaskSettings masks,
                 std::unique_ptr<PortraitSegmenter> portrait = nullptr);
  DetectedFrame detect(const DetectionFrame& frame, double& detect_ms, double& masks_ms) override;

 private:
  std::unique_ptr<ObjectDetector> detector_;
  InstanceMaskSettings masks_;
  std::unique_ptr<PortraitSegmenter> portrait_;  // null: boxes where there is no depth
};

// No network: the frame's depth cut into object-sized surfaces (semantics/depth_segments.hpp),
// each with its own mask.
class DepthSegmentDetector final : public FrameObjectDetector {
 public:
  explicit DepthSegmentDetector(DepthSegmentSettings settings) : settings_(settings) {}
  DetectedFrame detect(const DetectionFrame& frame, double& detect_ms, double& masks_ms) override;

 private:
  DepthSegmentSettings settings_;
};

class DetectionProvider {
 public:
  DetectionProvider() = default;
  DetectionProvider(const DetectionProvider&) = delete;
  DetectionProvider& operator=(const DetectionProvider&) = delete;
  virtual ~DetectionProvider() = default;

  // Hands a frame to the detector ahead of detections_for(), so the network can run while the
  // caller extracts features. Optional; frames come in timestamp order.
  virtual void submit(const DetectionFrame& frame) = 0;
  // The detections for `frame` (submitted first when it was not).
  virtual FrameDetections detections_for(const DetectionFrame& frame) = 0;
};

class InlineDetection final : public DetectionProvider {
 public:
  explicit InlineDetection(std::unique_ptr<FrameObjectDetector> detector);
  InlineDetection(std::unique_ptr<ObjectDetector> detector, InstanceMaskSettings masks);
  void submit(const DetectionFrame&) override {}
  FrameDetections detections_for(const DetectionFrame& frame) override;

 private:
  std::unique_ptr<FrameObjectDetector> detector_;
};

class ThreadedDetection final : public DetectionProvider {
 public:
  ThreadedDetection(std::unique_ptr<FrameObjectDetector> detector, double wait_budget_ms);
  ThreadedDetection(std::unique_ptr<ObjectDetector> detector, InstanceMaskSettings masks,
                    double wait_budget_ms);
  ~ThreadedDetection() override;
  ThreadedDetection(const ThreadedDetection&) = delete;
  ThreadedDetection& operator=(const ThreadedDetection&) = delete;

  void submit(const DetectionFrame& frame) override;
  FrameDetections detections_for(const DetectionFrame& frame) override;

 private:
  struct Published {
    DetectedFrame frame;
    double detect_ms = 0.0;
    double masks_ms = 0.0;
  };
  void run();
  void submit_locked(const DetectionFrame& frame);

  std::unique_ptr<FrameObjectDetector> detector_;
  double wait_budget_ms_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<DetectionFrame> pending_;  // the newest frame not yet detected
  std::optional<double> submitted_;        // the last submitted frame's timestamp
  bool submitted_to_idle_thread_ = false;  // ... and whether the thread was free to start on it
  std::optional<Published> newest_;
  std::optional<Published> previous_;
  bool busy_ = false;              // the thread is running the network
  double recent_detect_ms_ = 0.0;  // running mean of the network's and the masks' time
  bool stopping_ = false;
  std::thread worker_;  // last: starts after everything it uses exists
};

}  // namespace stillslam
