#pragma once
// `stillslam report RUN_DIR`: one self-contained HTML page (inline SVG, no scripts or external
// files) from what `stillslam run` wrote: trajectory vs ground truth from above and from the
// side, translational error over time, per-stage timings and the metrics table.
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "stillslam/geometry/stamped_pose.hpp"

namespace stillslam {

struct RunReportInput {
  std::string title;
  Trajectory estimate;
  std::optional<Trajectory> ground_truth;
  nlohmann::json stats;                   // stats.json
  std::optional<nlohmann::json> metrics;  // metrics.json
};

// Reads RUN_DIR's files; throws Error naming the file that is missing or unreadable.
RunReportInput read_run_directory(const std::filesystem::path& run_dir);

std::string render_run_report(const RunReportInput& input);

// Writes RUN_DIR/report.html atomically and returns its path.
std::filesystem::path write_run_report(const std::filesystem::path& run_dir);

}  // namespace stillslam
