#include "stillslam/semantics/detection_provider.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "stillslam/util/stopwatch.hpp"

namespace stillslam {

InlineDetection::InlineDetection(std::unique_ptr<ObjectDetector> detector)
    : detector_(std::move(detector)) {}

FrameDetections InlineDetection::detections_for(const cv::Mat& colour, double timestamp) {
  FrameDetections result;
  const Stopwatch clock;
  result.detections = detector_->detect(colour);
  result.detect_ms = clock.elapsed_ms();
  result.source_timestamp = timestamp;
  return result;
}

std::vector<Detection> carry_forward(const std::vector<Detection>& newest, double newest_time,
                                     const std::vector<Detection>& previous, double previous_time,
                                     double time, cv::Size image_size) {
  std::vector<Detection> moved = newest;
  const double interval = newest_time - previous_time;
  for (Detection& detection : moved) {
    const Detection* match = nullptr;
    float best = 0.3f;  // the same object overlaps itself between nearby frames
    for (const Detection& candidate : previous) {
      const float overlap = intersection_over_union(candidate.box, detection.box);
      if (candidate.class_id == detection.class_id && overlap > best) {
        best = overlap;
        match = &candidate;
      }
    }
    if (match == nullptr || interval <= 0.0) {
      continue;
    }
    const double scale = (time - newest_time) / interval;
    const cv::Point2f shift(
        static_cast<float>(scale * ((detection.box.x + detection.box.width / 2) -
                                    (match->box.x + match->box.width / 2))),
        static_cast<float>(scale * ((detection.box.y + detection.box.height / 2) -
                                    (match->box.y + match->box.height / 2))));
    detection.box.x += shift.x;
    detection.box.y += shift.y;
    // The extrapolation is uncertain by about the motion itself: widen the box by it on each
    // side (at least 5 % of the box), so the object is still inside while its mask is re-cut
    // from the current depth.
    const float grow_x = std::max(std::abs(shift.x), 0.05f * detection.box.width);
    const float grow_y = std::max(std::abs(shift.y), 0.05f * detection.box.height);
    detection.box = cv::Rect2f(detection.box.x - grow_x, detection.box.y - grow_y,
                               detection.box.width + 2 * grow_x, detection.box.height + 2 * grow_y);
    if (detection.has_mask()) {
      // A mask is box-local over pixel_rect(box): shift it with a canvas of the old roi.
      const cv::Rect roi = pixel_rect(detection.box, image_size);
      cv::Mat mask(roi.size(), CV_8U, cv::Scalar(0));
      const cv::Point offset = detection.mask_roi.tl() - roi.tl() +
                               cv::Point(static_cast<int>(shift.x), static_cast<int>(shift.y));
      const cv::Rect source(cv::Point(0, 0), detection.mask.size());
      const cv::Rect target = (source + offset) & cv::Rect(cv::Point(0, 0), roi.size());
      if (!target.empty()) {
        detection.mask(target - offset).copyTo(mask(target));
      }
      detection.mask = mask;
      detection.mask_roi = roi;
    }
  }
  return moved;
}

ThreadedDetection::ThreadedDetection(std::unique_ptr<ObjectDetector> detector,
                                     double wait_budget_ms)
    : detector_(std::move(detector)), wait_budget_ms_(wait_budget_ms), worker_([this] { run(); }) {}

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
    auto [colour, timestamp] = std::move(*pending_);
    pending_.reset();
    busy_ = true;
    lock.unlock();
    const Stopwatch clock;
    std::vector<Detection> detections = detector_->detect(colour);
    const double detect_ms = clock.elapsed_ms();
    lock.lock();
    busy_ = false;
    recent_detect_ms_ =
        recent_detect_ms_ > 0.0 ? 0.8 * recent_detect_ms_ + 0.2 * detect_ms : detect_ms;
    previous_ = std::move(newest_);
    newest_ = Published{std::move(detections), timestamp, detect_ms};
    changed_.notify_all();
  }
}

FrameDetections ThreadedDetection::detections_for(const cv::Mat& colour, double timestamp) {
  std::unique_lock lock(mutex_);
  // An idle thread starts on this frame at once; a busy one only after its current frame.
  const bool starts_now = !busy_;
  pending_ = std::make_pair(colour, timestamp);  // replaces a frame the thread had not started
  changed_.notify_all();
  const bool can_arrive_in_time = starts_now && recent_detect_ms_ <= wait_budget_ms_;
  if (can_arrive_in_time || !newest_) {
    const auto budget = std::chrono::duration<double, std::milli>(wait_budget_ms_);
    changed_.wait_for(lock, budget,
                      [&] { return newest_.has_value() && newest_->timestamp >= timestamp; });
  }
  FrameDetections result;
  if (!newest_) {
    return result;  // nothing detected yet: the first frames go without
  }
  result.source_timestamp = newest_->timestamp;
  result.own_frame = newest_->timestamp == timestamp;
  if (result.own_frame) {
    result.detections = newest_->detections;
    result.detect_ms = newest_->detect_ms;
  } else if (previous_) {
    result.detections =
        carry_forward(newest_->detections, newest_->timestamp, previous_->detections,
                      previous_->timestamp, timestamp, colour.size());
  } else {
    result.detections = newest_->detections;
  }
  return result;
}

}  // namespace stillslam
