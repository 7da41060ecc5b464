#pragma once
// The job list of `stillslam bench`: which sequences to run, in which mode and with which
// dynamic-rejection strategy, each one a plain `stillslam run` command. Because every job is a
// command line, the same list runs here one after another, or on many machines (GNU parallel,
// Slurm arrays) from `bench --list`, and `bench --collect` merges what they wrote.
//
// The file is JSON:
//   {"defaults": {"deterministic": true, "set": ["ORBextractor.nFeatures=1000"]},
//    "jobs": [{"name": "bonn-combined", "dataset": "../data/bonn_crowd_f000-399",
//              "strategy": "combined"}, ...]}
// Paths are relative to the job file's folder. A job's keys override the defaults; its "set"
// entries come after the defaults' ones.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stillslam {

struct BenchJob {
  std::string name;  // the job's output folder under the bench's --out; [A-Za-z0-9._-]+
  std::filesystem::path dataset;
  std::optional<std::filesystem::path> settings;  // default: the dataset's own settings file
  std::optional<std::string> mode;                // run --mode (default: from the dataset)
  std::optional<std::string> tracker;             // run --tracker (default: slam)
  std::optional<std::string> strategy;            // Dynamics.strategy
  bool deterministic = true;                      // real-time runs give the fps column
  std::size_t max_frames = 0;                     // 0: every frame
  std::optional<double> playback_rate;            // real-time runs only
  std::vector<std::string> overrides;             // run --set KEY=VALUE
};

// Reads and checks a job file; throws Error naming the file and the job for unknown keys,
// wrong types, duplicate or unsafe names, and zero jobs.
[[nodiscard]] std::vector<BenchJob> read_bench_jobs(const std::filesystem::path& file);

// Parses the text of a job file whose relative paths are relative to `base`.
[[nodiscard]] std::vector<BenchJob> parse_bench_jobs(std::string_view text,
                                                     const std::filesystem::path& base,
                                                     const std::filesystem::path& file);

// The arguments after the executable that run `job`, writing into out_root / job.name.
[[nodiscard]] std::vector<std::string> run_arguments(const BenchJob& job,
                                                     const std::filesystem::path& out_root);

// Where `bench` keeps a job's console output: beside its folder, since `run` owns the folder.
[[nodiscard]] std::filesystem::path job_log(const std::filesystem::path& out_root,
                                            const std::string& name);

// One POSIX shell command line: each word single-quoted where it needs to be.
[[nodiscard]] std::string shell_command(const std::vector<std::string>& words);

}  // namespace stillslam
