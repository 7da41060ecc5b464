#include "stillslam/semantics/model_registry.hpp"

#include <array>
#include <cstdlib>
#include <utility>

#include "stillslam/semantics/sha256.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/source_tree.hpp"

namespace stillslam {
namespace {

constexpr std::array<std::pair<DecoderKind, std::string_view>, 8> kDecoderNames = {{
    {DecoderKind::yolox, "yolox"},
    {DecoderKind::darknet_yolo, "darknet_yolo"},
    {DecoderKind::fastestdet, "fastestdet"},
    {DecoderKind::yolo_fastestv2, "yolo_fastestv2"},
    {DecoderKind::yolov5, "yolov5"},
    {DecoderKind::yolov5_seg, "yolov5_seg"},
    {DecoderKind::yolov8, "yolov8"},
    {DecoderKind::yolov8_seg, "yolov8_seg"},
}};

constexpr std::string_view kCocoNamesSha256 =
    "634a1132eb33f8091d60f2c346ababe8b905ae08387037aed883953b7329af84";

InputFormat raw_bgr_letterbox_top_left() {
  // YOLOX >= 0.1.1 exports: BGR, 0-255, no mean/std.
  return {ResizeMode::letterbox_top_left, ResizeInterpolation::linear, false, 1.0, 114.0};
}

InputFormat darknet_format() {
  return {ResizeMode::stretch, ResizeInterpolation::linear, true, 1.0 / 255.0, 0.0};
}

InputFormat ultralytics_format() {
  return {ResizeMode::letterbox_centered, ResizeInterpolation::linear, true, 1.0 / 255.0, 114.0};
}

ModelSpec ultralytics_model(std::string name, DecoderKind decoder) {
  ModelSpec spec;
  spec.network = {name + ".onnx", ""};
  spec.class_names = {"coco.names", std::string(kCocoNamesSha256)};
  spec.name = std::move(name);
  spec.decoder = decoder;
  spec.input_size = {640, 640};
  spec.input_format = ultralytics_format();
  spec.default_score_threshold = 0.25f;
  return spec;
}

template <typename Spec>
Spec find_by_name(std::vector<Spec> specs, std::string_view name, const std::string& what) {
  std::string known;
  for (Spec& spec : specs) {
    if (spec.name == name) {
      return std::move(spec);
    }
    known += (known.empty() ? "" : ", ") + spec.name;
  }
  throw Error("unknown " + what + " '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace

std::string_view to_string(DecoderKind kind) {
  for (const auto& [candidate, name] : kDecoderNames) {
    if (candidate == kind) {
      return name;
    }
  }
  return "unknown";
}

DecoderKind parse_decoder_kind(std::string_view name) {
  std::string known;
  for (const auto& [kind, candidate] : kDecoderNames) {
    if (candidate == name) {
      return kind;
    }
    known += (known.empty() ? "" : ", ") + std::string(candidate);
  }
  throw Error("unknown detector decoder '" + std::string(name) + "' (known: " + known + ")");
}

bool has_mask_head(DecoderKind kind) {
  return kind == DecoderKind::yolov5_seg || kind == DecoderKind::yolov8_seg;
}

std::vector<ModelSpec> model_registry() {
  std::vector<ModelSpec> models;

  ModelSpec yolox;
  yolox.name = "yolox_nano";
  yolox.decoder = DecoderKind::yolox;
  yolox.network = {"yolox_nano.onnx",
                   "d39bee73564e338080378b0ad567fbb40e818b55bbfaf971de82a0267ed16b8a"};
  yolox.class_names = {"coco.names", std::string(kCocoNamesSha256)};
  yolox.input_size = {416, 416};
  yolox.input_format = raw_bgr_letterbox_top_left();
  // Recall first: a missed person costs SLAM far more than a spurious box, which the class
  // policy and the geometric checks still judge. 0.2 keeps bus.jpg's half-visible person (0.25).
  yolox.default_score_threshold = 0.2f;
  models.push_back(yolox);

  ModelSpec xl;
  xl.name = "yolo_fastest_1.1_xl";
  xl.decoder = DecoderKind::darknet_yolo;
  xl.network = {"yolo-fastest-1.1-xl.weights",
                "fac5fb41786c1f38f04972a658443b189f48720d7d117f9a044100e98a35b0c5"};
  xl.config = ModelFile{"yolo-fastest-1.1-xl.cfg",
                        "c458427acc4fbeabceff4528ef7b65b066c0308ce599460f8ba299eba63abad3"};
  xl.class_names = {"coco.names", std::string(kCocoNamesSha256)};
  xl.input_size = {320, 320};
  xl.input_format = darknet_format();
  xl.default_score_threshold = 0.25f;
  models.push_back(xl);

  ModelSpec body;
  body.name = "yolo_fastest_1.1_body";
  body.decoder = DecoderKind::darknet_yolo;
  body.network = {"yolo-fastest-1.1_body.weights",
                  "5bbb6d878f6e2eb3deee39e91dc6f9b39700e99ec83fa94d258670a554949728"};
  body.config = ModelFile{"yolo-fastest-1.1_body.cfg",
                          "045b8e276ebe3924474da8c866b7e709159ea067137b5d66bf9dd560411b2c1a"};
  body.class_names = {"body.names",
                      "9e2ec912af5dff2a72300863864fc4da04e81999339d9fac5c7590ba8a3f4e11"};
  body.input_size = {320, 320};
  body.input_format = darknet_format();
  body.default_score_threshold = 0.25f;
  models.push_back(body);

  ModelSpec fastestdet;
  fastestdet.name = "fastestdet";
  fastestdet.decoder = DecoderKind::fastestdet;
  fastestdet.network = {"FastestDet.onnx",
                        "31cb14c017fce347cb4c846ec62fdf00d76bb3beecdf4be21e7116ac67feb880"};
  fastestdet.class_names = {"coco.names", std::string(kCocoNamesSha256)};
  fastestdet.input_size = {352, 352};
  fastestdet.fixed_input_size = true;
  fastestdet.input_format = {ResizeMode::stretch, ResizeInterpolation::area, false, 1.0 / 255.0,
                             0.0};
  // obj^0.6 · cls^0.4 stays high on background cells: FastestDet's own demo uses 0.65; 0.5
  // still keeps its real detections while cutting most of the background boxes.
  fastestdet.default_score_threshold = 0.5f;
  models.push_back(fastestdet);

  ModelSpec fastestv2;
  fastestv2.name = "yolo_fastestv2";
  fastestv2.decoder = DecoderKind::yolo_fastestv2;
  fastestv2.network = {"yolo-fastestv2_352.onnx",
                       "27c34bbd0d054cf799ab45d31cba11dcf86cf482ccfb43fa002349f495db7671"};
  fastestv2.class_names = {"coco.names", std::string(kCocoNamesSha256)};
  fastestv2.input_size = {352, 352};
  fastestv2.fixed_input_size = true;
  fastestv2.input_format = {ResizeMode::stretch, ResizeInterpolation::linear, false, 1.0 / 255.0,
                            0.0};
  fastestv2.default_score_threshold = 0.25f;
  models.push_back(fastestv2);

  models.push_back(ultralytics_model("yolov5n", DecoderKind::yolov5));
  models.push_back(ultralytics_model("yolov5n-seg", DecoderKind::yolov5_seg));
  models.push_back(ultralytics_model("yolov8n", DecoderKind::yolov8));
  models.push_back(ultralytics_model("yolov8n-seg", DecoderKind::yolov8_seg));
  return models;
}

ModelSpec find_model(std::string_view name) {
  return find_by_name(model_registry(), name, "detector model");
}

std::vector<SegmenterSpec> segmenter_registry() {
  SegmenterSpec sinet;
  sinet.name = "sinet_portrait";
  // The logits export: the decoding (softmax over the two channels) stays ours, so the person
  // probability threshold can be chosen; SINet_Softmax.onnx is the same net with it built in.
  sinet.network = {"SINet.onnx",
                   "f35b9e40a455248ddb53fcae605b7cb3f0fcebaa6aa7c6e4d76e928cfb0ce995"};
  sinet.input_size = {320, 320};
  sinet.fixed_input_size = true;
  // SINet's training normalisation as shared/models/README.md gives it: mean/std on 0-255 BGR
  // values, then a further 1/255. Checked on walking_xyz: without the 1/255, or with plain
  // 1/255 and no mean/std, the people's masks fall to IoU < 0.2 against the reference.
  sinet.mean = {102.890434, 111.25247, 126.91212};
  sinet.std = {62.93292, 62.82138, 66.355705};
  sinet.pixel_scale = 1.0 / 255.0;
  sinet.person_channel = 1;
  return {sinet};
}

SegmenterSpec find_segmenter(std::string_view name) {
  return find_by_name(segmenter_registry(), name, "person segmenter model");
}

void check_model_file(const std::filesystem::path& path, const ModelFile& file,
                      bool verify_checksum) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw Error(path,
                "model file is missing (download it with scripts/download_models.sh, or "
                "point --models-dir / $STILLSLAM_MODELS_DIR at a folder that has it)");
  }
  if (verify_checksum && !file.sha256.empty()) {
    const std::string actual = sha256_hex_of_file(path);
    if (actual != file.sha256) {
      throw Error(path, "model file is corrupt or a different version: sha256 " + actual +
                            ", expected " + file.sha256 + " (download it again)");
    }
  }
}

std::filesystem::path default_models_dir() {
  if (const char* env = std::getenv("STILLSLAM_MODELS_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  const std::filesystem::path source = source_tree_dir();
  const std::array<std::filesystem::path, 2> candidates{source / "models" / "cache",
                                                        source / ".." / "shared" / "models"};
  for (const auto& candidate : candidates) {
    std::error_code ignored;
    if (std::filesystem::is_directory(candidate, ignored)) {
      return candidate.lexically_normal();
    }
  }
  throw Error("no models directory: $STILLSLAM_MODELS_DIR is unset and neither " +
              candidates[0].lexically_normal().string() + " nor " +
              candidates[1].lexically_normal().string() +
              " exists (run scripts/download_models.sh or pass --models-dir)");
}

}  // namespace stillslam
