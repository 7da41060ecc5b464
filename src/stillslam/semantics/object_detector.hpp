#pragma once
// One interface for every object detector, and the factory that builds one from settings.
//
// Threads: cv::dnn runs its layers on OpenCV's parallel_for_, which in Debian's OpenCV is TBB;
// cv::setNumThreads() resizes that one process-wide pool, so it limits ORB extraction and every
// other OpenCV call as much as detection. The detector therefore never calls it: whoever owns
// the threads (the system) decides, e.g. cv::setNumThreads(1) in a detection thread would also
// serialise the tracker's OpenCV work. See the semantics report for measured forward times.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/semantics/detection.hpp"
#include "stillslam/semantics/model_registry.hpp"

namespace stillslam {

struct DetectorSettings {
  std::string model = "yolox_nano";        // Semantics.model: a name from model_registry()
  std::filesystem::path models_dir{};      // Semantics.modelsDir; empty = default_models_dir()
  std::optional<float> score_threshold{};  // Semantics.scoreThreshold; unset = the model's default
  float nms_iou_threshold = 0.45f;         // Semantics.nmsThreshold: per-class NMS IoU
  cv::Size input_size{};                   // 0×0 = the model's native
  // Semantics.trimPadding: letterboxed models that take any size (YOLOX, Ultralytics) get an
  // input that is the native one with the letterbox's padding trimmed to the next multiple of
  // 32 (640×480 at 416: 416×320, not 416×416). The image's scale is the same, so are the boxes
  // (within a fraction of a pixel); the network has about a quarter less to compute.
  bool trim_padding = true;
  float mask_threshold = 0.5f;   // Semantics.maskThreshold: YOLO-seg mask probability
  int max_detections = 100;      // per image, highest scores kept
  bool verify_checksums = true;  // sha256 of registry files before loading
  // Semantics.waitBudgetMs: in real-time mode, how long tracking waits for its own frame's
  // detections before it takes the newest earlier ones carried forward.
  double wait_budget_ms = 15.0;
};

class ObjectDetector {
 public:
  virtual ~ObjectDetector() = default;
  ObjectDetector() = default;
  ObjectDetector(const ObjectDetector&) = delete;
  ObjectDetector& operator=(const ObjectDetector&) = delete;

  // Objects in `bgr` (CV_8UC3; CV_8UC1 is accepted as grey), in its pixel coordinates,
  // highest score first. Not thread-safe: use one detector per thread.
  virtual std::vector<Detection> detect(const cv::Mat& bgr) = 0;

  [[nodiscard]] virtual const ModelSpec& model() const = 0;
  [[nodiscard]] virtual const std::vector<std::string>& class_names() const = 0;
  [[nodiscard]] virtual cv::Size input_size() const = 0;
};

// Post-processing shared by every cv::dnn backend, from the network's raw outputs (in the
// order of `output_names`-independent shapes: the 4-D prototype tensor of a -seg model is
// found by its shape) to final detections in image pixels: decode, score threshold, per-class
// NMS, inverse letterbox, clipping to the image, masks. Exposed so tests can drive it with
// hand-made tensors.
struct PostprocessSettings {
  float score_threshold = 0.25f;
  float nms_iou_threshold = 0.45f;
  float mask_threshold = 0.5f;
  int max_detections = 100;
};
std::vector<Detection> postprocess_detections(DecoderKind decoder,
                                              const std::vector<cv::Mat>& outputs,
                                              const ImageTransform& transform,
                                              const std::vector<std::string>& class_names,
                                              const PostprocessSettings& settings);

// Builds the detector `settings.model` names from the files in its models dir. Throws
// stillslam::Error naming the file when one is missing, fails its sha256, or cv::dnn cannot
// read it, and naming the setting for an unknown model or an input size the model cannot take.
std::unique_ptr<ObjectDetector> make_detector(const DetectorSettings& settings);

}  // namespace stillslam
