#include "stillslam/semantics/image_transform.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

namespace stillslam {

cv::Rect ImageTransform::content_rect() const {
  const int x = static_cast<int>(std::lround(offset_x));
  const int y = static_cast<int>(std::lround(offset_y));
  const int width = static_cast<int>(std::lround(static_cast<float>(image_size.width) * scale_x));
  const int height = static_cast<int>(std::lround(static_cast<float>(image_size.height) * scale_y));
  return cv::Rect(x, y, width, height) & cv::Rect(cv::Point(), input_size);
}

cv::Rect2f ImageTransform::to_image(const cv::Rect2f& input_box) const {
  return {(input_box.x - offset_x) / scale_x, (input_box.y - offset_y) / scale_y,
          input_box.width / scale_x, input_box.height / scale_y};
}

cv::Rect2f ImageTransform::to_input(const cv::Rect2f& image_box) const {
  return {image_box.x * scale_x + offset_x, image_box.y * scale_y + offset_y,
          image_box.width * scale_x, image_box.height * scale_y};
}

ImageTransform make_image_transform(ResizeMode mode, cv::Size image_size, cv::Size input_size) {
  ImageTransform transform;
  transform.image_size = image_size;
  transform.input_size = input_size;
  const float sx = static_cast<float>(input_size.width) / static_cast<float>(image_size.width);
  const float sy = static_cast<float>(input_size.height) / static_cast<float>(image_size.height);
  if (mode == ResizeMode::stretch) {
    transform.scale_x = sx;
    transform.scale_y = sy;
    return transform;
  }
  const float scale = std::min(sx, sy);
  // The resized content has whole-pixel size; using that size's exact ratio keeps the inverse
  // mapping consistent with what the network saw.
  const int width = std::max(1, static_cast<int>(std::lround(image_size.width * scale)));
  const int height = std::max(1, static_cast<int>(std::lround(image_size.height * scale)));
  transform.scale_x = static_cast<float>(width) / static_cast<float>(image_size.width);
  transform.scale_y = static_cast<float>(height) / static_cast<float>(image_size.height);
  if (mode == ResizeMode::letterbox_centered) {
    transform.offset_x = static_cast<float>((input_size.width - width) / 2);
    transform.offset_y = static_cast<float>((input_size.height - height) / 2);
  }
  return transform;
}

cv::Mat make_input_blob(const cv::Mat& bgr, const ImageTransform& transform,
                        const InputFormat& format) {
  const int interpolation =
      format.interpolation == ResizeInterpolation::area ? cv::INTER_AREA : cv::INTER_LINEAR;
  const cv::Rect content = transform.content_rect();
  cv::Mat input;
  if (content.size() == transform.input_size) {
    cv::resize(bgr, input, transform.input_size, 0.0, 0.0, interpolation);
  } else {
    input = cv::Mat(transform.input_size, CV_8UC3, cv::Scalar::all(format.pad_value));
    cv::Mat resized;
    cv::resize(bgr, resized, content.size(), 0.0, 0.0, interpolation);
    resized.copyTo(input(content));
  }
  return cv::dnn::blobFromImage(input, format.pixel_scale, transform.input_size, cv::Scalar(),
                                format.swap_rb, false, CV_32F);
}

cv::Size trimmed_letterbox_size(cv::Size image, cv::Size native) {
  const double scale = std::min(static_cast<double>(native.width) / image.width,
                                static_cast<double>(native.height) / image.height);
  const auto round_up = [](double length, int limit) {
    constexpr int kStride = 32;
    const int rounded = static_cast<int>(std::ceil(std::round(length) / kStride)) * kStride;
    return std::min(rounded, limit);
  };
  return {round_up(image.width * scale, native.width),
          round_up(image.height * scale, native.height)};
}

}  // namespace stillslam
