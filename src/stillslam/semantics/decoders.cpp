#include "stillslam/semantics/decoders.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

std::vector<int> shape_of(const cv::Mat& tensor) {
  std::vector<int> shape;
  for (int axis = 0; axis < tensor.dims; ++axis) {
    shape.push_back(tensor.size[axis]);
  }
  return shape;
}

std::string shape_text(const cv::Mat& tensor) {
  std::string text = "[";
  for (const int extent : shape_of(tensor)) {
    text += (text.size() > 1 ? ", " : "") + std::to_string(extent);
  }
  return text + "]";
}

[[noreturn]] void throw_bad_shape(const char* decoder, const cv::Mat& tensor,
                                  const std::string& expected) {
  throw Error(std::string(decoder) + " decoder: output tensor has shape " + shape_text(tensor) +
              ", expected " + expected + " (wrong model for this decoder, or a different export)");
}

// A tensor of shape [1, rows, cols] or [rows, cols] as a rows × cols view (no copy).
cv::Mat as_matrix(const char* decoder, const cv::Mat& tensor, const std::string& expected) {
  if (tensor.type() != CV_32F || !tensor.isContinuous()) {
    throw_bad_shape(decoder, tensor, expected + " of contiguous float32");
  }
  const std::vector<int> shape = shape_of(tensor);
  if (shape.size() == 2) {
    return tensor;
  }
  if (shape.size() == 3 && shape[0] == 1) {
    return cv::Mat(shape[1], shape[2], CV_32F, const_cast<float*>(tensor.ptr<float>()));
  }
  throw_bad_shape(decoder, tensor, expected);
}

float sigmoid(float x) {
  return 1.0f / (1.0f + std::exp(-x));
}

// Index and value of the largest of `count` scores.
std::pair<int, float> best_class(const float* scores, int count) {
  const float* best = std::max_element(scores, scores + count);
  return {static_cast<int>(best - scores), *best};
}

cv::Rect2f centre_box(float cx, float cy, float width, float height) {
  return {cx - 0.5f * width, cy - 0.5f * height, width, height};
}

}  // namespace

std::vector<Candidate> decode_yolox(const cv::Mat& output, cv::Size input_size,
                                    float score_threshold) {
  constexpr std::array<int, 3> kStrides{8, 16, 32};
  int expected_rows = 0;
  for (const int stride : kStrides) {
    expected_rows += (input_size.width / stride) * (input_size.height / stride);
  }
  const std::string expected = "[1, " + std::to_string(expected_rows) + ", 5 + classes]";
  const cv::Mat rows = as_matrix("YOLOX", output, expected);
  if (rows.rows != expected_rows || rows.cols <= 5) {
    throw_bad_shape("YOLOX", output, expected);
  }
  const int num_classes = rows.cols - 5;
  std::vector<Candidate> candidates;
  int row = 0;
  for (const int stride : kStrides) {
    const int grid_width = input_size.width / stride;
    const int grid_height = input_size.height / stride;
    const auto s = static_cast<float>(stride);
    for (int gy = 0; gy < grid_height; ++gy) {
      for (int gx = 0; gx < grid_width; ++gx, ++row) {
        const float* values = rows.ptr<float>(row);
        const float objectness = values[4];
        if (objectness <= score_threshold) {
          continue;  // score = obj · cls can only be lower
        }
        const auto [class_id, class_score] = best_class(values + 5, num_classes);
        const float score = objectness * class_score;
        if (score <= score_threshold) {
          continue;
        }
        candidates.push_back({class_id,
                              score,
                              centre_box((values[0] + static_cast<float>(gx)) * s,
                                         (values[1] + static_cast<float>(gy)) * s,
                                         std::exp(values[2]) * s, std::exp(values[3]) * s),
                              {}});
      }
    }
  }
  return candidates;
}

std::vector<Candidate> decode_darknet(std::span<const cv::Mat> outputs, cv::Size input_size,
                                      float score_threshold) {
  std::vector<Candidate> candidates;
  const auto width = static_cast<float>(input_size.width);
  const auto height = static_cast<float>(input_size.height);
  for (const cv::Mat& output : outputs) {
    const cv::Mat rows = as_matrix("Darknet", output, "[rows, 5 + classes]");
    if (rows.cols <= 5) {
      throw_bad_shape("Darknet", output, "[rows, 5 + classes]");
    }
    const int num_classes = rows.cols - 5;
    for (int row = 0; row < rows.rows; ++row) {
      const float* values = rows.ptr<float>(row);
      const auto [class_id, score] = best_class(values + 5, num_classes);
      if (score <= score_threshold) {
        continue;
      }
      candidates.push_back(
          {class_id,
           score,
           centre_box(values[0] * width, values[1] * height, values[2] * width, values[3] * height),
           {}});
    }
  }
  return candidates;
}

