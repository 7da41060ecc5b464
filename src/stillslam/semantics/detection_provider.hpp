#pragma once
// Where tracking gets each frame's detections. Inline: the detector runs on the frame, in step
// (deterministic mode). Threaded: a detection thread takes each new frame as it arrives (the
// newest replaces one still waiting) and publishes results tagged with the frame's timestamp;
// tracking takes its own frame's result when it is ready within the wait budget, and otherwise
// the newest one carried forward to its time (boxes moved by their image velocity), so
// tracking never waits longer than the budget for the network, and does not wait at all when
// the network (busy, or slower than the budget) cannot deliver its frame in time.
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/semantics/detection.hpp"
#include "stillslam/semantics/object_detector.hpp"

namespace stillslam {

struct FrameDetections {
  std::vector<Detection> detections;
  double source_timestamp = 0.0;  // the frame the detector actually saw
  bool own_frame = true;          // false: carried forward from an earlier frame
  double detect_ms = 0.0;         // the network's time on source frame (0 when reused)
};

class DetectionProvider {
 public:
  DetectionProvider() = default;
  DetectionProvider(const DetectionProvider&) = delete;
  DetectionProvider& operator=(const DetectionProvider&) = delete;
  virtual ~DetectionProvider() = default;

  // Frames come in timestamp order; `colour` must not be modified afterwards (it is shared).
  virtual FrameDetections detections_for(const cv::Mat& colour, double timestamp) = 0;
};

class InlineDetection final : public DetectionProvider {
 public:
  explicit InlineDetection(std::unique_ptr<ObjectDetector> detector);
  FrameDetections detections_for(const cv::Mat& colour, double timestamp) override;

 private:
  std::unique_ptr<ObjectDetector> detector_;
};

// Boxes of `newest` (seen at newest_time) moved to `time` with the image velocity of the
// same-class box in `previous` (seen at previous_time) that overlaps it most, and widened on
// each side by that motion (at least 5 % of the box); unmatched boxes stay put. Masks move
// with their boxes.
[[nodiscard]] std::vector<Detection> carry_forward(const std::vector<Detection>& newest,
                                                   double newest_time,
                                                   const std::vector<Detection>& previous,
                                                   double previous_time, double time,
                                                   cv::Size image_size);

class ThreadedDetection final : public DetectionProvider {
 public:
  ThreadedDetection(std::unique_ptr<ObjectDetector> detector, double wait_budget_ms);
  ~ThreadedDetection() override;
  ThreadedDetection(const ThreadedDetection&) = delete;
  ThreadedDetection& operator=(const ThreadedDetection&) = delete;

  FrameDetections detections_for(const cv::Mat& colour, double timestamp) override;

 private:
  struct Published {
    std::vector<Detection> detections;
    double timestamp = 0.0;
    double detect_ms = 0.0;
  };
  void run();

  std::unique_ptr<ObjectDetector> detector_;
  double wait_budget_ms_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<std::pair<cv::Mat, double>> pending_;  // the newest frame not yet detected
  std::optional<Published> newest_;
  std::optional<Published> previous_;
  bool busy_ = false;              // the thread is running the network
  double recent_detect_ms_ = 0.0;  // running mean of the network's time
  bool stopping_ = false;
  std::thread worker_;  // last: starts after everything it uses exists
};

}  // namespace stillslam
