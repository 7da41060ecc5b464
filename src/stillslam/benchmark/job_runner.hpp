#pragma once
// Runs one benchmark job as its own `stillslam run` process: a job that fails or crashes is one
// failed row, not the end of the benchmark, and each job starts from a fresh process as it would
// on a cluster node.
#include <filesystem>
#include <string>
#include <vector>

namespace stillslam {

struct JobOutcome {
  int exit_code = -1;  // when the process exited
  int signal = 0;      // when a signal ended it
  [[nodiscard]] bool succeeded() const { return exit_code == 0 && signal == 0; }
};

// Starts `executable` with `arguments`, its stdout and stderr going to `log` (created or
// truncated), and waits for it. Throws Error naming the log or the executable when either
// cannot be opened or started.
JobOutcome run_job_process(const std::filesystem::path& executable,
                           const std::vector<std::string>& arguments,
                           const std::filesystem::path& log);

// This process's own executable (so `bench` runs jobs with the same build).
[[nodiscard]] std::filesystem::path current_executable();

}  // namespace stillslam
