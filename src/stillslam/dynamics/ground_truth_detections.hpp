#pragma once
// Dynamics.strategy=ground_truth, an evaluation aid rather than a method: the sequence's own
// moving-object masks (masks.txt + masks/<t>.png, as `synth` and dynaug write them; 0 = static,
// k > 0 = object k) stand in for the detector, one "person" detection per object value with its
// exact mask. It separates what tracking does with a perfect dynamic mask from what the detector
// finds (the synthetic movers, for one, are found 5 % of the time).
#include <filesystem>

#include "stillslam/io/ground_truth_masks.hpp"
#include "stillslam/semantics/detection_provider.hpp"

namespace stillslam {

class GroundTruthMaskDetector final : public FrameObjectDetector {
 public:
  // Throws Error naming the folder when it lists no masks (no masks.txt).
  explicit GroundTruthMaskDetector(const std::filesystem::path& sequence_folder);

  // A frame without a listed mask has no moving objects.
  DetectedFrame detect(const DetectionFrame& frame, double& detect_ms, double& masks_ms) override;

 private:
  GroundTruthMasks masks_;
};

// One detection per distinct non-zero value of `mask` (CV_8UC1): class "person", score 1, the
// value's bounding box and its box-local mask (see Detection).
[[nodiscard]] std::vector<Detection> detections_from_mask(const cv::Mat& mask);

}  // namespace stillslam
