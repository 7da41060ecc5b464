#pragma once
// How an image becomes a network input (resize/letterbox, colour order, scaling) and how boxes
// come back: every backend decodes in network-input pixels and maps through the same inverse.
#include <opencv2/core.hpp>

namespace stillslam {

enum class ResizeMode {
  stretch,             // resize to the input size, aspect ratio not kept (Darknet, FastestDet)
  letterbox_top_left,  // keep aspect, image in the top-left corner, pad 114 (YOLOX)
  letterbox_centered,  // keep aspect, image centred, pad 114 (Ultralytics YOLOv5/YOLOv8)
};

enum class ResizeInterpolation { linear, area };

struct InputFormat {
  ResizeMode resize = ResizeMode::stretch;
  ResizeInterpolation interpolation = ResizeInterpolation::linear;
  bool swap_rb = false;      // feed RGB instead of the image's BGR
  double pixel_scale = 1.0;  // multiplies 0-255 values (1/255 for most models)
  double pad_value = 114.0;  // grey of the letterbox border
};

// input = (image - offset) * scale, per axis: x_in = x_img * scale_x + offset_x.
struct ImageTransform {
  cv::Size image_size;
  cv::Size input_size;
  float scale_x = 1.0f;
  float scale_y = 1.0f;
  float offset_x = 0.0f;
  float offset_y = 0.0f;

  // The image region, in network-input pixels, that holds image content (the rest is padding).
  [[nodiscard]] cv::Rect content_rect() const;
  [[nodiscard]] cv::Rect2f to_image(const cv::Rect2f& input_box) const;
  [[nodiscard]] cv::Rect2f to_input(const cv::Rect2f& image_box) const;
};

ImageTransform make_image_transform(ResizeMode mode, cv::Size image_size, cv::Size input_size);

// The letterbox input of a `native`-sized network for `image` with the padding beyond the next
// multiple of 32 (the largest stride) trimmed: the image keeps the scale `native` gives it
// (640x480 into 416x416: 416x320).
cv::Size trimmed_letterbox_size(cv::Size image, cv::Size native);

// The NCHW float blob for `bgr` (CV_8UC3) under `transform` and `format`.
cv::Mat make_input_blob(const cv::Mat& bgr, const ImageTransform& transform,
                        const InputFormat& format);

}  // namespace stillslam
