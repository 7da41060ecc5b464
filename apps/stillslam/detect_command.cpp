// `stillslam detect`: runs an object detector on images and writes annotated PNGs plus
// detections.json, to look at what the semantic front end sees.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "stillslam/semantics/detection_drawing.hpp"
#include "stillslam/semantics/object_detector.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam::cli {
namespace {

struct DetectArguments {
  std::filesystem::path input;
  std::filesystem::path output_dir;
  DetectorSettings detector;
  float score_threshold = -1.0f;  // < 0: the model's default
};

bool is_image_file(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static constexpr std::array<std::string_view, 6> kExtensions{".png", ".jpg", ".jpeg",
                                                               ".bmp", ".tif", ".tiff"};
  return std::find(kExtensions.begin(), kExtensions.end(), extension) != kExtensions.end();
}

// The image itself, or the images directly in the folder, by name.
std::vector<std::filesystem::path> list_images(const std::filesystem::path& input) {
  std::error_code error;
  if (std::filesystem::is_regular_file(input, error)) {
    return {input};
  }
  if (!std::filesystem::is_directory(input, error)) {
    throw Error(input, "no such image or directory");
  }
  std::vector<std::filesystem::path> images;
  for (const auto& entry : std::filesystem::directory_iterator(input)) {
    if (entry.is_regular_file() && is_image_file(entry.path())) {
      images.push_back(entry.path());
    }
  }
  std::sort(images.begin(), images.end());
  if (images.empty()) {
    throw Error(input, "the directory holds no .png/.jpg/.jpeg/.bmp/.tif image");
  }
  return images;
}

double rounded(double value, int decimals) {
  const double factor = std::pow(10.0, decimals);
  return std::round(value * factor) / factor;
}

nlohmann::ordered_json to_json(const Detection& detection) {
  return {{"class", detection.class_name},
          {"score", rounded(detection.score, 4)},
          {"box",
           {rounded(detection.box.x, 2), rounded(detection.box.y, 2),
            rounded(detection.box.width, 2), rounded(detection.box.height, 2)}},
          {"mask_area", mask_area(detection)}};
}

// "bus.png" for bus.jpg; "bus.jpg.png" when another input shares the stem.
std::string annotated_name(const std::filesystem::path& image,
                           const std::map<std::string, int>& stem_counts) {
  const std::string stem = image.stem().string();
  return (stem_counts.at(stem) > 1 ? image.filename().string() : stem) + ".png";
}

std::string class_summary(const std::vector<Detection>& detections) {
  std::map<std::string, int> counts;
  for (const Detection& detection : detections) {
    ++counts[detection.class_name];
  }
  std::string summary;
  for (const auto& [name, count] : counts) {
    summary += (summary.empty() ? "" : ", ") + fmt::format("{} {}", count, name);
  }
  return summary;
}

void run_detect(DetectArguments arguments) {
  if (arguments.score_threshold >= 0.0f) {
    arguments.detector.score_threshold = arguments.score_threshold;
  }
  const std::vector<std::filesystem::path> images = list_images(arguments.input);
  const std::unique_ptr<ObjectDetector> detector = make_detector(arguments.detector);
  std::filesystem::create_directories(arguments.output_dir);

  std::map<std::string, int> stem_counts;
  for (const auto& image : images) {
    ++stem_counts[image.stem().string()];
  }
  nlohmann::ordered_json report = {{"model", detector->model().name},
                                   {"images", nlohmann::ordered_json::array()}};
  for (const auto& path : images) {
    const cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
    if (image.empty()) {
      throw Error(path, "cannot read this image");
    }
    const std::vector<Detection> detections = detector->detect(image);
    write_png_atomically(arguments.output_dir / annotated_name(path, stem_counts),
                         draw_detections(image, detections));
    nlohmann::ordered_json entry = {{"image", path.filename().string()},
                                    {"detections", nlohmann::ordered_json::array()}};
    for (const Detection& detection : detections) {
      entry["detections"].push_back(to_json(detection));
    }
    report["images"].push_back(std::move(entry));
    std::cout << fmt::format("{}: {} detection(s){}{}\n", path.filename().string(),
                             detections.size(), detections.empty() ? "" : ": ",
                             class_summary(detections));
  }
  write_file_atomically(arguments.output_dir / "detections.json", report.dump(2) + "\n");
  std::cout << fmt::format("wrote {} annotated image(s) and detections.json to {}\n", images.size(),
                           arguments.output_dir.string());
}

}  // namespace

void add_detect_command(CLI::App& app) {
  auto arguments = std::make_shared<DetectArguments>();
  CLI::App* command = app.add_subcommand(
      "detect",
      "run an object detector on an image or a folder of images; writes annotated "
      "PNGs and detections.json");
  command->add_option("input", arguments->input, "an image, or a folder of images")->required();
  command->add_option("--out", arguments->output_dir, "output folder")->required();
  command->add_option("--model", arguments->detector.model, "detector model name")
      ->capture_default_str();
  command->add_option("--models-dir", arguments->detector.models_dir,
                      "folder with one subfolder per model (default: $STILLSLAM_MODELS_DIR, else "
                      "<repo>/models/cache, else <repo>/../shared/models)");
  command
      ->add_option("--score-threshold", arguments->score_threshold,
                   "keep detections scoring above this (default: the model's own)")
      ->check(CLI::Range(0.0, 1.0));
  command->callback([arguments] { run_detect(*arguments); });
}

}  // namespace stillslam::cli
