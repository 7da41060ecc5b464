// The bench job list: defaults and per-job keys, paths relative to the file, the `run` command
// each job becomes, and clear errors for every malformed list.
#include "stillslam/benchmark/bench_jobs.hpp"

#include <gtest/gtest.h>

#include <string>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

std::vector<BenchJob> parse(const std::string& text) {
  return parse_bench_jobs(text, "/data/bench", "jobs.json");
}

std::string error_of(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(BenchJobs, DefaultsApplyAndJobsOverrideThem) {
  const auto jobs = parse(R"({
    "defaults": {"strategy": "combined", "max_frames": 100, "set": ["A.b=1"]},
    "jobs": [{"name": "bonn", "dataset": "../seq/bonn", "set": ["C.d=2"]},
             {"dataset": "/abs/room", "strategy": "none", "deterministic": false,
              "playback_rate": 1.0, "mode": "mono"}]})");
  ASSERT_EQ(jobs.size(), 2U);
  EXPECT_EQ(jobs[0].name, "bonn");
  EXPECT_EQ(jobs[0].dataset, "/data/seq/bonn");
  EXPECT_EQ(jobs[0].strategy, "combined");
  EXPECT_EQ(jobs[0].max_frames, 100U);
  EXPECT_TRUE(jobs[0].deterministic);
  EXPECT_EQ(jobs[0].overrides, (std::vector<std::string>{"A.b=1", "C.d=2"}));
  // Unnamed jobs are named after the dataset, mode, strategy and run kind.
  EXPECT_EQ(jobs[1].name, "room-mono-none-realtime");
  EXPECT_EQ(jobs[1].dataset, "/abs/room");
  EXPECT_EQ(jobs[1].overrides, (std::vector<std::string>{"A.b=1"}));
  EXPECT_FALSE(jobs[1].deterministic);
  EXPECT_EQ(jobs[1].playback_rate, 1.0);
}

TEST(BenchJobs, EachJobIsOneRunCommand) {
  const auto jobs = parse(R"({"jobs": [
    {"name": "a", "dataset": "seq", "strategy": "none", "mode": "rgbd", "max_frames": 5,
     "set": ["ORBextractor.nFeatures=1500"]},
    {"name": "b", "dataset": "seq", "deterministic": false, "playback_rate": 0.5,
     "tracker": "rgbd-odometry", "settings": "s.yaml"}]})");
  EXPECT_EQ(
      run_arguments(jobs[0], "/out"),
      (std::vector<std::string>{"run", "--dataset", "/data/bench/seq", "--out", "/out/a",
                                "--deterministic", "--mode", "rgbd", "--max-frames", "5", "--set",
                                "Dynamics.strategy=none", "--set", "ORBextractor.nFeatures=1500"}));
  EXPECT_EQ(run_arguments(jobs[1], "/out"),
            (std::vector<std::string>{"run", "--dataset", "/data/bench/seq", "--out", "/out/b",
                                      "--settings", "/data/bench/s.yaml", "--tracker",
                                      "rgbd-odometry", "--playback-rate", "0.5"}));
  EXPECT_EQ(job_log("/out", "a"), "/out/a.log");
}

TEST(BenchJobs, ShellCommandsQuoteWhatTheShellWouldSplit) {
  EXPECT_EQ(shell_command({"stillslam", "run", "--set", "Key=1"}), "stillslam run --set Key=1");
  EXPECT_EQ(shell_command({"run", "/my data/seq", "it's", ""}), "run '/my data/seq' 'it'\\''s' ''");
}

TEST(BenchJobs, MalformedListsAreClearErrors) {
  EXPECT_NE(error_of("{").find("jobs.json: not valid JSON"), std::string::npos);
  EXPECT_NE(error_of("[]").find("must be an object with a \"jobs\" list"), std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": []})").find("lists no jobs"), std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [], "job": 1})").find("unknown key \"job\""), std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"name": "x"}]})").find("job 1: has no \"dataset\""),
            std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"dataset": "s", "strategey": "none"}]})")
                .find("job 1: unknown key \"strategey\""),
            std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"dataset": "s", "deterministic": "yes"}]})")
                .find("\"deterministic\" must be true or false"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"dataset": "s", "max_frames": -3}]})")
                .find("\"max_frames\" must be a non-negative integer"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"dataset": "s", "set": ["novalue"]}]})")
                .find("list of \"Key=value\" strings"),
            std::string::npos);
  EXPECT_NE(
      error_of(R"({"jobs": [{"dataset": "s", "name": "../up"}]})").find("not a plain folder name"),
      std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"dataset": "s", "name": "a"}, {"dataset": "t", "name": "a"}]})")
                .find("job 2: name \"a\" is used twice"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"jobs": [{"dataset": "s", "playback_rate": 1}]})")
                .find("needs \"deterministic\": false"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"defaults": {"name": "x"}, "jobs": [{"dataset": "s"}]})")
                .find("belongs to a job"),
            std::string::npos);
}

TEST(BenchJobs, AMissingFileIsNamed) {
  try {
    (void)read_bench_jobs("/nonexistent/jobs.json");
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/jobs.json: no such job file"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace stillslam