std::vector<Candidate> decode_fastestdet(const cv::Mat& output, cv::Size input_size,
                                         float score_threshold) {
  const std::string expected = "[1, 5 + classes, grid height, grid width]";
  const std::vector<int> shape = shape_of(output);
  if (output.type() != CV_32F || !output.isContinuous() || shape.size() != 4 || shape[0] != 1 ||
      shape[1] <= 5) {
    throw_bad_shape("FastestDet", output, expected);
  }
  const int channels = shape[1];
  const int grid_height = shape[2];
  const int grid_width = shape[3];
  const int num_classes = channels - 5;
  const int plane = grid_height * grid_width;
  const float* data = output.ptr<float>();
  std::vector<float> class_scores(static_cast<size_t>(num_classes));
  std::vector<Candidate> candidates;
  for (int gy = 0; gy < grid_height; ++gy) {
    for (int gx = 0; gx < grid_width; ++gx) {
      const int cell = gy * grid_width + gx;
      const auto channel = [&](int c) { return data[c * plane + cell]; };
      for (int c = 0; c < num_classes; ++c) {
        class_scores[static_cast<size_t>(c)] = channel(5 + c);
      }
      const auto [class_id, class_score] = best_class(class_scores.data(), num_classes);
      const float objectness = channel(0);
      if (objectness <= 0.0f || class_score <= 0.0f) {
        continue;
      }
      const float score = std::pow(objectness, 0.6f) * std::pow(class_score, 0.4f);
      if (score <= score_threshold) {
        continue;
      }
      const float cx = (static_cast<float>(gx) + std::tanh(channel(1))) / grid_width;
      const float cy = (static_cast<float>(gy) + std::tanh(channel(2))) / grid_height;
      const float width = sigmoid(channel(3));
      const float height = sigmoid(channel(4));
      candidates.push_back({class_id,
                            score,
                            centre_box(cx * input_size.width, cy * input_size.height,
                                       width * input_size.width, height * input_size.height),
                            {}});
    }
  }
  return candidates;
}

std::vector<Candidate> decode_yolo_fastestv2(const cv::Mat& output, cv::Size input_size,
                                             float score_threshold,
                                             const YoloFastestV2Anchors& anchors) {
  constexpr int kAnchors = 3;
  int expected_rows = 0;
  for (const int stride : anchors.strides) {
    expected_rows += (input_size.width / stride) * (input_size.height / stride);
  }
  const std::string expected =
      "[" + std::to_string(expected_rows) + ", " + std::to_string(5 * kAnchors) + " + classes]";
  const cv::Mat rows = as_matrix("Yolo-FastestV2", output, expected);
  if (rows.rows != expected_rows || rows.cols <= 5 * kAnchors) {
    throw_bad_shape("Yolo-FastestV2", output, expected);
  }
  const int num_classes = rows.cols - 5 * kAnchors;
  std::vector<Candidate> candidates;
  int row = 0;
  for (size_t level = 0; level < anchors.strides.size(); ++level) {
    const int stride = anchors.strides[level];
    const auto s = static_cast<float>(stride);
    const int grid_width = input_size.width / stride;
    const int grid_height = input_size.height / stride;
    for (int gy = 0; gy < grid_height; ++gy) {
      for (int gx = 0; gx < grid_width; ++gx, ++row) {
        const float* values = rows.ptr<float>(row);
        const auto [class_id, class_score] = best_class(values + 5 * kAnchors, num_classes);
        for (int a = 0; a < kAnchors; ++a) {
          const float score = values[4 * kAnchors + a] * class_score;
          if (score <= score_threshold) {
            continue;
          }
          const float* box = values + 4 * a;
          const cv::Size2f anchor = anchors.sizes[level][static_cast<size_t>(a)];
          candidates.push_back({class_id,
                                score,
                                centre_box((box[0] * 2.0f - 0.5f + static_cast<float>(gx)) * s,
                                           (box[1] * 2.0f - 0.5f + static_cast<float>(gy)) * s,
                                           (box[2] * 2.0f) * (box[2] * 2.0f) * anchor.width,
                                           (box[3] * 2.0f) * (box[3] * 2.0f) * anchor.height),
                                {}});
        }
      }
    }
  }
  return candidates;
}

std::vector<Candidate> decode_yolov5(const cv::Mat& output, int num_classes,
                                     int num_mask_coefficients, float score_threshold) {
  const int channels = 5 + num_classes + num_mask_coefficients;
  const std::string expected = "[1, anchors, " + std::to_string(channels) + "]";
  const cv::Mat rows = as_matrix("YOLOv5", output, expected);
  if (rows.cols != channels) {
    throw_bad_shape("YOLOv5", output, expected);
  }
  std::vector<Candidate> candidates;
  for (int row = 0; row < rows.rows; ++row) {
    const float* values = rows.ptr<float>(row);
    const float objectness = values[4];
    if (objectness <= score_threshold) {
      continue;
    }
    const auto [class_id, class_score] = best_class(values + 5, num_classes);
    const float score = objectness * class_score;
    if (score <= score_threshold) {
      continue;
    }
    const float* coefficients = values + 5 + num_classes;
    candidates.push_back({class_id,
                          score,
                          centre_box(values[0], values[1], values[2], values[3]),
                          {coefficients, coefficients + num_mask_coefficients}});
  }
  return candidates;
}

