#include "stillslam/loop/vocabulary_images.hpp"

#include <algorithm>
#include <cctype>
#include <string>
#include <system_error>

#include <tbb/parallel_for.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/features/orb_extractor.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool is_skipped_folder(const std::filesystem::path& folder) {
  const auto name = lower(folder.filename().string());
  return name == "depth" || name == "mask" || name == "masks";
}

bool is_training_image(const std::filesystem::path& file) {
  const auto extension = lower(file.extension().string());
  if (extension != ".png" && extension != ".jpg" && extension != ".jpeg") {
    return false;
  }
  const auto name = lower(file.filename().string());
  return name.find("mask") == std::string::npos && name.find(".depth.") == std::string::npos;
}

}  // namespace

cv::Mat extract_descriptors_for_vocabulary(const cv::Mat& grey,
                                           const OrbExtractorSettings& settings) {
  // The SLAM system's own extractor, so the words match the descriptors it will look up.
  return OrbExtractor(settings).extract(grey).descriptors;
}

std::vector<std::filesystem::path> find_vocabulary_training_images(
    const std::vector<std::filesystem::path>& folders) {
  std::vector<std::filesystem::path> images;
  for (const auto& folder : folders) {
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error)) {
      throw Error(folder, "image folder does not exist or is not a directory");
    }
    std::filesystem::recursive_directory_iterator walk(
        folder, std::filesystem::directory_options::follow_directory_symlink, error);
    if (error) {
      throw Error(folder, "cannot list the image folder: " + error.message());
    }
    for (auto entry = std::filesystem::begin(walk); !error && entry != std::filesystem::end(walk);
         entry.increment(error)) {
      std::error_code status_error;  // an unreadable entry is simply not an image
      if (entry->is_directory(status_error)) {
        if (is_skipped_folder(entry->path())) {
          entry.disable_recursion_pending();
        }
      } else if (entry->is_regular_file(status_error) && is_training_image(entry->path())) {
        images.push_back(std::filesystem::weakly_canonical(entry->path()));
      }
    }
    if (error) {
      throw Error(folder, "cannot list the image folder: " + error.message());
    }
  }
  std::sort(images.begin(), images.end());
  images.erase(std::unique(images.begin(), images.end()), images.end());
  return images;
}

std::vector<std::filesystem::path> pick_evenly(const std::vector<std::filesystem::path>& images,
                                               std::size_t max_images) {
  if (max_images == 0 || max_images >= images.size()) {
    return images;
  }
  std::vector<std::filesystem::path> picked;
  picked.reserve(max_images);
  for (std::size_t i = 0; i < max_images; ++i) {
    picked.push_back(images[i * images.size() / max_images]);
  }
  return picked;
}

std::optional<cv::Mat> read_training_grey(const std::filesystem::path& image) {
  const cv::Mat raw = cv::imread(image.string(), cv::IMREAD_UNCHANGED);
  if (raw.empty()) {
    throw Error(image, "cannot decode the image");
  }
  if (raw.depth() != CV_8U) {
    return std::nullopt;  // 16-bit (depth) or floating-point data, not appearance
  }
  cv::Mat grey;
  switch (raw.channels()) {
    case 1:
      grey = raw;
      break;
    case 3:
      cv::cvtColor(raw, grey, cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(raw, grey, cv::COLOR_BGRA2GRAY);
      break;
    default:
      throw Error(image, "unsupported channel count " + std::to_string(raw.channels()));
  }
  return grey;
}

TrainingDescriptors extract_training_descriptors(const std::vector<std::filesystem::path>& images,
                                                 const OrbExtractorSettings& settings) {
  std::vector<std::optional<cv::Mat>> descriptors(images.size());
  tbb::parallel_for(std::size_t{0}, images.size(), [&](std::size_t i) {
    if (auto grey = read_training_grey(images[i])) {
      descriptors[i] = extract_descriptors_for_vocabulary(*grey, settings);
    }
  });
  TrainingDescriptors result;
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (!descriptors[i]) {
      result.skipped_16bit.push_back(images[i]);
      continue;
    }
    result.descriptor_count += static_cast<std::size_t>(descriptors[i]->rows);
    result.per_image.push_back(std::move(*descriptors[i]));
    result.used.push_back(images[i]);
  }
  return result;
}

}  // namespace stillslam
