#include "stillslam/benchmark/bench_results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>

#include "stillslam/util/error.hpp"
#include "stillslam/util/json_file.hpp"

namespace stillslam {
namespace {

using nlohmann::json;

// A value of `object` at `key` as T, or `fallback` when absent or of another type; stats.json
// written by older versions may lack newer fields.
template <typename T>
T value_or(const json& object, const char* key, T fallback) {
  if (!object.is_object() || !object.contains(key)) {
    return fallback;
  }
  const auto& value = object.at(key);
  if constexpr (std::is_same_v<T, std::string>) {
    return value.is_string() ? value.get<std::string>() : fallback;
  } else if constexpr (std::is_same_v<T, bool>) {
    return value.is_boolean() ? value.get<bool>() : fallback;
  } else if constexpr (std::is_same_v<T, std::size_t>) {  // counts: never from a float
    return value.is_number_unsigned() ? value.get<std::size_t>() : fallback;
  } else {
    return value.is_number() ? value.get<T>() : fallback;
  }
}

// The object at `key`, or an empty one when it is absent or not an object.
const json& member(const json& object, const char* key) {
  static const json empty = json::object();
  if (object.is_object() && object.contains(key) && object.at(key).is_object()) {
    return object.at(key);
  }
  return empty;
}

std::optional<ErrorSummary> error_summary(const json& object) {
  if (!object.is_object() || !object.contains("rmse") || !object.at("rmse").is_number()) {
    return std::nullopt;
  }
  return ErrorSummary{value_or(object, "rmse", 0.0), value_or(object, "mean", 0.0),
                      value_or(object, "median", 0.0), value_or(object, "std", 0.0)};
}

std::optional<double> optional_number(const json& object, const char* key) {
  if (object.is_object() && object.contains(key) && object.at(key).is_number()) {
    return object.at(key).get<double>();
  }
  return std::nullopt;
}

std::string fixed(const std::optional<double>& value, int digits) {
  return value ? fmt::format("{:.{}f}", *value, digits) : std::string("–");
}

json summary_json(const std::optional<ErrorSummary>& summary) {
  if (!summary) {
    return nullptr;
  }
  return json{{"rmse", summary->rmse},
              {"mean", summary->mean},
              {"median", summary->median},
              {"std", summary->std}};
}

// The stages in the order a frame meets them; others (added later) follow alphabetically.
std::vector<std::string> stage_columns(const std::vector<BenchRow>& rows) {
  static const std::vector<std::string> kOrder = {"load",     "features", "detection",  "dynamics",
                                                  "tracking", "mapping",  "track_total"};
  std::vector<std::string> columns;
  std::vector<std::string> others;
  for (const auto& row : rows) {
    for (const auto& [stage, timing] : row.stage_ms) {
      auto& list =
          std::find(kOrder.begin(), kOrder.end(), stage) != kOrder.end() ? columns : others;
      if (std::find(list.begin(), list.end(), stage) == list.end()) {
        list.push_back(stage);
      }
    }
  }
  std::sort(columns.begin(), columns.end(), [](const std::string& a, const std::string& b) {
    return std::find(kOrder.begin(), kOrder.end(), a) < std::find(kOrder.begin(), kOrder.end(), b);
  });
  std::sort(others.begin(), others.end());
  columns.insert(columns.end(), others.begin(), others.end());
  return columns;
}

std::string speed_markdown(const std::vector<BenchRow>& rows) {
  const auto columns = stage_columns(rows);
  if (columns.empty()) {
    return "";
  }
  std::string table = "\n| job | run | fps |";
  std::string rule = "|---|---|---:|";
  for (const auto& stage : columns) {
    table += fmt::format(" {} ms (median / p95) |", stage);
    rule += "---:|";
  }
  table += "\n" + rule + "\n";
  for (const auto& row : rows) {
    if (!row.complete) {
      continue;
    }
    table += fmt::format("| {} | {} | {:.1f} |", row.name,
                         row.deterministic ? "deterministic" : "real time", row.fps);
    for (const auto& stage : columns) {
      const auto found = row.stage_ms.find(stage);
      table += found == row.stage_ms.end()
                   ? std::string(" – |")
                   : fmt::format(" {:.1f} / {:.1f} |", found->second.median, found->second.p95);
    }
    table += '\n';
  }
  return table;
}

}  // namespace

std::string job_failure_message(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos &&
        line.rfind("Run with --help", 0) != 0) {
      last = line;
    }
  }
  return last;
}