std::vector<Candidate> decode_yolov8(const cv::Mat& output, int num_classes,
                                     int num_mask_coefficients, float score_threshold) {
  const int channels = 4 + num_classes + num_mask_coefficients;
  const std::string expected = "[1, " + std::to_string(channels) + ", anchors]";
  const cv::Mat by_channel = as_matrix("YOLOv8", output, expected);
  if (by_channel.rows != channels) {
    throw_bad_shape("YOLOv8", output, expected);
  }
  const int anchors = by_channel.cols;
  const float* data = by_channel.ptr<float>();
  const auto at = [&](int channel, int anchor) { return data[channel * anchors + anchor]; };
  std::vector<Candidate> candidates;
  for (int anchor = 0; anchor < anchors; ++anchor) {
    int class_id = 0;
    float score = at(4, anchor);
    for (int c = 1; c < num_classes; ++c) {
      if (at(4 + c, anchor) > score) {
        score = at(4 + c, anchor);
        class_id = c;
      }
    }
    if (score <= score_threshold) {
      continue;
    }
    Candidate candidate{class_id,
                        score,
                        centre_box(at(0, anchor), at(1, anchor), at(2, anchor), at(3, anchor)),
                        {}};
    candidate.mask_coefficients.reserve(static_cast<size_t>(num_mask_coefficients));
    for (int k = 0; k < num_mask_coefficients; ++k) {
      candidate.mask_coefficients.push_back(at(4 + num_classes + k, anchor));
    }
    candidates.push_back(std::move(candidate));
  }
  return candidates;
}

cv::Mat decode_instance_mask(const cv::Mat& prototypes, std::span<const float> coefficients,
                             const cv::Rect2f& input_box, const ImageTransform& transform,
                             const cv::Rect& image_roi, float threshold) {
  const std::vector<int> shape = shape_of(prototypes);
  const std::string expected = "[1, " + std::to_string(coefficients.size()) + ", mh, mw]";
  if (prototypes.type() != CV_32F || !prototypes.isContinuous() || shape.size() != 4 ||
      shape[0] != 1 || shape[1] != static_cast<int>(coefficients.size())) {
    throw_bad_shape("YOLO-seg prototype", prototypes, expected);
  }
  if (image_roi.empty()) {
    return {};
  }
  const int proto_height = shape[2];
  const int proto_width = shape[3];
  const cv::Mat protos(shape[1], proto_height * proto_width, CV_32F,
                       const_cast<float*>(prototypes.ptr<float>()));
  const cv::Mat weights(1, shape[1], CV_32F, const_cast<float*>(coefficients.data()));
  cv::Mat logits = weights * protos;  // 1 × (mh·mw)
  logits = logits.reshape(1, proto_height);
  cv::Mat probability;
  cv::exp(-logits, probability);
  probability = 1.0 / (1.0 + probability);

  // Image pixel centre (u + 0.5) → input x = (u + 0.5)·sx + ox → prototype pixel coordinate
  // x·kx − 0.5; warpAffine samples that bilinearly for every pixel of the ROI.
  const float to_proto_x = static_cast<float>(proto_width) / transform.input_size.width;
  const float to_proto_y = static_cast<float>(proto_height) / transform.input_size.height;
  const double ax = static_cast<double>(transform.scale_x) * to_proto_x;
  const double ay = static_cast<double>(transform.scale_y) * to_proto_y;
  const cv::Matx23d image_to_proto(
      ax, 0.0,
      (image_roi.x + 0.5) * ax + static_cast<double>(transform.offset_x) * to_proto_x - 0.5, 0.0,
      ay, (image_roi.y + 0.5) * ay + static_cast<double>(transform.offset_y) * to_proto_y - 0.5);
  cv::Mat sampled;
  cv::warpAffine(probability, sampled, image_to_proto, image_roi.size(),
                 cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat mask = sampled > threshold;

  // Cropped to the box at image resolution, as Ultralytics' retina_masks mode does (cropping
  // at prototype resolution first would lose up to a prototype pixel, 2-4 image pixels, at
  // each box edge). The ROI is the box rounded outward, so its border pixels whose centre
  // lies outside the box go too.
  const cv::Rect2f image_box = transform.to_image(input_box);
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      const cv::Point2f centre(static_cast<float>(image_roi.x + x) + 0.5f,
                               static_cast<float>(image_roi.y + y) + 0.5f);
      if (!image_box.contains(centre)) {
        mask.at<unsigned char>(y, x) = 0;
      }
    }
  }
  return mask;
}

}  // namespace stillslam
