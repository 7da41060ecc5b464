#include "stillslam/dynamics/ground_truth_detections.hpp"

#include <array>

#include <opencv2/imgproc.hpp>

#include "stillslam/util/error.hpp"
#include "stillslam/util/stopwatch.hpp"

namespace stillslam {
namespace {

GroundTruthMasks require_masks(const std::filesystem::path& folder) {
  std::optional<GroundTruthMasks> masks = GroundTruthMasks::find(folder);
  if (!masks) {
    throw Error(folder, "Dynamics.strategy=ground_truth needs the sequence's masks.txt");
  }
  return std::move(*masks);
}

}  // namespace

GroundTruthMaskDetector::GroundTruthMaskDetector(const std::filesystem::path& sequence_folder)
    : masks_(require_masks(sequence_folder)) {}

DetectedFrame GroundTruthMaskDetector::detect(const DetectionFrame& frame, double& detect_ms,
                                              double& masks_ms) {
  Stopwatch clock;
  DetectedFrame result;
  result.timestamp = frame.timestamp;
  result.depth = frame.depth;
  const cv::Mat mask = masks_.load(frame.timestamp);
  if (!mask.empty()) {
    if (!frame.colour.empty() && mask.size() != frame.colour.size()) {
      throw Error("ground-truth mask of frame " + std::to_string(frame.timestamp) + " is " +
                  std::to_string(mask.cols) + "x" + std::to_string(mask.rows) + ", the image is " +
                  std::to_string(frame.colour.cols) + "x" + std::to_string(frame.colour.rows));
    }
    result.detections = detections_from_mask(mask);
  }
  detect_ms = clock.elapsed_ms();
  masks_ms = 0.0;  // the masks come with the detections
  return result;
}

std::vector<Detection> detections_from_mask(const cv::Mat& mask) {
  CV_Assert(mask.type() == CV_8UC1);
  std::array<bool, 256> present{};
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) {
      present[row[x]] = true;
    }
  }
  std::vector<Detection> detections;
  for (int value = 1; value < 256; ++value) {
    if (!present[static_cast<std::size_t>(value)]) {
      continue;
    }
    const cv::Mat object = mask == value;
    const cv::Rect box = cv::boundingRect(object);
    Detection detection;
    detection.class_id = 0;  // COCO's person
    detection.class_name = "person";
    detection.score = 1.0F;
    detection.box = cv::Rect2f(box);
    detection.mask_roi = box;
    detection.mask = object(box).clone();
    detections.push_back(std::move(detection));
  }
  return detections;
}

}  // namespace stillslam
