#pragma once
// Training images for a vocabulary: which files to use, and the descriptors to learn from.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/features/orb_settings.hpp"

namespace stillslam {

// The one place that decides which descriptors a vocabulary is trained on (and so which
// extractor the words fit). Rows of 32 bytes, CV_8UC1; empty when the image has no features.
cv::Mat extract_descriptors_for_vocabulary(const cv::Mat& grey,
                                           const OrbExtractorSettings& settings = {});

// Colour images under `folders`, recursively, sorted and without duplicates: files ending in
// .png/.jpg/.jpeg (any case). Depth and mask images are not scene appearance, so folders named
// depth, mask or masks are not entered and files whose name contains "mask" or ".depth." are
// left out; 16-bit depth images elsewhere are caught by read_training_grey. Throws
// stillslam::Error naming a folder that does not exist.
std::vector<std::filesystem::path> find_vocabulary_training_images(
    const std::vector<std::filesystem::path>& folders);

// At most `max_images` of `images`, spread evenly over the list (so every folder contributes);
// all of them when max_images is 0 or not smaller than the list.
std::vector<std::filesystem::path> pick_evenly(const std::vector<std::filesystem::path>& images,
                                               std::size_t max_images);

// The image as 8-bit grey, or nullopt for a 16-bit image (depth). Throws stillslam::Error naming
// the file when it cannot be decoded.
std::optional<cv::Mat> read_training_grey(const std::filesystem::path& image);

struct TrainingDescriptors {
  std::vector<cv::Mat> per_image;           // one matrix per used image
  std::vector<std::filesystem::path> used;  // in the same order
  std::vector<std::filesystem::path> skipped_16bit;
  std::size_t descriptor_count = 0;
};

// Reads every image (in parallel) and extracts its descriptors; 16-bit images are skipped.
TrainingDescriptors extract_training_descriptors(const std::vector<std::filesystem::path>& images,
                                                 const OrbExtractorSettings& settings = {});

}  // namespace stillslam