BenchRow read_bench_row(const std::filesystem::path& root, const std::string& name,
                        const std::optional<BenchJob>& job) {
  const auto folder = root / name;
  BenchRow row;
  row.name = name;
  row.folder = folder;
  if (job) {
    row.sequence = job->dataset.filename().string();
    row.mode = job->mode.value_or("");
    row.deterministic = job->deterministic;
  }
  const auto stats_file = folder / "stats.json";
  std::error_code error;
  if (!std::filesystem::is_regular_file(stats_file, error)) {
    const auto log = job_log(root, name);
    const std::string message = job_failure_message(log);
    row.problem = message.empty() ? fmt::format("no {}: the job has not run", stats_file.string())
                                  : fmt::format("{} (log: {})", message, log.string());
    return row;
  }
  const auto metrics_file = folder / "metrics.json";
  std::optional<json> metrics;
  if (std::filesystem::is_regular_file(metrics_file, error)) {
    metrics = read_json_file(metrics_file);
  }
  return bench_row_from_json(std::move(row), read_json_file(stats_file), stats_file, metrics,
                             metrics_file);
}

BenchRow bench_row_from_json(BenchRow row, const json& stats,
                             const std::filesystem::path& stats_file,
                             const std::optional<json>& metrics,
                             const std::filesystem::path& metrics_file) {
  if (!stats.is_object() || !stats.contains("summary") || !stats.at("summary").is_object()) {
    throw Error(stats_file, "has no \"summary\" object (not a stats.json of `stillslam run`)");
  }
  row.complete = true;
  const json& summary = stats.at("summary");
  const json& run = member(stats, "run");
  const json& settings = member(stats, "settings");
  const std::filesystem::path dataset = value_or(run, "dataset", std::string());
  if (!dataset.empty()) {
    row.sequence = dataset.lexically_normal().filename().string();
    if (row.sequence.empty()) {  // a dataset path given with a trailing slash
      row.sequence = dataset.lexically_normal().parent_path().filename().string();
    }
  }
  row.tracker = value_or(run, "tracker", std::string());
  row.deterministic = value_or(run, "deterministic", row.deterministic);
  // The strategy belongs to the SLAM tracker; the odometry baseline has none.
  if (row.tracker.empty() || row.tracker == "slam") {
    row.strategy = value_or(settings, "Dynamics.strategy", std::string());
  }
  row.frames = value_or<std::size_t>(summary, "frames", 0);
  row.tracked = value_or<std::size_t>(summary, "tracked", 0);
  row.lost = value_or<std::size_t>(summary, "lost", 0);
  row.skipped = value_or<std::size_t>(summary, "skipped", 0);
  row.fps = value_or(summary, "fps", 0.0);
  for (const auto& [stage, timing] : member(summary, "stage_ms").items()) {
    if (timing.is_object()) {
      TimingSummary& read = row.stage_ms[stage];
      read.count = value_or<std::size_t>(timing, "count", 0);
      read.mean = value_or(timing, "mean", 0.0);
      read.median = value_or(timing, "median", 0.0);
      read.p95 = value_or(timing, "p95", 0.0);
      read.max = value_or(timing, "max", 0.0);
    }
  }
  const json& scored = member(member(summary, "dynamics"), "ground_truth");
  row.dynamic_recall = optional_number(scored, "recall");
  row.dynamic_precision = optional_number(scored, "precision");
  if (metrics) {
    if (!metrics->is_object()) {
      throw Error(metrics_file, "is not a JSON object (not a metrics.json of `stillslam run`)");
    }
    row.ate = error_summary(member(*metrics, "ate"));
    const json& rpe = member(*metrics, "rpe");
    row.rpe_translation = error_summary(member(rpe, "translation"));
    row.rpe_rotation = error_summary(member(rpe, "rotation"));
    row.rpe_delta = value_or(rpe, "delta", 0.0);
    row.rpe_unit = value_or(rpe, "unit", std::string());
  }
  return row;
}

std::vector<BenchRow> collect_bench_rows(const std::vector<BenchJob>& jobs,
                                         const std::vector<std::filesystem::path>& roots) {
  std::vector<BenchRow> rows;
  for (const auto& job : jobs) {
    std::filesystem::path where = roots.front();
    for (const auto& root : roots) {
      std::error_code error;
      if (std::filesystem::is_regular_file(root / job.name / "stats.json", error)) {
        where = root;
        break;
      }
    }
    rows.push_back(read_bench_row(where, job.name, job));
  }
  return rows;
}

