#include "stillslam/system/run_outputs.hpp"

#include <fmt/format.h>

#include "stillslam/eval/ate.hpp"
#include "stillslam/eval/evaluation_json.hpp"
#include "stillslam/eval/rpe.hpp"
#include "stillslam/io/map_files.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// RPE per second, the TUM benchmark's usual figure; a run shorter than that (a few frames)
// falls back to RPE per frame rather than failing.
// `scale` brings the estimate's motions to metres (the Sim(3) alignment's, 1 otherwise).
RpeResult relative_pose_error(const Trajectory& ground_truth, const Trajectory& estimate,
                              double scale) {
  RpeOptions per_second;
  per_second.scale = scale;
  try {
    return compute_rpe(ground_truth, estimate, per_second);
  } catch (const Error&) {
    RpeOptions per_frame = per_second;
    per_frame.unit = DeltaUnit::frames;
    return compute_rpe(ground_truth, estimate, per_frame);
  }
}

bool is_stale_temporary(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  for (const char* output :
       {RunFiles::trajectory, RunFiles::keyframes, RunFiles::stats, RunFiles::metrics,
        RunFiles::ground_truth, MapFiles::json, MapFiles::ply}) {
    if (name.starts_with("." + std::string(output) + ".tmp")) {
      return true;
    }
  }
  return false;
}

}  // namespace

void prepare_output_folder(const std::filesystem::path& out_dir) {
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error || !std::filesystem::is_directory(out_dir)) {
    throw Error(out_dir, "cannot create the output folder: " +
                             (error ? error.message() : std::string("a file of that name exists")));
  }
  const auto probe = out_dir / ".stillslam-write-check";
  try {
    write_file_atomically(probe, "stillslam checks that it can write here\n");
  } catch (const Error& failure) {
    throw Error(out_dir, std::string("output folder is not writable (") + failure.what() + ")");
  }
  std::filesystem::remove(probe, error);
  for (const auto& entry : std::filesystem::directory_iterator(out_dir, error)) {
    if (entry.is_regular_file() && is_stale_temporary(entry.path())) {
      std::filesystem::remove(entry.path(), error);
    }
  }
}

std::optional<nlohmann::json> write_run_outputs(const std::filesystem::path& out_dir,
                                                const RunOutput& output,
                                                const RunDescription& description,
                                                const std::optional<Trajectory>& ground_truth) {
  write_tum_trajectory(out_dir / RunFiles::trajectory, output.trajectory);
  write_tum_trajectory(out_dir / RunFiles::keyframes, output.keyframes);

  nlohmann::json stats;
  stats["run"] = {
      {"dataset", description.dataset.string()},
      {"settings_file", description.settings_file.string()},
      {"tracker", description.tracker},
      {"sensor", description.sensor},
      {"deterministic", description.deterministic},
      {"playback_rate", description.playback_rate ? nlohmann::json(*description.playback_rate)
                                                  : nlohmann::json(nullptr)}};
  stats["settings"] = description.settings;
  stats["summary"] = output.statistics.summary_json();
  stats["summary"]["tracker"] = output.tracker_counters;
  stats["frames"] = output.statistics.frames_json();
  stats["skipped"] = output.statistics.skipped_json();
  write_file_atomically(out_dir / RunFiles::stats, stats.dump(1));
  if (output.map) {
    write_map_files(out_dir, *output.map);
  }

  if (!ground_truth || output.trajectory.size() < 2) {
    return std::nullopt;
  }
  write_tum_trajectory(out_dir / RunFiles::ground_truth, *ground_truth);
  AteOptions ate_options;
  ate_options.alignment = description.alignment;
  const AteResult ate = compute_ate(*ground_truth, output.trajectory, ate_options);
  const RpeResult rpe =
      relative_pose_error(*ground_truth, output.trajectory, ate.alignment.scale());
  nlohmann::json metrics = to_json(ate, rpe);
  write_file_atomically(out_dir / RunFiles::metrics, metrics.dump(2));
  return metrics;
}

std::string summary_line(const RunOutput& output, const std::optional<nlohmann::json>& metrics) {
  const auto& statistics = output.statistics;
  const auto stages = statistics.stage_summaries();
  const auto track = stages.find("track_total");
  const double median_track_ms = track == stages.end() ? 0.0 : track->second.median;
  const double fps =
      statistics.wall_seconds() > 0.0
          ? static_cast<double>(statistics.frames().size()) / statistics.wall_seconds()
          : 0.0;
  std::string line;
  if (metrics) {
    const auto& ate = (*metrics)["ate"];
    const auto& rpe = (*metrics)["rpe"];
    const std::string aligned =
        ate.value("alignment", "se3") == "sim3"
            ? fmt::format(" (Sim(3), scale {:.4f})", ate.value("scale", 1.0))
            : "";
    line +=
        fmt::format("ATE RMSE {:.4f} m over {} poses{} | RPE {:.4f} m, {:.3f} deg per {} {} | ",
                    ate["rmse"].get<double>(), ate["pairs"].get<std::size_t>(), aligned,
                    rpe["translation"]["rmse"].get<double>(), rpe["rotation"]["rmse"].get<double>(),
                    rpe["delta"].get<double>(), rpe["unit"].get<std::string>());
  }
  line += fmt::format(
      "{} frames: {} tracked, {} lost, {} dropped, {} skipped | tracking median {:.1f} ms | "
      "{:.1f} fps",
      statistics.frames().size(), statistics.count(TrackingState::ok),
      statistics.count(TrackingState::lost), statistics.dropped_frames(),
      statistics.skipped().size(), median_track_ms, fps);
  return line;
}

}  // namespace stillslam
