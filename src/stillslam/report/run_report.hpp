#pragma once
// `stillslam report RUN_DIR`: an HTML page from what `stillslam run` wrote, opened from file://
// without a server or network: the metrics table, a 3-D view of the map, keyframes, trajectory
// and ground truth (report_scene.hpp: three.js copied beside the page), the frame thumbnails
// with their rejected keypoints (thumbnail_strip.hpp), trajectory vs ground truth from above and
// from the side (inline SVG), translational error over time and per-stage timings.
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "stillslam/geometry/stamped_pose.hpp"
#include "stillslam/report/thumbnail_strip.hpp"
#include "stillslam/viewer/run_scene.hpp"

namespace stillslam {

struct RunReportInput {
  std::string title;
  Trajectory estimate;
  std::optional<Trajectory> ground_truth;
  nlohmann::json stats;                     // stats.json
  std::optional<nlohmann::json> metrics;    // metrics.json
  std::optional<RunScene> scene;            // map.json with the trajectory and ground truth
  std::optional<ThumbnailList> thumbnails;  // thumbnails.json, when the run wrote one
  bool three_js = false;  // three.js sits beside the page: the 3-D view can be drawn
};

// Reads RUN_DIR's files; throws Error naming the file that is missing or unreadable.
RunReportInput read_run_directory(const std::filesystem::path& run_dir);

std::string render_run_report(const RunReportInput& input);

// Writes RUN_DIR/report.html and, for its 3-D view, RUN_DIR/three.min.js (from libjs-three; a
// warning and no view without it), each atomically; returns the page's path.
std::filesystem::path write_run_report(const std::filesystem::path& run_dir);

}  // namespace stillslam
