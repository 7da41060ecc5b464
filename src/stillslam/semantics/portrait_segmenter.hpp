#pragma once
// Person masks from a portrait segmentation network (SINet) run on one person's box crop: the
// mask source for box-only detectors when there is no depth (RGB only). SINet was trained on
// portraits, a person filling most of the picture, so it sees the box with a small margin
// around it rather than the whole frame.
//
// Threads: like the detectors, it never calls cv::setNumThreads (see object_detector.hpp).
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "stillslam/semantics/model_registry.hpp"

namespace stillslam {

struct PortraitSegmenterSettings {
  std::string model = "sinet_portrait";  // a name from segmenter_registry()
  std::filesystem::path models_dir{};    // empty = default_models_dir()
  bool verify_checksums = true;          // sha256 of the network before loading
  // The crop grows by this share of the box's width and height on every side (clipped to the
  // image): the portrait model wants some background around the person to tell them apart.
  // On walking_xyz 0.1 cut too tight (IoU 0.66 / 0.79), 0.2 to 0.35 did alike (0.70-0.80 /
  // 0.85-0.92); 0.25 is the middle of that range, not its best single value.
  double margin = 0.25;
  // A pixel is the person's when softmax(logits)[person] exceeds this.
  double person_probability = 0.5;
};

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

}  // namespace stillslam
