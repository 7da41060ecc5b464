#include "stillslam/semantics/detection_provider.hpp"

#include <chrono>

#include "stillslam/semantics/mask_warp.hpp"
#include "stillslam/util/stopwatch.hpp"

namespace stillslam {

std::optional<float> DetectedFrame::object_depth_of(std::size_t i) const {
  if (object_depths.size() == detections.size()) {
    return object_depths[i];
  }
  return object_depth(detections[i], depth);
}

void fill_object_depths(DetectedFrame& frame) {
  frame.object_depths.clear();
  for (const Detection& detection : frame.detections) {
    frame.object_depths.push_back(object_depth(detection, frame.depth));
  }
}

MaskedDetector::MaskedDetector(std::unique_ptr<ObjectDetector> detector, InstanceMaskSettings masks,
                               std::unique_ptr<PortraitSegmenter> portrait)
    : detector_(std::move(detector)), masks_(std::move(masks)), portrait_(std::move(portrait)) {}

DetectedFrame MaskedDetector::detect(const DetectionFrame& frame, double& detect_ms,
                                     double& masks_ms) {
  DetectedFrame result;
  Stopwatch clock;
  result.detections = detector_->detect(frame.colour);
  detect_ms = clock.elapsed_ms();
  clock.restart();
  attach_instance_masks(result.detections, frame.depth, frame.colour.size(), masks_,
                        {portrait_.get(), frame.colour});
  masks_ms = clock.elapsed_ms();
  result.timestamp = frame.timestamp;
  result.depth = frame.depth;
  return result;
}

DetectedFrame DepthSegmentDetector::detect(const DetectionFrame& frame, double& detect_ms,
                                           double& masks_ms) {
  DetectedFrame result;
  Stopwatch clock;
  result.detections = propose_depth_segments(frame.depth, settings_);
  detect_ms = clock.elapsed_ms();
  masks_ms = 0.0;  // each proposal comes with its mask
  result.timestamp = frame.timestamp;
  result.depth = frame.depth;
  return result;
}

InlineDetection::InlineDetection(std::unique_ptr<FrameObjectDetector> detector)
    : detector_(std::move(detector)) {}

InlineDetection::InlineDetection(std::unique_ptr<ObjectDetector> detector,
                                 InstanceMaskSettings masks)
    : InlineDetection(std::make_unique<MaskedDetector>(std::move(detector), std::move(masks))) {}

FrameDetections InlineDetection::detections_for(const DetectionFrame& frame) {
  FrameDetections result;
  result.newest = detector_->detect(frame, result.detect_ms, result.masks_ms);
  return result;
}

ThreadedDetection::ThreadedDetection(std::unique_ptr<FrameObjectDetector> detector,
                                     double wait_budget_ms)
    : detector_(std::move(detector)), wait_budget_ms_(wait_budget_ms), worker_([this] { run(); }) {}

ThreadedDetection::ThreadedDetection(std::unique_ptr<ObjectDetector> detector,
                                     InstanceMaskSettings masks, double wait_budget_ms)
    : ThreadedDetection(std::make_unique<MaskedDetector>(std::move(detector), std::move(masks)),
                        wait_budget_ms) {}

ThreadedDetection::~ThreadedDetection() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void ThreadedDetection::run() {
  std::unique_lock lock(mutex_);
  while (true) {
    changed_.wait(lock, [this] { return stopping_ || pending_.has_value(); });
    if (stopping_) {
      return;
    }
    const DetectionFrame frame = std::move(*pending_);
    pending_.reset();
    busy_ = true;
    lock.unlock();
    Published published;
    published.frame = detector_->detect(frame, published.detect_ms, published.masks_ms);
    // Every frame the detections are carried to warps them by these depths: taken once here,
    // off the tracking thread, and counted with the masks.
    Stopwatch depths_clock;
    fill_object_depths(published.frame);
    published.masks_ms += depths_clock.elapsed_ms();
    lock.lock();
    busy_ = false;
    const double spent = published.detect_ms + published.masks_ms;
    recent_detect_ms_ = recent_detect_ms_ > 0.0 ? 0.8 * recent_detect_ms_ + 0.2 * spent : spent;
    previous_ = std::move(newest_);
    newest_ = std::move(published);
    changed_.notify_all();
  }
}

void ThreadedDetection::submit_locked(const DetectionFrame& frame) {
  // An idle thread starts on this frame at once; a busy one only after its current frame.
  submitted_to_idle_thread_ = !busy_;
  submitted_ = frame.timestamp;
  pending_ = frame;  // replaces a frame the thread had not started
  changed_.notify_all();
}

void ThreadedDetection::submit(const DetectionFrame& frame) {
  const std::lock_guard lock(mutex_);
  submit_locked(frame);
}

FrameDetections ThreadedDetection::detections_for(const DetectionFrame& frame) {
  std::unique_lock lock(mutex_);
  if (submitted_ != frame.timestamp) {
    submit_locked(frame);
  }
  const double timestamp = frame.timestamp;
  const bool can_arrive_in_time = submitted_to_idle_thread_ && recent_detect_ms_ <= wait_budget_ms_;
  if (can_arrive_in_time || !newest_) {
    const auto budget = std::chrono::duration<double, std::milli>(wait_budget_ms_);
    changed_.wait_for(lock, budget,
                      [&] { return newest_.has_value() && newest_->frame.timestamp >= timestamp; });
  }
  FrameDetections result;
  if (!newest_) {
    result.newest.timestamp = timestamp;
    return result;  // nothing detected yet: the first frames go without
  }
  result.newest = newest_->frame;
  result.own_frame = newest_->frame.timestamp == timestamp;
  if (result.own_frame) {
    result.detect_ms = newest_->detect_ms;  // the masks ran on the detection thread too
  } else if (previous_) {
    result.previous = previous_->frame;
    result.has_previous = true;
  }
  return result;
}

}  // namespace stillslam
