#pragma once
// Person masks from a portrait segmentation network (SINet) run on one person's box crop: the
// mask source for box-only detectors when there is no depth (RGB only). SINet was trained on
// portraits, a person filling most of the picture, so it sees the box with a small margin
// around it rather than the whole frame.
//
// Threads: like the detectors, it never calls cv::setNumThreads (see object_detector.hpp).
#include <filesystem>
#include <memory>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "stillslam/semantics/model_registry.hpp"
#include "stillslam/semantics/portrait_mask_settings.hpp"

namespace stillslam {

// The network input for `crop` (CV_8UC3 BGR): stretched to spec.input_size,
// ((bgr - mean) / std) * pixel_scale, NCHW float.
[[nodiscard]] cv::Mat make_portrait_blob(const cv::Mat& crop, const SegmenterSpec& spec);

// The person probability (CV_32F, H×W) from the network's [1, C, H, W] logits: the softmax
// over the C channels, taken at `person_channel`. Throws stillslam::Error on another shape.
[[nodiscard]] cv::Mat person_probability(const cv::Mat& logits, int person_channel);

class PortraitSegmenter {
 public:
  // Throws stillslam::Error naming the file when it is missing, fails its sha256, or cv::dnn
  // cannot read it, and naming the model when it is unknown.
  explicit PortraitSegmenter(const PortraitSegmenterSettings& settings = {});

  // Box-local CV_8U mask (255 = person) of size (box ∩ image).size(), for the person in `box`
  // of `bgr` (CV_8UC3; CV_8UC1 is accepted as grey); an empty Mat when the box misses the
  // image. Not thread-safe: use one segmenter per thread.
  [[nodiscard]] cv::Mat segment(const cv::Mat& bgr, const cv::Rect& box);

  [[nodiscard]] const SegmenterSpec& model() const { return spec_; }

 private:
  SegmenterSpec spec_;
  PortraitSegmenterSettings settings_;
  cv::dnn::Net net_;
};

// The network file `settings` names: <models dir>/<model>/<network file>.
[[nodiscard]] std::filesystem::path portrait_network_path(
    const PortraitSegmenterSettings& settings);

// The segmenter `settings.use` asks for, or null: off; or when_present and the model file is
// absent (logged once: people then keep their boxes on frames without depth). Throws as the
// constructor does otherwise (a corrupt file is an error even when_present).
[[nodiscard]] std::unique_ptr<PortraitSegmenter> make_portrait_segmenter(
    const PortraitMaskSettings& settings);

}  // namespace stillslam
