#include "stillslam/semantics/portrait_segmenter.hpp"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>
#include <opencv2/imgproc.hpp>

#include "stillslam/semantics/dnn_net.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// The box grown by `margin` of its size on every side, clipped to the image.
cv::Rect crop_around(const cv::Rect& box, double margin, cv::Size image_size) {
  const int dx = static_cast<int>(std::lround(box.width * margin));
  const int dy = static_cast<int>(std::lround(box.height * margin));
  const cv::Rect grown(box.x - dx, box.y - dy, box.width + 2 * dx, box.height + 2 * dy);
  return grown & cv::Rect({0, 0}, image_size);
}

// The spec with the input size the settings ask for (checked as the detectors' sizes are).
SegmenterSpec with_input_size(SegmenterSpec spec, cv::Size requested) {
  spec.input_size = checked_input_size("person segmenter", spec.name, spec.input_size,
                                       spec.fixed_input_size, requested);
  return spec;
}

}  // namespace

cv::Mat make_portrait_blob(const cv::Mat& crop, const SegmenterSpec& spec) {
  cv::Mat resized;
  cv::resize(crop, resized, spec.input_size, 0.0, 0.0, cv::INTER_LINEAR);
  cv::Mat normalised;
  resized.convertTo(normalised, CV_32FC3);
  normalised -= spec.mean;
  cv::divide(normalised, spec.std, normalised);
  normalised *= spec.pixel_scale;
  return cv::dnn::blobFromImage(normalised);  // NCHW; scale 1, no mean, no swap
}

cv::Mat person_probability(const cv::Mat& logits, int person_channel) {
  if (logits.dims != 4 || logits.size[0] != 1 || logits.size[1] < 2 || logits.type() != CV_32F ||
      person_channel < 0 || person_channel >= logits.size[1]) {
    throw Error("person segmenter: expected float logits [1, C >= 2, H, W] with person channel " +
                std::to_string(person_channel));
  }
  const int channels = logits.size[1];
  const int rows = logits.size[2];
  // One row of H·W logits per channel (a view: cv::dnn outputs are continuous).
  const cv::Mat planes = logits.reshape(1, channels);
  // Softmax, shifted by the per-pixel maximum so exp() cannot overflow on confident logits.
  cv::Mat highest;
  cv::reduce(planes, highest, 0, cv::REDUCE_MAX);
  cv::Mat sum(highest.size(), CV_32F, cv::Scalar(0.0));
  cv::Mat person;
  for (int c = 0; c < channels; ++c) {
    cv::Mat term;
    cv::exp(planes.row(c) - highest, term);
    sum += term;
    if (c == person_channel) {
      person = term;
    }
  }
  cv::divide(person, sum, person);
  return person.reshape(1, rows);
}

std::filesystem::path portrait_network_path(const PortraitSegmenterSettings& settings) {
  const SegmenterSpec spec = find_segmenter(settings.model);
  return (settings.models_dir.empty() ? default_models_dir() : settings.models_dir) / spec.name /
         spec.network.name;
}

PortraitSegmenter::PortraitSegmenter(const PortraitSegmenterSettings& settings)
    : spec_(with_input_size(find_segmenter(settings.model), settings.input_size)),
      settings_(settings) {
  const std::filesystem::path network_path = portrait_network_path(settings);
  check_model_file(network_path, spec_.network, settings.verify_checksums);
  net_ = read_cpu_net(network_path);
}

std::unique_ptr<PortraitSegmenter> make_portrait_segmenter(const PortraitMaskSettings& settings) {
  if (settings.use == PortraitMaskUse::off) {
    return nullptr;
  }
  if (settings.use == PortraitMaskUse::when_present) {
    const std::filesystem::path network = portrait_network_path(settings.segmenter);
    std::error_code ignored;
    if (!std::filesystem::is_regular_file(network, ignored)) {
      spdlog::warn(
          "{}: person segmenter model not found; on frames without depth people keep their "
          "boxes as masks (Semantics.portraitMasks=0 silences this, =1 makes it an error)",
          network.string());
      return nullptr;
    }
  }
  return std::make_unique<PortraitSegmenter>(settings.segmenter);
}

cv::Mat PortraitSegmenter::segment(const cv::Mat& image, const cv::Rect& box) {
  if (image.empty() || (image.type() != CV_8UC3 && image.type() != CV_8UC1)) {
    throw Error("person segmenter " + spec_.name +
                ": the image must be a non-empty 8-bit BGR image");
  }
  const cv::Rect inside = box & cv::Rect({0, 0}, image.size());
  if (inside.empty()) {
    return {};
  }
  const cv::Rect crop = crop_around(inside, settings_.margin, image.size());
  cv::Mat bgr = image(crop);
  if (image.type() == CV_8UC1) {
    cv::cvtColor(bgr, bgr, cv::COLOR_GRAY2BGR);
  }
  net_.setInput(make_portrait_blob(bgr, spec_));
  cv::Mat logits;
  try {
    logits = net_.forward();
  } catch (const cv::Exception& exception) {
    throw Error("person segmenter " + spec_.name +
                ": cv::dnn forward pass failed: " + exception.what());
  }
  // Back to the crop's pixels before thresholding: the probability interpolates smoothly,
  // a thresholded 320x320 mask would come back blocky when the crop is larger.
  cv::Mat probability;
  cv::resize(person_probability(logits, spec_.person_channel), probability, crop.size(), 0.0, 0.0,
             cv::INTER_LINEAR);
  cv::Mat mask;
  cv::compare(probability(inside - crop.tl()), settings_.person_probability, mask, cv::CMP_GT);
  return mask;
}

}  // namespace stillslam
