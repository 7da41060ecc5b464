#include "stillslam/semantics/object_detector.hpp"

#include <algorithm>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "stillslam/semantics/coco_classes.hpp"
#include "stillslam/semantics/decoders.hpp"
#include "stillslam/semantics/dnn_net.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr int kMaskCoefficients = 32;  // Ultralytics -seg heads

// The prediction tensor and, for -seg models, the [1, 32, mh, mw] prototypes (told apart by
// shape, since exporters name and order outputs differently).
struct SegmentationOutputs {
  const cv::Mat* predictions = nullptr;
  const cv::Mat* prototypes = nullptr;
};

SegmentationOutputs split_outputs(DecoderKind decoder, const std::vector<cv::Mat>& outputs) {
  SegmentationOutputs split;
  for (const cv::Mat& output : outputs) {
    if (has_mask_head(decoder) && output.dims == 4) {
      split.prototypes = &output;
    } else if (split.predictions == nullptr) {
      split.predictions = &output;
    }
  }
  if (split.predictions == nullptr || (has_mask_head(decoder) && split.prototypes == nullptr)) {
    throw Error(std::string(to_string(decoder)) + " decoder: the network gave " +
                std::to_string(outputs.size()) + " output(s), expected " +
                (has_mask_head(decoder) ? "predictions and [1, 32, mh, mw] prototypes"
                                        : "one prediction tensor"));
  }
  return split;
}

std::vector<Candidate> decode(DecoderKind decoder, const std::vector<cv::Mat>& outputs,
                              cv::Size input_size, int num_classes, float score_threshold) {
  switch (decoder) {
    case DecoderKind::yolox:
      return decode_yolox(*split_outputs(decoder, outputs).predictions, input_size,
                          score_threshold);
    case DecoderKind::darknet_yolo:
      return decode_darknet(outputs, input_size, score_threshold);
    case DecoderKind::fastestdet:
      return decode_fastestdet(*split_outputs(decoder, outputs).predictions, input_size,
                               score_threshold);
    case DecoderKind::yolo_fastestv2:
      return decode_yolo_fastestv2(*split_outputs(decoder, outputs).predictions, input_size,
                                   score_threshold);
    case DecoderKind::yolov5:
    case DecoderKind::yolov5_seg:
      return decode_yolov5(*split_outputs(decoder, outputs).predictions, num_classes,
                           has_mask_head(decoder) ? kMaskCoefficients : 0, score_threshold);
    case DecoderKind::yolov8:
    case DecoderKind::yolov8_seg:
      return decode_yolov8(*split_outputs(decoder, outputs).predictions, num_classes,
                           has_mask_head(decoder) ? kMaskCoefficients : 0, score_threshold);
  }
  throw Error("unhandled detector decoder");
}

cv::Rect2f clip_to_image(const cv::Rect2f& box, cv::Size image_size) {
  return box & cv::Rect2f(0.0f, 0.0f, static_cast<float>(image_size.width),
                          static_cast<float>(image_size.height));
}

bool is_letterbox(ResizeMode mode) {
  return mode == ResizeMode::letterbox_top_left || mode == ResizeMode::letterbox_centered;
}

class DnnDetector final : public ObjectDetector {
 public:
  DnnDetector(ModelSpec spec, const DetectorSettings& settings)
      : spec_(std::move(spec)),
        input_size_(checked_input_size("detector", spec_.name, spec_.input_size,
                                       spec_.fixed_input_size, settings.input_size, 32,
                                       "the largest stride")),
        trim_padding_(settings.trim_padding && settings.input_size == cv::Size() &&
                      !spec_.fixed_input_size && is_letterbox(spec_.input_format.resize)) {
    const std::filesystem::path folder =
        (settings.models_dir.empty() ? default_models_dir() : settings.models_dir) / spec_.name;
    const std::filesystem::path network_path = folder / spec_.network.name;
    const std::filesystem::path names_path = folder / spec_.class_names.name;
    check_model_file(network_path, spec_.network, settings.verify_checksums);
    check_model_file(names_path, spec_.class_names, settings.verify_checksums);
    std::filesystem::path config_path;
    if (spec_.config) {
      config_path = folder / spec_.config->name;
      check_model_file(config_path, *spec_.config, settings.verify_checksums);
    }
    class_names_ = load_class_names(names_path);

    net_ = read_cpu_net(network_path, config_path);
    output_names_ = net_.getUnconnectedOutLayersNames();

    postprocess_.score_threshold = settings.score_threshold.value_or(spec_.default_score_threshold);
    postprocess_.nms_iou_threshold = settings.nms_iou_threshold;
    postprocess_.mask_threshold = settings.mask_threshold;
    postprocess_.max_detections = settings.max_detections;
  }

