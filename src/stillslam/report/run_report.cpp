#include "stillslam/report/run_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <map>

#include <spdlog/spdlog.h>

#include "stillslam/eval/ate.hpp"
#include "stillslam/io/map_files.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/report/html_text.hpp"
#include "stillslam/report/report_scene.hpp"
#include "stillslam/report/svg_plot.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/json_file.hpp"
#include "stillslam/viewer/three_js.hpp"

namespace stillslam {
namespace {

// The 3-D view's and the thumbnails' styles; the swatches and dots have the colours map_scene.js
// and keypoint_overlay draw with.
constexpr const char* kViewStyle =
    ".note{color:#7a5200;background:#fff4d6;padding:6px 10px;border-radius:4px}"
    ".map-view{width:1140px;height:560px;background:#0d1014;border-radius:4px;cursor:grab}"
    ".map-controls{margin:6px 0;font-size:13px}.hint{color:#777;margin-left:16px}"
    ".legend{color:#555;font-size:12px;margin:4px 0 16px}"
    ".swatch{display:inline-block;width:14px;height:8px;margin:0 4px 0 10px}"
    ".swatch.points{background:#c8ccd4}.swatch.keyframes{background:#5fb3f3}"
    ".swatch.trajectory{background:#e05fd3}.swatch.truth{background:#56d364}"
    ".swatch.mask{background:rgba(230,40,40,.5)}.swatch.box{border:2px solid #ffd700}"
    ".dot{display:inline-block;width:8px;height:8px;border-radius:50%;margin:0 4px 0 10px}"
    ".dot.kept{background:#00c800}.dot.rejected{background:#ff0000}"
    ".thumbnails{display:flex;flex-wrap:wrap;gap:10px}"
    ".thumbnails figure{margin:0;width:170px;font-size:12px}"
    ".thumbnails img{display:block;border-radius:3px;background:#000;cursor:zoom-in}"
    ".rejected{color:#d00}"
    ".lightbox{position:fixed;inset:0;background:rgba(0,0,0,.85);display:flex;"
    "align-items:center;justify-content:center;z-index:10;cursor:zoom-out}"
    ".lightbox figure{margin:0;text-align:center}"
    ".lightbox img{max-width:92vw;max-height:84vh}.lightbox figcaption{color:#eee;margin-top:6px}"
    ".hidden{display:none!important}";

constexpr std::array<const char*, 3> kAxisNames = {"x", "y", "z"};
constexpr std::array<const char*, 8> kPalette = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                 "#9467bd", "#8c564b", "#e377c2", "#17becf"};

// Axes ordered by the ground truth's (or estimate's) extent, largest first: the "top" view shows
// the two largest, the side view the largest against the smallest (the vertical axis of a
// hand-held sequence is the one that moves least; the choice is stated on the page).
std::array<int, 3> axes_by_extent(const Trajectory& trajectory) {
  Eigen::Vector3d low = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d high = Eigen::Vector3d::Constant(-1e300);
  for (const auto& pose : trajectory) {
    low = low.cwiseMin(pose.pose.translation());
    high = high.cwiseMax(pose.pose.translation());
  }
  std::array<int, 3> axes = {0, 1, 2};
  const Eigen::Vector3d extent = high - low;
  std::stable_sort(axes.begin(), axes.end(),
                   [&extent](int a, int b) { return extent[a] > extent[b]; });
  return axes;
}

PlotSeries position_series(const Trajectory& trajectory, int x_axis, int y_axis, std::string label,
                           std::string colour) {
  PlotSeries series{std::move(label), std::move(colour), {}, {}};
  for (const auto& pose : trajectory) {
    series.x.push_back(pose.pose.translation()[x_axis]);
    series.y.push_back(pose.pose.translation()[y_axis]);
  }
  return series;
}

std::string trajectory_views(const Trajectory& estimate, const std::optional<Trajectory>& truth) {
  const auto axes = axes_by_extent(truth ? *truth : estimate);
  std::string html;
  const std::array<std::pair<int, int>, 2> views = {std::pair{axes[0], axes[1]},
                                                    std::pair{axes[0], axes[2]}};
  const std::array<const char*, 2> names = {"top view", "side view"};
  for (std::size_t v = 0; v < views.size(); ++v) {
    const auto [x_axis, y_axis] = views[v];
    SvgLinePlot plot(
        {fmt::format("Trajectory, {} ({}-{})", names[v], kAxisNames[x_axis], kAxisNames[y_axis]),
         fmt::format("{} [m]", kAxisNames[x_axis]), fmt::format("{} [m]", kAxisNames[y_axis]), 560,
         420, true});
    if (truth) {
      plot.add(position_series(*truth, x_axis, y_axis, "ground truth", "#444"));
    }
    plot.add(position_series(estimate, x_axis, y_axis, truth ? "estimate (aligned)" : "estimate",
                             kPalette[0]));
    html += plot.render();
  }
  return html;
}

std::string error_plot(const AteResult& ate) {
  SvgLinePlot plot({"Translational error over time (after alignment)", "time [s]", "error [m]",
                    1140, 300, false});
  PlotSeries series{"|t_gt - t_est|", kPalette[1], {}, {}};
  const double t0 = ate.errors.empty() ? 0.0 : ate.errors.front().timestamp;
  for (const auto& error : ate.errors) {
    series.x.push_back(error.timestamp - t0);
    series.y.push_back(error.error);
  }
  plot.add(std::move(series));
  return plot.render();
}

std::string timing_plot(const nlohmann::json& stats) {
  std::map<std::string, PlotSeries> by_stage;
  if (stats.contains("frames")) {
    for (const auto& frame : stats["frames"]) {
      const double index = frame.value("index", 0.0);
      for (const auto& [stage, ms] : frame["timings_ms"].items()) {
        auto& series = by_stage[stage];
        series.label = stage;
        series.x.push_back(index);
        series.y.push_back(ms.get<double>());
      }
    }
  }
  SvgLinePlot plot({"Per-stage time per frame", "frame", "ms", 1140, 320, false});
  std::size_t colour = 0;
  for (auto& [stage, series] : by_stage) {
    series.colour = kPalette[colour++ % kPalette.size()];
    plot.add(std::move(series));
  }
  return plot.render();
}

// Per-frame line segments (extracted / matched / inliers), when the run used line features;
// empty otherwise.
std::string line_count_plot(const nlohmann::json& stats) {
  constexpr std::array<const char*, 3> kCounts = {"extracted", "matched", "inliers"};
  std::array<PlotSeries, 3> series;
  for (std::size_t k = 0; k < kCounts.size(); ++k) {
    series[k] = {kCounts[k], kPalette[k], {}, {}};
  }
  if (stats.contains("frames")) {
    for (const auto& frame : stats["frames"]) {
      if (!frame.contains("lines")) {
        continue;
      }
      for (std::size_t k = 0; k < kCounts.size(); ++k) {
        series[k].x.push_back(frame.value("index", 0.0));
        series[k].y.push_back(frame["lines"].value(kCounts[k], 0.0));
      }
    }
  }
  if (series[0].x.empty()) {
    return {};
  }
  SvgLinePlot plot({"Line segments per frame", "frame", "segments", 1140, 320, false});
  for (auto& one : series) {
    plot.add(std::move(one));
  }
  return "<h2>Line features</h2>\n" + plot.render();
}

// `pairs`: the RPE's statistics do not carry their count, the RPE does (both parts share it).
std::string statistics_row(const std::string& name, const nlohmann::json& s, int pairs,
                           double scale, const std::string& unit) {
  return fmt::format(
      "<tr><td>{}</td><td>{}</td><td>{:.4f}</td><td>{:.4f}</td><td>{:.4f}</td><td>{:.4f}</td>"
      "<td>{:.4f}</td><td>{:.4f}</td><td>{}</td></tr>\n",
      name, pairs, scale * s.value("rmse", 0.0), scale * s.value("mean", 0.0),
      scale * s.value("median", 0.0), scale * s.value("std", 0.0), scale * s.value("min", 0.0),
      scale * s.value("max", 0.0), unit);
}

std::string metrics_table(const nlohmann::json& metrics) {
  std::string html =
      "<table><tr><th>metric</th><th>pairs</th><th>rmse</th><th>mean</th><th>median</th>"
      "<th>std</th><th>min</th><th>max</th><th>unit</th></tr>\n";
  html += statistics_row("ATE", metrics["ate"], metrics["ate"].value("pairs", 0), 1.0, "m");
  const auto& rpe = metrics["rpe"];
  const std::string per =
      fmt::format("per {} {}", rpe.value("delta", 1.0), rpe.value("unit", std::string("s")));
  const int rpe_pairs = rpe.value("pairs", 0);
  html += statistics_row("RPE translation", rpe["translation"], rpe_pairs, 1.0, "m " + per);
  html += statistics_row("RPE rotation", rpe["rotation"], rpe_pairs, 1.0, "deg " + per);
  return html + "</table>\n";
}

std::string stage_table(const nlohmann::json& stats) {
  std::string html =
      "<table><tr><th>stage</th><th>frames</th><th>median ms</th><th>p95 ms</th><th>mean ms</th>"
      "<th>max ms</th></tr>\n";
  if (stats.contains("summary") && stats["summary"].contains("stage_ms")) {
    for (const auto& [stage, s] : stats["summary"]["stage_ms"].items()) {
      html += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{:.2f}</td><td>{:.2f}</td><td>{:.2f}</td><td>{:.2f}"
          "</td></tr>\n",
          stage, s.value("count", 0), s.value("median", 0.0), s.value("p95", 0.0),
          s.value("mean", 0.0), s.value("max", 0.0));
    }
  }
  return html + "</table>\n";
}

}  // namespace

