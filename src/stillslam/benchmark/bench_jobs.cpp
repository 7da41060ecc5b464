#include "stillslam/benchmark/bench_jobs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include <nlohmann/json.hpp>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

using nlohmann::json;

constexpr std::string_view kJobKeys[] = {"name",          "dataset",  "settings",      "mode",
                                         "tracker",       "strategy", "deterministic", "max_frames",
                                         "playback_rate", "set"};

bool safe_name(std::string_view name) {
  return !name.empty() && name != "." && name != ".." && name.size() <= 128 &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '.' || c == '_' || c == '-';
         });
}

// Reads one job (or the defaults) from `object` into `job`; `where` names it in errors.
class JobReader {
 public:
  JobReader(const std::filesystem::path& file, const std::filesystem::path& base)
      : file_(file), base_(base) {}

  void read(const json& object, const std::string& where, BenchJob& job) const {
    if (!object.is_object()) {
      fail(where, "must be an object");
    }
    for (const auto& [key, value] : object.items()) {
      if (std::find(std::begin(kJobKeys), std::end(kJobKeys), key) == std::end(kJobKeys)) {
        fail(where, fmt::format("unknown key \"{}\" (known: name, dataset, settings, mode, "
                                "tracker, strategy, deterministic, max_frames, playback_rate, "
                                "set)",
                                key));
      }
    }
    if (object.contains("name")) {
      job.name = text(object, "name", where);
    }
    if (object.contains("dataset")) {
      job.dataset = path(object, "dataset", where);
    }
    if (object.contains("settings")) {
      job.settings = path(object, "settings", where);
    }
    if (object.contains("mode")) {
      job.mode = text(object, "mode", where);
    }
    if (object.contains("tracker")) {
      job.tracker = text(object, "tracker", where);
    }
    if (object.contains("strategy")) {
      job.strategy = text(object, "strategy", where);
    }
    if (object.contains("deterministic")) {
      const auto& value = object.at("deterministic");
      if (!value.is_boolean()) {
        fail(where, "\"deterministic\" must be true or false");
      }
      job.deterministic = value.get<bool>();
    }
    if (object.contains("max_frames")) {
      const auto& value = object.at("max_frames");
      if (!value.is_number_unsigned()) {
        fail(where, "\"max_frames\" must be a non-negative integer");
      }
      job.max_frames = value.get<std::size_t>();
    }
    if (object.contains("playback_rate")) {
      const auto& value = object.at("playback_rate");
      if (!value.is_number() || !(value.get<double>() > 0.0) || value.get<double>() > 1e6) {
        fail(where, "\"playback_rate\" must be a positive number");
      }
      job.playback_rate = value.get<double>();
    }
    if (object.contains("set")) {
      const auto& value = object.at("set");
      if (!value.is_array()) {
        fail(where, "\"set\" must be a list of \"Key=value\" strings");
      }
      for (const auto& entry : value) {
        if (!entry.is_string() || entry.get<std::string>().find('=') == std::string::npos) {
          fail(where, "\"set\" must be a list of \"Key=value\" strings");
        }
        job.overrides.push_back(entry.get<std::string>());
      }
    }
  }

  [[noreturn]] void fail(const std::string& where, const std::string& problem) const {
    throw Error(file_, where + ": " + problem);
  }

 private:
  std::string text(const json& object, const char* key, const std::string& where) const {
    const auto& value = object.at(key);
    if (!value.is_string() || value.get<std::string>().empty()) {
      fail(where, fmt::format("\"{}\" must be a non-empty string", key));
    }
    return value.get<std::string>();
  }
  std::filesystem::path path(const json& object, const char* key, const std::string& where) const {
    const std::filesystem::path given = text(object, key, where);
    return given.is_absolute() ? given : (base_ / given).lexically_normal();
  }

  std::filesystem::path file_;
  std::filesystem::path base_;
};

std::string default_name(const BenchJob& job) {
  std::string name = job.dataset.filename().string();
  for (const auto* part : {&job.mode, &job.strategy}) {
    if (*part) {
      name += "-" + **part;
    }
  }
  if (!job.deterministic) {
    name += "-realtime";
  }
  return name;
}

}  // namespace

