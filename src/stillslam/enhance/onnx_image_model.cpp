#include "stillslam/enhance/onnx_image_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

std::string shape_text(const cv::Mat& blob) {
  std::string text = "[";
  for (int d = 0; d < blob.dims; ++d) {
    text += (d > 0 ? ", " : "") + std::to_string(blob.size[d]);
  }
  return text + "]";
}

// Tiles of at most `tile` pixels along one axis of `length`: their cores (which cover the axis
// once) and each core grown by `overlap` on both sides, clipped to the axis.
struct Span {
  int core_begin, core_end, begin, end;
};

std::vector<Span> spans(int length, int tile, int overlap) {
  if (tile <= 0 || tile >= length) {
    return {{0, length, 0, length}};
  }
  const int core = std::max(1, tile - 2 * overlap);
  std::vector<Span> result;
  for (int begin = 0; begin < length; begin += core) {
    const int end = std::min(length, begin + core);
    result.push_back({begin, end, std::max(0, begin - overlap), std::min(length, end + overlap)});
  }
  return result;
}

int round_up(int value, int multiple) {
  return (value + multiple - 1) / multiple * multiple;
}

}  // namespace

OnnxImageModel::OnnxImageModel(const LearnedDeblurSettings& settings) : settings_(settings) {
  const auto& file = settings_.model;
  if (file.empty()) {
    throw Error("Enhance.model", "Enhance.method=onnx needs Enhance.model, an .onnx file");
  }
  if (!std::filesystem::is_regular_file(file)) {
    throw Error(file, "the ONNX model does not exist");
  }
  try {
    net_ = cv::dnn::readNetFromONNX(file.string());
  } catch (const cv::Exception& e) {
    throw Error(file, "cannot be read as an ONNX model: " + std::string(e.err));
  }
  if (net_.empty()) {
    throw Error(file, "cannot be read as an ONNX model (empty network)");
  }
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
}

cv::Mat OnnxImageModel::run(const cv::Mat& normalised) {
  if (normalised.type() != CV_32FC3) {
    throw std::invalid_argument("OnnxImageModel::run: the image must be CV_32FC3");
  }
  const cv::Mat blob = cv::dnn::blobFromImage(normalised);  // 1 x 3 x H x W, no scaling
  cv::Mat output;
  try {
    net_.setInput(blob);
    output = net_.forward();
  } catch (const cv::Exception& e) {
    throw Error(settings_.model, fmt::format("the model fails on a {}x{} image: {}",
                                             normalised.cols, normalised.rows, e.err));
  }
  if (output.dims != 4 || output.size[0] != 1 || output.size[1] != 3 ||
      output.size[2] != normalised.rows || output.size[3] != normalised.cols) {
    throw Error(settings_.model,
                fmt::format("the model's output has shape {}; an image-to-image model must give "
                            "its input's [1, 3, {}, {}]",
                            shape_text(output), normalised.rows, normalised.cols));
  }
  std::vector<cv::Mat> planes;
  cv::dnn::imagesFromBlob(output, planes);
  return planes.front();
}

cv::Mat OnnxImageModel::apply(const cv::Mat& image) {
  if (image.type() != CV_8UC3) {
    throw std::invalid_argument("OnnxImageModel::apply: the image must be 8-bit BGR");
  }
  cv::Mat ordered;
  if (settings_.rgb) {
    cv::cvtColor(image, ordered, cv::COLOR_BGR2RGB);
  } else {
    ordered = image;
  }
  cv::Mat normalised;
  ordered.convertTo(normalised, CV_32F, settings_.input_scale, settings_.input_offset);

  cv::Mat result(image.size(), CV_32FC3);
  const int multiple = std::max(1, settings_.size_multiple);
  for (const Span& row : spans(image.rows, settings_.tile_px, settings_.tile_overlap_px)) {
    for (const Span& col : spans(image.cols, settings_.tile_px, settings_.tile_overlap_px)) {
      const cv::Rect area(col.begin, row.begin, col.end - col.begin, row.end - row.begin);
      // Mirrored to the size the model takes, on the right and bottom only, so the tile keeps
      // its place in the padded input.
      cv::Mat tile;
      cv::copyMakeBorder(normalised(area), tile, 0, round_up(area.height, multiple) - area.height,
                         0, round_up(area.width, multiple) - area.width, cv::BORDER_REFLECT_101);
      const cv::Mat out = run(tile);
      const cv::Rect core(col.core_begin - col.begin, row.core_begin - row.begin,
                          col.core_end - col.core_begin, row.core_end - row.core_begin);
      out(core).copyTo(result(cv::Rect(col.core_begin, row.core_begin, core.width, core.height)));
    }
  }
  // Back through the normalisation: pixel = (output - offset) / scale.
  cv::Mat restored;
  result.convertTo(restored, CV_8U, 1.0 / settings_.input_scale,
                   -settings_.input_offset / settings_.input_scale);
  if (settings_.rgb) {
    cv::cvtColor(restored, restored, cv::COLOR_RGB2BGR);
  }
  return restored;
}

}  // namespace stillslam