RunReportInput read_run_directory(const std::filesystem::path& run_dir) {
  if (!std::filesystem::is_directory(run_dir)) {
    throw Error(run_dir, "not a directory (expected the --out folder of `stillslam run`)");
  }
  RunReportInput input;
  input.title = std::filesystem::absolute(run_dir).lexically_normal().filename().string();
  input.estimate = read_tum_trajectory(run_dir / "trajectory.txt");
  input.stats = read_json_file(run_dir / "stats.json");
  if (std::filesystem::exists(run_dir / "groundtruth.txt")) {
    input.ground_truth = read_tum_trajectory(run_dir / "groundtruth.txt");
  }
  if (std::filesystem::exists(run_dir / "metrics.json")) {
    input.metrics = read_json_file(run_dir / "metrics.json");
  }
  if (std::filesystem::exists(run_dir / MapFiles::json)) {
    input.scene = read_run_scene(run_dir, input.estimate);
  }
  input.thumbnails = read_thumbnail_list(run_dir);
  return input;
}

std::string render_run_report(const RunReportInput& input) {
  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>stillslam run: {0}</title>\n"
      "<style>body{{font-family:sans-serif;margin:24px;max-width:1180px}}"
      "table{{border-collapse:collapse;margin:8px 0 20px}}td,th{{border:1px solid #ccc;"
      "padding:3px 8px;text-align:right}}td:first-child,th:first-child{{text-align:left}}"
      "svg{{margin:4px}}{1}</style></head>\n<body data-drawn-landmarks=\"0\" "
      "data-drawn-keyframes=\"0\" data-thumbnails=\"{2}\" data-thumbnail-loads=\"0\" "
      "data-errors=\"0\">\n<h1>stillslam run: {0}</h1>\n",
      html_escape(input.title), kViewStyle,
      input.thumbnails ? input.thumbnails->pictures.size() : 0);
  const auto& run = input.stats.value("run", nlohmann::json::object());
  const auto& summary = input.stats.value("summary", nlohmann::json::object());
  html += fmt::format(
      "<p>dataset <code>{}</code>, tracker <b>{}</b>, {} frames: {} tracked, {} lost, {} dropped;"
      " {:.1f} fps over {:.1f} s.</p>\n",
      run.value("dataset", std::string("?")), run.value("tracker", std::string("?")),
      summary.value("frames", 0), summary.value("tracked", 0), summary.value("lost", 0),
      summary.value("dropped", 0), summary.value("fps", 0.0), summary.value("wall_s", 0.0));

  Trajectory shown = input.estimate;
  std::optional<AteResult> ate;
  if (input.ground_truth && input.estimate.size() >= 2) {
    ate = compute_ate(*input.ground_truth, input.estimate);
    for (auto& pose : shown) {
      pose.pose.set_translation(ate->alignment * pose.pose.translation());
    }
  }
  html += "<h2>Accuracy</h2>\n";
  if (input.metrics) {
    html += metrics_table(*input.metrics);
  } else {
    html += "<p>No ground truth: no metrics.</p>\n";
  }
  const bool draws_scene = input.scene && input.three_js;
  html += scene_section(input.scene, input.three_js);
  html += thumbnail_section(input.thumbnails);
  html += "<h2>Trajectory</h2>\n" + trajectory_views(shown, input.ground_truth);
  html +=
      "<p>Views: the top view shows the two axes along which the ground truth moves most, the "
      "side view the first of them against the axis along which it moves least.</p>\n";
  if (ate) {
    html += error_plot(*ate);
  }
  html += line_count_plot(input.stats);
  html += "<h2>Timing</h2>\n" + stage_table(input.stats) + timing_plot(input.stats);
  html += report_scripts(draws_scene);
  html += "</body></html>\n";
  return html;
}

std::filesystem::path write_run_report(const std::filesystem::path& run_dir) {
  RunReportInput input = read_run_directory(run_dir);
  if (input.scene) {
    // Copied, not inlined: the page stays small and readable, and the run folder (which holds
    // the thumbnails too) is what gets copied elsewhere.
    try {
      write_file_atomically(run_dir / ReportThreeJs::file, read_three_js());
      input.three_js = true;
    } catch (const Error& error) {
      spdlog::warn("report without its 3-D view: {}", error.what());
    }
  }
  const auto out = run_dir / "report.html";
  write_file_atomically(out, render_run_report(input));
  return out;
}

}  // namespace stillslam
