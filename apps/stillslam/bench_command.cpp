// `stillslam bench`: a list of (sequence, mode, strategy) jobs run as `stillslam run`s, and the
// papers' tables of their figures (Markdown and JSON). `--list` prints the jobs as command lines
// for GNU parallel or a cluster; `--collect` merges the folders they wrote.

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "stillslam/benchmark/bench_jobs.hpp"
#include "stillslam/benchmark/bench_results.hpp"
#include "stillslam/benchmark/job_runner.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam::cli {
namespace {

struct BenchArguments {
  std::filesystem::path jobs;
  std::filesystem::path out;
  bool list = false;
  std::vector<std::filesystem::path> collect;
  bool collecting = false;
  std::vector<std::string> only;
  int job_index = -1;
};

std::vector<BenchJob> selected_jobs(const std::vector<BenchJob>& jobs, const BenchArguments& args) {
  if (args.job_index >= 0) {
    if (static_cast<std::size_t>(args.job_index) >= jobs.size()) {
      throw Error(args.jobs, fmt::format("--job-index {} but the file lists {} jobs (0 to {})",
                                         args.job_index, jobs.size(), jobs.size() - 1));
    }
    return {jobs[static_cast<std::size_t>(args.job_index)]};
  }
  if (args.only.empty()) {
    return jobs;
  }
  std::vector<BenchJob> chosen;
  for (const auto& name : args.only) {
    const auto found = std::find_if(jobs.begin(), jobs.end(),
                                    [&name](const BenchJob& job) { return job.name == name; });
    if (found == jobs.end()) {
      throw Error(args.jobs, fmt::format("--only {}: no job of that name", name));
    }
    chosen.push_back(*found);
  }
  return chosen;
}

void write_tables(const std::filesystem::path& out, const std::vector<BenchRow>& rows) {
  const std::string markdown = bench_markdown(rows);
  std::filesystem::create_directories(out);
  write_file_atomically(out / "bench.md", markdown);
  // Replace, not throw on, bytes that are not UTF-8 (a dataset path may hold any bytes).
  write_file_atomically(
      out / "bench.json",
      bench_json(rows).dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  std::cout << markdown << "tables written to " << (out / "bench.md").string() << " and "
            << (out / "bench.json").string() << '\n';
}

int execute(const BenchArguments& args) {
  if (args.collecting) {
    auto roots = args.collect.empty() ? std::vector<std::filesystem::path>{args.out} : args.collect;
    const auto rows = args.jobs.empty() ? collect_bench_rows(roots)
                                        : collect_bench_rows(read_bench_jobs(args.jobs), roots);
    write_tables(args.out, rows);
    return 0;
  }
  if (args.jobs.empty()) {
    throw Error("stillslam bench: --jobs FILE is needed (or --collect DIR...)");
  }
  const auto jobs = selected_jobs(read_bench_jobs(args.jobs), args);
  const auto executable = current_executable();
  const auto out = std::filesystem::absolute(args.out);
  if (args.list) {
    for (const auto& job : jobs) {
      auto words = run_arguments(job, out);
      words.insert(words.begin(), executable.string());
      std::cout << shell_command(words) << '\n';
    }
    return 0;
  }
  std::filesystem::create_directories(out);
  bool all_succeeded = true;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const auto& job = jobs[i];
    const auto log = job_log(out, job.name);
    std::cout << fmt::format("[{}/{}] {}: ", i + 1, jobs.size(), job.name) << std::flush;
    const JobOutcome outcome = run_job_process(executable, run_arguments(job, out), log);
    if (outcome.succeeded()) {
      std::cout << job_failure_message(log) << '\n';
      continue;
    }
    all_succeeded = false;
    std::cout << (outcome.signal != 0 ? fmt::format("ended by signal {}", outcome.signal)
                                      : fmt::format("failed (exit {})", outcome.exit_code))
              << ": " << job_failure_message(log) << " (log: " << log.string() << ")\n";
  }
  // The tables cover every job of the file: the ones run here and any run before into --out.
  write_tables(out, collect_bench_rows(read_bench_jobs(args.jobs), {out}));
  return all_succeeded ? 0 : 1;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArguments>();
  CLI::App* bench = app.add_subcommand(
      "bench",
      "Run a list of (sequence, mode, strategy) jobs and print the papers' tables: ATE, RPE, "
      "fps and lost frames as Markdown (OUT/bench.md) and JSON (OUT/bench.json)");
  bench->add_option("--jobs", args->jobs, "JSON job list (see bench/papers_table.json)")
      ->check(CLI::ExistingFile);
  bench->add_option("--out", args->out, "folder for the jobs' run folders, logs and tables")
      ->required();
  bench->add_flag("--list", args->list,
                  "print each job as one `stillslam run` command line instead of running it "
                  "(for GNU parallel, Slurm arrays, ...; then `bench --collect`)");
  bench
      ->add_option("--collect", args->collect,
                   "run nothing: make the tables from the job folders under these folders "
                   "(default: --out), e.g. the --out folders of several machines")
      ->expected(0, 1 << 16)
      ->check(CLI::ExistingDirectory);
  bench->add_option("--only", args->only, "run only the jobs of these names");
  bench
      ->add_option("--job-index", args->job_index,
                   "run only the job at this 0-based position (e.g. $SLURM_ARRAY_TASK_ID)")
      ->check(CLI::NonNegativeNumber);
  bench->callback([args, bench] {
    args->collecting = bench->count("--collect") > 0;
    const int code = execute(*args);
    if (code != 0) {
      throw CLI::RuntimeError(code);
    }
  });
}

}  // namespace stillslam::cli