std::vector<BenchRow> collect_bench_rows(const std::vector<std::filesystem::path>& roots) {
  std::map<std::string, std::filesystem::path> roots_by_name;
  for (const auto& root : roots) {
    std::error_code error;
    if (!std::filesystem::is_directory(root, error)) {
      throw Error(root, "not a directory (expected the --out folder of `stillslam bench`)");
    }
    for (const auto& entry : std::filesystem::directory_iterator(root)) {
      if (!entry.is_directory() || !std::filesystem::exists(entry.path() / "stats.json")) {
        continue;
      }
      const std::string name = entry.path().filename().string();
      const auto [where, added] = roots_by_name.emplace(name, root);
      if (!added) {
        throw Error(entry.path(), fmt::format("job \"{}\" is also in {}: collect each job once",
                                              name, (where->second / name).string()));
      }
    }
  }
  if (roots_by_name.empty()) {
    throw Error(roots.front(), "holds no job folder with a stats.json");
  }
  std::vector<BenchRow> rows;
  for (const auto& [name, root] : roots_by_name) {
    rows.push_back(read_bench_row(root, name, std::nullopt));
  }
  return rows;
}

std::string bench_markdown(const std::vector<BenchRow>& rows) {
  const bool scored = std::any_of(rows.begin(), rows.end(), [](const BenchRow& row) {
    return row.dynamic_recall.has_value() || row.dynamic_precision.has_value();
  });
  std::string rpe_per = "1 s";
  for (const auto& row : rows) {
    if (row.rpe_translation) {
      rpe_per = fmt::format("{:g} {}", row.rpe_delta, row.rpe_unit == "s" ? "s" : "frames");
      break;
    }
  }
  std::string table = fmt::format(
      "| job | sequence | mode | tracker | strategy | run | ATE RMSE (m) | ATE mean | ATE median | "
      "ATE std | "
      "RPE trans. RMSE (m / {0}) | RPE rot. RMSE (° / {0}) | fps | frames | lost |{1}\n"
      "|---|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|{2}\n",
      rpe_per, scored ? " dyn. recall | dyn. precision |" : "", scored ? "---:|---:|" : "");
  for (const auto& row : rows) {
    if (!row.complete) {
      table += fmt::format("| {} | {} | | | | failed: {} |||||||||{}\n", row.name, row.sequence,
                           row.problem, scored ? "||" : "");
      continue;
    }
    const auto part = [](const std::optional<ErrorSummary>& summary, double ErrorSummary::*field,
                         int digits) {
      return summary ? fixed((*summary).*field, digits) : std::string("–");
    };
    table += fmt::format(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1f} | {} | {} |",
        row.name, row.sequence, row.mode.empty() ? "auto" : row.mode,
        row.tracker.empty() ? "–" : row.tracker, row.strategy.empty() ? "–" : row.strategy,
        row.deterministic ? "deterministic" : "real time", part(row.ate, &ErrorSummary::rmse, 4),
        part(row.ate, &ErrorSummary::mean, 4), part(row.ate, &ErrorSummary::median, 4),
        part(row.ate, &ErrorSummary::std, 4), part(row.rpe_translation, &ErrorSummary::rmse, 4),
        part(row.rpe_rotation, &ErrorSummary::rmse, 3), row.fps, row.frames, row.lost);
    if (scored) {
      table +=
          fmt::format(" {} | {} |", fixed(row.dynamic_recall, 3), fixed(row.dynamic_precision, 3));
    }
    table += '\n';
  }
  return table + speed_markdown(rows);
}

json bench_json(const std::vector<BenchRow>& rows) {
  json list = json::array();
  for (const auto& row : rows) {
    json entry{{"name", row.name},
               {"folder", row.folder.string()},
               {"complete", row.complete},
               {"sequence", row.sequence},
               {"mode", row.mode.empty() ? json(nullptr) : json(row.mode)}};
    if (!row.complete) {
      entry["problem"] = row.problem;
      list.push_back(entry);
      continue;
    }
    entry["tracker"] = row.tracker;
    entry["strategy"] = row.strategy;
    entry["deterministic"] = row.deterministic;
    entry["frames"] = row.frames;
    entry["tracked"] = row.tracked;
    entry["lost"] = row.lost;
    entry["skipped"] = row.skipped;
    entry["fps"] = row.fps;
    entry["ate"] = summary_json(row.ate);
    entry["rpe"] = json{{"delta", row.rpe_delta},
                        {"unit", row.rpe_unit},
                        {"translation", summary_json(row.rpe_translation)},
                        {"rotation", summary_json(row.rpe_rotation)}};
    entry["dynamic_recall"] = row.dynamic_recall ? json(*row.dynamic_recall) : json(nullptr);
    entry["dynamic_precision"] =
        row.dynamic_precision ? json(*row.dynamic_precision) : json(nullptr);
    json stages = json::object();
    for (const auto& [stage, timing] : row.stage_ms) {
      stages[stage] = json{{"count", timing.count},
                           {"mean", timing.mean},
                           {"median", timing.median},
                           {"p95", timing.p95},
                           {"max", timing.max}};
    }
    entry["stage_ms"] = stages;
    list.push_back(entry);
  }
  return json{{"jobs", list}};
}

}  // namespace stillslam
