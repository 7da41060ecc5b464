// `stillslam vocab train`: learns a bag-of-words vocabulary from image folders;
// `stillslam vocab info`: loads one and describes it.
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/loop/vocabulary_images.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam::cli {
namespace {

struct VocabTrainOptions {
  std::vector<std::string> image_folders;
  std::string output;
  std::size_t max_images = 0;
  OrbExtractorSettings orb;
  VocabularySettings vocabulary;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void train_vocabulary(const VocabTrainOptions& options) {
  validate(options.vocabulary);  // before minutes of feature extraction
  if (options.orb.n_features < 1) {
    throw Error("--features must be at least 1, got " + std::to_string(options.orb.n_features));
  }
  const std::vector<std::filesystem::path> folders(options.image_folders.begin(),
                                                   options.image_folders.end());
  const auto found = find_vocabulary_training_images(folders);
  const auto images = pick_evenly(found, options.max_images);
  if (images.empty()) {
    throw Error("no .png/.jpg images under " +
                fmt::format("{}", fmt::join(options.image_folders, ", ")));
  }
  spdlog::info("vocab train: {} images found, using {}", found.size(), images.size());

  const auto extract_start = std::chrono::steady_clock::now();
  const auto descriptors = extract_training_descriptors(images, options.orb);
  const double extract_seconds = seconds_since(extract_start);
  if (!descriptors.skipped_16bit.empty()) {
    spdlog::info("vocab train: skipped {} 16-bit images (depth), e.g. {}",
                 descriptors.skipped_16bit.size(), descriptors.skipped_16bit.front().string());
  }
  spdlog::info("vocab train: {} descriptors from {} images in {:.1f} s",
               descriptors.descriptor_count, descriptors.used.size(), extract_seconds);

  const auto train_start = std::chrono::steady_clock::now();
  const auto vocabulary = Vocabulary::train(descriptors.per_image, options.vocabulary);
  const double train_seconds = seconds_since(train_start);

  vocabulary.save(options.output);
  const auto bytes = std::filesystem::file_size(options.output);
  fmt::print(
      "vocabulary {}: k={} L={}, {} words, {} nodes, trained on {} images ({} descriptors) in "
      "{:.1f} s (+{:.1f} s feature extraction), {} bytes\n",
      options.output, vocabulary.branching(), vocabulary.depth(), vocabulary.word_count(),
      vocabulary.node_count(), vocabulary.training_image_count(), descriptors.descriptor_count,
      train_seconds, extract_seconds, bytes);
}

void describe_vocabulary(const std::string& file) {
  const auto start = std::chrono::steady_clock::now();
  const auto vocabulary = Vocabulary::load(file);
  const double load_ms = 1000.0 * seconds_since(start);
  fmt::print(
      "vocabulary {}: k={} L={}, {} words, {} nodes, {} training images, {} bytes, loaded in "
      "{:.1f} ms\n",
      file, vocabulary.branching(), vocabulary.depth(), vocabulary.word_count(),
      vocabulary.node_count(), vocabulary.training_image_count(), std::filesystem::file_size(file),
      load_ms);
}

}  // namespace

void add_vocab_command(CLI::App& app) {
  auto* vocab = app.add_subcommand("vocab", "Bag-of-words vocabulary for relocalisation and loops");
  vocab->require_subcommand(1);

  auto options = std::make_shared<VocabTrainOptions>();
  auto* train = vocab->add_subcommand(
      "train",
      "Train a vocabulary on the ORB descriptors of every .png/.jpg under the folders "
      "(recursively; depth/ and mask folders, mask files and 16-bit images are skipped)");
  train->add_option("--images", options->image_folders, "Image folders")
      ->required()
      ->expected(1, -1)
      ->check(CLI::ExistingDirectory);
  train->add_option("--out", options->output, "Vocabulary file to write")->required();
  train->add_option("--branching", options->vocabulary.branching, "k: children per node")
      ->capture_default_str();
  train->add_option("--depth", options->vocabulary.depth, "L: levels below the root")
      ->capture_default_str();
  train
      ->add_option("--max-images", options->max_images,
                   "Use at most N images, spread evenly over all found (0: all)")
      ->capture_default_str();
  train->add_option("--features", options->orb.n_features, "ORB features per image")
      ->capture_default_str();
  train
      ->add_option("--max-iterations", options->vocabulary.max_iterations,
                   "k-medians rounds per split")
      ->capture_default_str();
  train->add_option("--seed", options->vocabulary.seed, "Seed of the k-means++ seeding")
      ->capture_default_str();
  train->callback([options] { train_vocabulary(*options); });

  auto file = std::make_shared<std::string>();
  auto* info = vocab->add_subcommand("info", "Load a vocabulary file and describe it");
  info->add_option("file", *file, "Vocabulary file")->required();
  info->callback([file] { describe_vocabulary(*file); });
}

}  // namespace stillslam::cli
