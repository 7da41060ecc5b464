// `stillslam consistency`: how well trajectories (the ground truth and any estimates) agree with
// the sequence's own images and depth; see stillslam/eval/trajectory_consistency.hpp.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "dataset_settings.hpp"
#include "stillslam/eval/frame_pair_matches.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/system/run_dataset.hpp"
#include "stillslam/system/tracker_factory.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam::cli {
namespace {

struct ConsistencyArguments {
  std::filesystem::path dataset;
  std::filesystem::path settings;
  std::vector<std::string> overrides;
  std::vector<std::filesystem::path> trajectories;
  std::string ground_truth_camera = "colour";
  std::size_t gap = FramePairSampling{}.gap;
  std::size_t step = FramePairSampling{}.step;
  std::filesystem::path pairs_output;
};

struct Scored {
  std::string name;
  ConsistencyResult result;
};

void write_pairs(const std::filesystem::path& file, const std::vector<Scored>& scored) {
  write_file_atomically(file, [&scored](std::ostream& out) {
    out << "# trajectory first_timestamp second_timestamp matches median_px\n";
    for (const Scored& s : scored) {
      for (const PairConsistency& pair : s.result.pairs) {
        out << fmt::format("{} {:.6f} {:.6f} {} {:.4f}\n", s.name, pair.first_timestamp,
                           pair.second_timestamp, pair.matches, pair.median_px);
      }
    }
  });
}

void execute(const ConsistencyArguments& args) {
  const DatasetSettings loaded = load_dataset_settings(args.dataset, args.settings, args.overrides);
  const Settings& settings = loaded.settings;
  const RgbdDataset dataset =
      RgbdDataset::open_tum(args.dataset, settings.run.association_max_difference);
  const RgbdImageExpectations expect = rgbd_image_expectations(settings);
  const auto rig = make_camera_rig(settings, SensorKind::rgbd);

  ConsistencyOptions ground_truth_options;
  if (args.ground_truth_camera == "depth") {
    if (!rig->depth_camera) {
      throw Error(loaded.file,
                  "--ground-truth-camera depth needs the depth camera's calibration "
                  "(DepthCamera.* keys)");
    }
    ground_truth_options.body_from_colour = rig->depth_camera->colour_from_depth.inverse();
  } else if (args.ground_truth_camera != "colour") {
    throw Error("--ground-truth-camera must be colour or depth, got '" + args.ground_truth_camera +
                "'");
  }

  const auto pairs =
      match_frame_pairs(dataset, expect, rig, settings.orb, {.gap = args.gap, .step = args.step});
  std::size_t matches = 0;
  for (const auto& pair : pairs) {
    matches += pair.matches.size();
  }
  std::cout << fmt::format("{} frame pairs {} frames apart (every {}), {} matches with depth\n",
                           pairs.size(), args.gap, args.step, matches);

  std::vector<Scored> scored;
  if (const auto& truth = dataset.ground_truth()) {
    scored.push_back({"ground-truth (" + args.ground_truth_camera + " camera)",
                      trajectory_consistency(pairs, *truth, rig->camera, ground_truth_options)});
  }
  for (const auto& file : args.trajectories) {
    scored.push_back(
        {file.string(), trajectory_consistency(pairs, read_tum_trajectory(file), rig->camera)});
  }
  if (scored.empty()) {
    throw Error(args.dataset, "has no groundtruth.txt; pass --trajectory FILE to score");
  }
  std::cout << fmt::format("{:<44} {:>6} {:>8} {:>10} {:>7} {:>7}\n", "trajectory", "pairs",
                           "matches", "median px", "< 2 px", "< 3 px");
  for (const Scored& s : scored) {
    std::cout << fmt::format("{:<44} {:>6} {:>8} {:>10.3f} {:>7.3f} {:>7.3f}\n", s.name,
                             s.result.pairs.size(), s.result.matches, s.result.median_px,
                             s.result.within_2px, s.result.within_3px);
  }
  if (!args.pairs_output.empty()) {
    write_pairs(args.pairs_output, scored);
  }
}

}  // namespace

void add_consistency_command(CLI::App& app) {
  auto args = std::make_shared<ConsistencyArguments>();
  CLI::App* command = app.add_subcommand(
      "consistency",
      "How well trajectories agree with the sequence's own images: keypoints lifted with depth in "
      "one frame, moved by a trajectory's motion, against their matches a gap later (pixels)");
  command->add_option("--dataset", args->dataset, "TUM-layout folder (rgb.txt, depth.txt, ...)")
      ->required()
      ->check(CLI::ExistingDirectory);
  command->add_option("--settings", args->settings,
                      "ORB-SLAM2/3 settings file (default: DATASET/orbslam_settings.yaml)");
  command->add_option("--set", args->overrides, "override a settings key");
  command
      ->add_option("--trajectory", args->trajectories,
                   "a trajectory of the colour camera to score (TUM format), repeatable")
      ->check(CLI::ExistingFile);
  command->add_option("--ground-truth-camera", args->ground_truth_camera,
                      "which camera the dataset's groundtruth.txt follows: colour (default) or "
                      "depth (7-Scenes' KinectFusion poses; needs DepthCamera.* keys)");
  command->add_option("--gap", args->gap, "frames between the two frames of a pair")
      ->check(CLI::PositiveNumber);
  command->add_option("--step", args->step, "frames between consecutive pairs")
      ->check(CLI::PositiveNumber);
  command->add_option("--pairs-output", args->pairs_output,
                      "write each pair's median error per trajectory to this file");
  command->callback([args] { execute(*args); });
}

}  // namespace stillslam::cli
