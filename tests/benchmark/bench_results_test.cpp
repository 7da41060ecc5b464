// Bench rows come from the files `run` wrote, unchanged: the table's figures are metrics.json's
// and stats.json's; jobs that did not finish are rows that say why; several machines' folders
// merge, and a job found twice is an error.
#include "stillslam/benchmark/bench_results.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// A job folder as `stillslam run` leaves it (only the fields the bench reads).
void write_run(const fs::path& folder, const std::string& strategy, double ate_rmse,
               bool with_scores) {
  write(folder / "stats.json",
        R"({"run": {"dataset": "/data/bonn_crowd/", "tracker": "slam", "deterministic": false},
            "settings": {"Dynamics.strategy": ")" +
            strategy + R"("},
            "summary": {"frames": 400, "tracked": 398, "lost": 2, "skipped": 1, "fps": 31.25,
                        "stage_ms": {"track_total": {"median": 25.5, "p95": 38.25},
                                     "features": {"median": 9.0, "p95": 12.0},
                                     "lines": {"median": 7.0, "p95": 9.0}},
                        "dynamics": )" +
            (with_scores ? R"({"ground_truth": {"recall": 0.97, "precision": 0.86}})"
                         : std::string("null")) +
            "}}");
  write(folder / "metrics.json", R"({"ate": {"rmse": )" + std::to_string(ate_rmse) +
                                     R"(, "mean": 0.02, "median": 0.018, "std": 0.01},
       "rpe": {"delta": 1.0, "unit": "s",
               "translation": {"rmse": 0.0224, "mean": 0.02, "median": 0.02, "std": 0.009},
               "rotation": {"rmse": 0.705, "mean": 0.6, "median": 0.6, "std": 0.3}}})");
}

TEST(BenchResults, RowsHoldTheRunsOwnFigures) {
  const test::TempDir root;
  write_run(root / "bonn-combined", "combined", 0.0228, true);
  const auto row = read_bench_row(root.path(), "bonn-combined", std::nullopt);
  ASSERT_TRUE(row.complete);
  EXPECT_EQ(row.sequence, "bonn_crowd");
  EXPECT_EQ(row.strategy, "combined");
  EXPECT_FALSE(row.deterministic);
  EXPECT_EQ(row.frames, 400U);
  EXPECT_EQ(row.tracked, 398U);
  EXPECT_EQ(row.lost, 2U);
  EXPECT_EQ(row.skipped, 1U);
  EXPECT_DOUBLE_EQ(row.fps, 31.25);
  ASSERT_TRUE(row.ate.has_value());
  EXPECT_DOUBLE_EQ(row.ate->rmse, 0.0228);
  EXPECT_DOUBLE_EQ(row.ate->median, 0.018);
  ASSERT_TRUE(row.rpe_rotation.has_value());
  EXPECT_DOUBLE_EQ(row.rpe_rotation->rmse, 0.705);
  EXPECT_EQ(row.dynamic_recall, 0.97);
  EXPECT_EQ(row.dynamic_precision, 0.86);

  const std::string table = bench_markdown({row});
  EXPECT_NE(
      table.find("| bonn-combined | bonn_crowd | auto | slam | combined | real time | 0.0228 | "
                 "0.0200 | 0.0180 | 0.0100 | 0.0224 | 0.705 | 31.2 | 400 | 2 | 0.970 | "
                 "0.860 |"),
      std::string::npos)
      << table;
  // The speed table: stages in the order a frame meets them, later ones after.
  EXPECT_NE(table.find("| job | run | fps | features ms (median / p95) | track_total ms (median / "
                       "p95) | lines ms (median / p95) |"),
            std::string::npos)
      << table;
  EXPECT_NE(
      table.find("| bonn-combined | real time | 31.2 | 9.0 / 12.0 | 25.5 / 38.2 | 7.0 / 9.0 |"),
      std::string::npos)
      << table;
  const auto json = bench_json({row});
  EXPECT_DOUBLE_EQ(json["jobs"][0]["stage_ms"]["track_total"]["p95"].get<double>(), 38.25);
  EXPECT_DOUBLE_EQ(json["jobs"][0]["ate"]["rmse"].get<double>(), 0.0228);
  EXPECT_EQ(json["jobs"][0]["lost"].get<int>(), 2);
}

TEST(BenchResults, AJobThatDidNotFinishSaysWhy) {
  const test::TempDir root;
  write(root / "broken.log",
        "starting\nstillslam: error: /seq/rgb.txt: no such file\n"
        "Run with --help for more information.\n");
  const auto failed = read_bench_row(root.path(), "broken", std::nullopt);
  EXPECT_FALSE(failed.complete);
  EXPECT_NE(failed.problem.find("stillslam: error: /seq/rgb.txt: no such file"), std::string::npos);
  const auto pending = read_bench_row(root.path(), "pending", std::nullopt);
  EXPECT_NE(pending.problem.find("has not run"), std::string::npos);
  EXPECT_NE(bench_markdown({failed}).find("| broken |  | | | | failed: stillslam: error:"),
            std::string::npos);
}

TEST(BenchResults, MachinesFoldersMergeAndAJobTwiceIsAnError) {
  const test::TempDir first;
  const test::TempDir second;
  write_run(first / "a", "none", 0.5, false);
  write_run(second / "b", "combined", 0.02, false);
  const auto rows = collect_bench_rows({first.path(), second.path()});
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[0].name, "a");
  EXPECT_EQ(rows[1].name, "b");
  // No scores in any row: no score columns.
  EXPECT_EQ(bench_markdown(rows).find("recall"), std::string::npos);

  BenchJob job;
  job.name = "b";
  job.dataset = "/data/bonn_crowd";
  const auto listed = collect_bench_rows({job}, {first.path(), second.path()});
  ASSERT_EQ(listed.size(), 1U);
  EXPECT_TRUE(listed[0].complete);
  EXPECT_EQ(listed[0].folder, second / "b");

  write_run(second / "a", "none", 0.5, false);
  EXPECT_THROW((void)collect_bench_rows({first.path(), second.path()}), Error);
}

TEST(BenchResults, AMalformedStatsFileIsNamed) {
  const test::TempDir root;
  write(root / "x" / "stats.json", "{\"summary\": ");
  try {
    (void)read_bench_row(root.path(), "x", std::nullopt);
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("stats.json: not valid JSON"), std::string::npos);
  }
  write(root / "y" / "stats.json", "[1, 2]");
  EXPECT_THROW((void)read_bench_row(root.path(), "y", std::nullopt), Error);
}

}  // namespace
}  // namespace stillslam
