#pragma once
// The models stillslam knows: which files, which decoder, which input, for the detectors and
// for the person segmenter. Mirrors models/manifest.json at the repository root (a test checks
// that the two agree).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/semantics/image_transform.hpp"

namespace stillslam {

enum class DecoderKind {
  yolox,           // Megvii YOLOX ONNX
  darknet_yolo,    // Darknet cfg + weights (YOLOv3/v4-style YOLO layers, Yolo-Fastest)
  fastestdet,      // dog-qiuqiu FastestDet ONNX
  yolo_fastestv2,  // Yolo-FastestV2 ONNX (hpc203 export)
  yolov5,          // Ultralytics YOLOv5 ONNX, detection
  yolov5_seg,      // Ultralytics YOLOv5 ONNX, instance segmentation
  yolov8,          // Ultralytics YOLOv8 ONNX, detection
  yolov8_seg,      // Ultralytics YOLOv8 ONNX, instance segmentation
};

std::string_view to_string(DecoderKind kind);
// Throws stillslam::Error for an unknown name.
DecoderKind parse_decoder_kind(std::string_view name);
bool has_mask_head(DecoderKind kind);

struct ModelFile {
  std::string name;    // inside the model's folder
  std::string sha256;  // lower-case hex; empty for user-supplied models
};

struct ModelSpec {
  std::string name;  // also the folder under the models dir
  DecoderKind decoder = DecoderKind::yolox;
  ModelFile network;                // .onnx, or the Darknet .weights
  std::optional<ModelFile> config;  // the Darknet .cfg
  ModelFile class_names;            // one class a line
  cv::Size input_size;              // native network input (width, height)
  bool fixed_input_size = false;    // the export only accepts input_size
  InputFormat input_format;
  float default_score_threshold = 0.25f;
};

// Every model stillslam can run: the shipped ones (yolox_nano is the default) and the
// Ultralytics exports a user may add (yolov5n, yolov5n-seg, yolov8n, yolov8n-seg), which have
// no checksum because the user exports them.
std::vector<ModelSpec> model_registry();

// Throws stillslam::Error listing the known names when `name` is not one of them.
ModelSpec find_model(std::string_view name);

// A person segmenter: a portrait network run on one person's box crop (manifest kind
// "person_segmenter"). input = ((bgr - mean) / std) * pixel_scale, stretched to input_size;
// the output is [1, classes, H, W] logits at the input size.
struct SegmenterSpec {
  std::string name;  // also the folder under the models dir
  ModelFile network;
  cv::Size input_size;
  bool fixed_input_size = true;
  cv::Scalar mean;  // per channel, B G R, on 0-255 values
  cv::Scalar std;   // per channel, B G R, divides after the mean
  double pixel_scale = 1.0;
  int person_channel = 1;  // the output channel of "person"; the other is background
};

// The shipped person segmenters (sinet_portrait).
std::vector<SegmenterSpec> segmenter_registry();

// Throws stillslam::Error listing the known names when `name` is not one of them.
SegmenterSpec find_segmenter(std::string_view name);

// Checks one file of a registry model before cv::dnn reads it: throws stillslam::Error naming
// `path` when it is missing, or (verify_checksum, and the registry knows its sha256) when its
// sha256 differs: a truncated download that cv::dnn may still load without complaint.
void check_model_file(const std::filesystem::path& path, const ModelFile& file,
                      bool verify_checksum);

// Where models live when nothing is given: $STILLSLAM_MODELS_DIR, else the first existing of
// <source>/models/cache (where scripts/download_models.sh puts them) and <source>/../shared/models
// (the read-only copy beside the repository), where <source> is the repository the binary was
// built from. Throws stillslam::Error listing the places tried when none exists.
std::filesystem::path default_models_dir();

}  // namespace stillslam