  std::vector<Detection> detect(const cv::Mat& image) override {
    if (image.empty() || (image.type() != CV_8UC3 && image.type() != CV_8UC1)) {
      throw Error("detector " + spec_.name + ": the image must be a non-empty 8-bit BGR image");
    }
    cv::Mat bgr = image;
    if (image.type() == CV_8UC1) {
      cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
    }
    const cv::Size input =
        trim_padding_ ? trimmed_letterbox_size(bgr.size(), input_size_) : input_size_;
    const ImageTransform transform =
        make_image_transform(spec_.input_format.resize, bgr.size(), input);
    net_.setInput(make_input_blob(bgr, transform, spec_.input_format));
    std::vector<cv::Mat> outputs;
    try {
      net_.forward(outputs, output_names_);
    } catch (const cv::Exception& exception) {
      throw Error("detector " + spec_.name + ": cv::dnn forward pass failed at input " +
                  std::to_string(input.width) + "x" + std::to_string(input.height) + ": " +
                  exception.what());
    }
    return postprocess_detections(spec_.decoder, outputs, transform, class_names_, postprocess_);
  }

  [[nodiscard]] const ModelSpec& model() const override { return spec_; }
  [[nodiscard]] const std::vector<std::string>& class_names() const override {
    return class_names_;
  }
  [[nodiscard]] cv::Size input_size() const override { return input_size_; }

 private:
  ModelSpec spec_;
  cv::Size input_size_;
  bool trim_padding_;
  std::vector<std::string> class_names_;
  cv::dnn::Net net_;
  std::vector<std::string> output_names_;
  PostprocessSettings postprocess_;
};

}  // namespace

std::vector<Detection> postprocess_detections(DecoderKind decoder,
                                              const std::vector<cv::Mat>& outputs,
                                              const ImageTransform& transform,
                                              const std::vector<std::string>& class_names,
                                              const PostprocessSettings& settings) {
  const int num_classes = static_cast<int>(class_names.size());
  std::vector<Candidate> kept = suppress_non_maxima(
      decode(decoder, outputs, transform.input_size, num_classes, settings.score_threshold),
      settings.nms_iou_threshold, settings.max_detections);
  const cv::Mat* prototypes =
      has_mask_head(decoder) ? split_outputs(decoder, outputs).prototypes : nullptr;

  std::vector<Detection> detections;
  detections.reserve(kept.size());
  for (const Candidate& candidate : kept) {
    if (candidate.class_id < 0 || candidate.class_id >= num_classes) {
      throw Error(std::string(to_string(decoder)) + " decoder: class index " +
                  std::to_string(candidate.class_id) + " but the names file lists " +
                  std::to_string(num_classes) + " classes");
    }
    Detection detection;
    detection.class_id = candidate.class_id;
    detection.class_name = class_names[static_cast<size_t>(candidate.class_id)];
    detection.score = candidate.score;
    detection.box = clip_to_image(transform.to_image(candidate.box), transform.image_size);
    if (detection.box.area() <= 0.0f) {
      continue;
    }
    if (prototypes != nullptr) {
      detection.mask_roi = pixel_rect(detection.box, transform.image_size);
      detection.mask = decode_instance_mask(*prototypes, candidate.mask_coefficients, candidate.box,
                                            transform, detection.mask_roi, settings.mask_threshold);
    }
    detections.push_back(std::move(detection));
  }
  return detections;
}

std::unique_ptr<ObjectDetector> make_detector(const DetectorSettings& settings) {
  return std::make_unique<DnnDetector>(find_model(settings.model), settings);
}

}  // namespace stillslam
