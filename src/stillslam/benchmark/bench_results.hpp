#pragma once
// What `stillslam bench` reports for each job, read back from the files `stillslam run` wrote
// (stats.json and metrics.json in the job's folder), and the papers' tables made of them: ATE
// RMSE/mean/median/std, RPE translation/rotation, fps and lost frames, as Markdown and JSON.
// The figures are the run's own files' figures, so a table reproduces exactly what `run` gave.
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stillslam/benchmark/bench_jobs.hpp"
#include "stillslam/system/run_statistics.hpp"

namespace stillslam {

struct ErrorSummary {  // of one error series (metres, or degrees for rotation)
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
};

struct BenchRow {
  std::string name;
  std::filesystem::path folder;  // where the job wrote its files
  bool complete = false;         // stats.json was there (the run ended, by itself or a signal)
  std::string problem;           // why not, when it is not
  std::string sequence;          // the dataset folder's name
  std::string mode;              // the job's --mode, "" when the dataset decided
  std::string tracker;
  std::string strategy;  // Dynamics.strategy the run used
  bool deterministic = true;
  std::size_t frames = 0;
  std::size_t tracked = 0;
  std::size_t lost = 0;
  std::size_t skipped = 0;
  double fps = 0.0;
  std::optional<ErrorSummary> ate;              // metres
  std::optional<ErrorSummary> rpe_translation;  // metres per rpe_delta
  std::optional<ErrorSummary> rpe_rotation;     // degrees per rpe_delta
  double rpe_delta = 0.0;
  std::string rpe_unit;                           // "s" or "frames"
  std::optional<double> dynamic_recall;           // sequences with ground-truth masks
  std::optional<double> dynamic_precision;        // ditto
  std::map<std::string, TimingSummary> stage_ms;  // stats.json's per-stage timings (ms)
};

// Reads the folder `root`/`name` of one job. Without stats.json the row is incomplete and says
// why (the last message in the job's log when there is one); malformed files throw Error naming
// the file.
[[nodiscard]] BenchRow read_bench_row(const std::filesystem::path& root, const std::string& name,
                                      const std::optional<BenchJob>& job);

// The row of a finished job from its stats.json and (when the dataset has ground truth)
// metrics.json, already parsed; `stats_file` / `metrics_file` name them in errors.
[[nodiscard]] BenchRow bench_row_from_json(BenchRow row, const nlohmann::json& stats,
                                           const std::filesystem::path& stats_file,
                                           const std::optional<nlohmann::json>& metrics,
                                           const std::filesystem::path& metrics_file);

// The message a failed job ended with: the last non-empty line of its log that is not CLI11's
// "Run with --help" hint; "" when there is no log.
[[nodiscard]] std::string job_failure_message(const std::filesystem::path& log);

// Rows of every job in `jobs`, each looked up in the first of `roots` that has its folder
// (several roots: the outputs of several machines).
[[nodiscard]] std::vector<BenchRow> collect_bench_rows(
    const std::vector<BenchJob>& jobs, const std::vector<std::filesystem::path>& roots);

// Without a job list: every sub-folder of `roots` that holds a stats.json, by name; a name in
// two roots is an Error naming both folders.
[[nodiscard]] std::vector<BenchRow> collect_bench_rows(
    const std::vector<std::filesystem::path>& roots);

// Two Markdown tables: accuracy (ATE, RPE, lost frames, fps, dynamic-keypoint scores where the
// sequences have ground-truth masks) and speed (median / p95 ms per frame of each stage).
[[nodiscard]] std::string bench_markdown(const std::vector<BenchRow>& rows);
[[nodiscard]] nlohmann::json bench_json(const std::vector<BenchRow>& rows);

}  // namespace stillslam