std::vector<BenchJob> parse_bench_jobs(std::string_view text, const std::filesystem::path& base,
                                       const std::filesystem::path& file) {
  json document;
  try {
    document = json::parse(text);
  } catch (const json::exception& error) {
    throw Error(file, std::string("not valid JSON: ") + error.what());
  }
  const JobReader reader(file, base);
  if (!document.is_object() || !document.contains("jobs") || !document.at("jobs").is_array()) {
    reader.fail("the file", "must be an object with a \"jobs\" list");
  }
  for (const auto& [key, value] : document.items()) {
    if (key != "jobs" && key != "defaults") {
      reader.fail("the file", fmt::format("unknown key \"{}\" (known: defaults, jobs)", key));
    }
  }
  BenchJob defaults;
  if (document.contains("defaults")) {
    reader.read(document.at("defaults"), "defaults", defaults);
    if (!defaults.name.empty()) {
      reader.fail("defaults", "\"name\" belongs to a job, not to the defaults");
    }
  }
  std::vector<BenchJob> jobs;
  std::set<std::string> names;
  const auto& list = document.at("jobs");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = fmt::format("job {}", i + 1);
    BenchJob job = defaults;
    job.overrides.clear();
    reader.read(list[i], where, job);
    job.overrides.insert(job.overrides.begin(), defaults.overrides.begin(),
                         defaults.overrides.end());
    if (job.dataset.empty()) {
      reader.fail(where, "has no \"dataset\"");
    }
    if (job.name.empty()) {
      job.name = default_name(job);
    }
    if (!safe_name(job.name)) {
      reader.fail(where, fmt::format("name \"{}\" is not a plain folder name ([A-Za-z0-9._-], at "
                                     "most 128 characters)",
                                     job.name));
    }
    if (job.playback_rate && job.deterministic) {
      reader.fail(where, "\"playback_rate\" needs \"deterministic\": false");
    }
    if (!names.insert(job.name).second) {
      reader.fail(where, fmt::format("name \"{}\" is used twice (give the jobs distinct "
                                     "\"name\"s)",
                                     job.name));
    }
    jobs.push_back(std::move(job));
  }
  if (jobs.empty()) {
    reader.fail("the file", "lists no jobs");
  }
  return jobs;
}

std::vector<BenchJob> read_bench_jobs(const std::filesystem::path& file) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw Error(file, "no such job file");
  }
  const auto size = std::filesystem::file_size(file, error);
  if (error || size > (std::uintmax_t{16} << 20)) {
    throw Error(file, "cannot read (or larger than 16 MiB)");
  }
  std::string text(static_cast<std::size_t>(size), '\0');
  FILE* in = std::fopen(file.c_str(), "rb");
  if (in == nullptr) {
    throw Error(file, "cannot open");
  }
  const std::size_t got = std::fread(text.data(), 1, text.size(), in);
  std::fclose(in);
  text.resize(got);
  return parse_bench_jobs(text, std::filesystem::absolute(file).parent_path(), file);
}

std::vector<std::string> run_arguments(const BenchJob& job, const std::filesystem::path& out_root) {
  std::vector<std::string> words = {"run", "--dataset", job.dataset.string(), "--out",
                                    (out_root / job.name).string()};
  if (job.deterministic) {
    words.emplace_back("--deterministic");
  }
  const auto add = [&words](const char* flag, const std::string& value) {
    words.emplace_back(flag);
    words.push_back(value);
  };
  if (job.settings) {
    add("--settings", job.settings->string());
  }
  if (job.mode) {
    add("--mode", *job.mode);
  }
  if (job.tracker) {
    add("--tracker", *job.tracker);
  }
  if (job.max_frames > 0) {
    add("--max-frames", std::to_string(job.max_frames));
  }
  if (job.playback_rate) {
    add("--playback-rate", fmt::format("{}", *job.playback_rate));
  }
  if (job.strategy) {
    add("--set", "Dynamics.strategy=" + *job.strategy);
  }
  for (const auto& entry : job.overrides) {
    add("--set", entry);
  }
  return words;
}

std::filesystem::path job_log(const std::filesystem::path& out_root, const std::string& name) {
  return out_root / (name + ".log");
}

std::string shell_command(const std::vector<std::string>& words) {
  std::string line;
  for (const auto& word : words) {
    if (!line.empty()) {
      line += ' ';
    }
    const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
             std::string_view("-_./=:,+@%").find(c) != std::string_view::npos;
    });
    if (plain) {
      line += word;
      continue;
    }
    line += '\'';
    for (const char c : word) {
      line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    line += '\'';
  }
  return line;
}

}  // namespace stillslam
