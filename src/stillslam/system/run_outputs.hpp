#pragma once
// Everything `stillslam run` leaves in its output folder, each file written atomically:
// trajectory.txt, keyframes.txt (TUM format, camera-to-world), stats.json, and with ground
// truth groundtruth.txt (the dataset's, for the report) and metrics.json; with a map (the SLAM
// tracker) map.json and map.ply (io/map_files.hpp).
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "stillslam/eval/alignment.hpp"
#include "stillslam/system/sequence_runner.hpp"

namespace stillslam {

struct RunDescription {
  std::filesystem::path dataset;
  std::filesystem::path settings_file;
  std::string tracker;
  std::string sensor = "rgbd";           // rgbd, stereo or mono
  Alignment alignment = Alignment::se3;  // of the ATE (sim3 for mono: the scale is unknown)
  bool deterministic = false;
  std::optional<double> playback_rate;
  nlohmann::json settings;  // every settings key with its value
};

struct RunFiles {
  static constexpr const char* trajectory = "trajectory.txt";
  static constexpr const char* keyframes = "keyframes.txt";
  static constexpr const char* stats = "stats.json";
  static constexpr const char* metrics = "metrics.json";
  static constexpr const char* ground_truth = "groundtruth.txt";
};

// Creates the output folder and proves it writable (a file written atomically and removed), so
// an unwritable folder is an Error naming it before any frame is tracked. Removes temporaries a
// killed earlier run left behind (".NAME.tmp*" beside this run's files).
void prepare_output_folder(const std::filesystem::path& out_dir);

// Writes the run's files; returns metrics.json's content when ground truth was available.
std::optional<nlohmann::json> write_run_outputs(const std::filesystem::path& out_dir,
                                                const RunOutput& output,
                                                const RunDescription& description,
                                                const std::optional<Trajectory>& ground_truth);

// "ATE RMSE 0.0123 m over 400 poses | RPE 0.0101 m/s 0.52 deg/s | 400 frames, 400 tracked ..."
std::string summary_line(const RunOutput& output, const std::optional<nlohmann::json>& metrics);

}  // namespace stillslam
