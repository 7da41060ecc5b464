#pragma once
// A learned image-to-image model (issue 12, item 3: e.g. a DeblurGAN-v2 export a user has) run
// by OpenCV dnn: one NCHW image in, one of the same shape out. The pixel layout and
// normalisation come from LearnedDeblurSettings; large images run in overlapping tiles, each
// padded by mirroring to the model's size multiple, and only each tile's core is kept.
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "stillslam/enhance/enhance_settings.hpp"

namespace stillslam {

class OnnxImageModel {
 public:
  // Reads settings.model; an Error names the file when it is missing, unreadable or not a
  // network OpenCV can import.
  explicit OnnxImageModel(const LearnedDeblurSettings& settings);

  // `image`: CV_8UC3 BGR. Returns the model's output as CV_8UC3 BGR of the same size (values
  // mapped back through the normalisation and saturated). An Error names the model file when
  // its output is not one image of the input's shape.
  [[nodiscard]] cv::Mat apply(const cv::Mat& image);

  // The model on one CV_32FC3 image already normalised and in the model's channel order,
  // without tiling: CV_32FC3 of the same size. What apply() runs on every tile.
  [[nodiscard]] cv::Mat run(const cv::Mat& normalised);

 private:
  LearnedDeblurSettings settings_;
  cv::dnn::Net net_;
};

}  // namespace stillslam
