// `stillslam bench` end to end: a job list run on a short synthetic sequence gives exactly the
// figures (and files) `stillslam run` gives for the same command; --list prints those commands;
// --collect rebuilds the tables from the folders; a failing job is a row naming its error.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/cli_run.hpp"
#include "support/process.hpp"
#include "support/temp_dir.hpp"

namespace stillslam::test {
namespace {

namespace fs = std::filesystem;

TEST(BenchCommand, ReproducesWhatRunGivesAndCollectsTheTables) {
  const TempDir dir;
  const auto room = dir / "room";
  const auto synth = render_synthetic("--scenario static --frames 40 --seed 3", room);
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  // Nothing moves in the synthetic room: no detector (and so no model files) needed.
  const auto direct =
      run_command(cli() + " run --deterministic --set Dynamics.strategy=none " + "--dataset " +
                  quoted(room.string()) + " --out " + quoted((dir / "direct").string()));
  ASSERT_EQ(direct.exit_code, 0) << direct.output;

  write_text(dir / "jobs.json", R"({"defaults": {"strategy": "none"},
    "jobs": [{"name": "room-none", "dataset": "room"},
             {"name": "missing", "dataset": "no_such_sequence"}]})");
  const auto jobs = quoted((dir / "jobs.json").string());
  const auto out = dir / "bench";
  const auto bench =
      run_command(cli() + " bench --jobs " + jobs + " --out " + quoted(out.string()));
  EXPECT_EQ(bench.exit_code, 1) << bench.output;  // one job failed
  ASSERT_TRUE(fs::exists(out / "bench.json")) << bench.output;

  EXPECT_EQ(read_text(out / "room-none" / "trajectory.txt"),
            read_text(dir / "direct" / "trajectory.txt"));
  const auto metrics = read_json(dir / "direct" / "metrics.json");
  const auto table = read_json(out / "bench.json");
  ASSERT_EQ(table["jobs"].size(), 2U);
  const auto& row = table["jobs"][0];
  EXPECT_EQ(row["name"], "room-none");
  EXPECT_TRUE(row["complete"].get<bool>());
  EXPECT_EQ(row["strategy"], "none");
  EXPECT_EQ(row["frames"].get<int>(), 40);
  EXPECT_EQ(row["lost"].get<int>(), 0);
  EXPECT_EQ(row["ate"]["rmse"].get<double>(), metrics["ate"]["rmse"].get<double>());
  EXPECT_EQ(row["rpe"]["translation"]["rmse"].get<double>(),
            metrics["rpe"]["translation"]["rmse"].get<double>());
  const auto& failed = table["jobs"][1];
  EXPECT_FALSE(failed["complete"].get<bool>());
  EXPECT_NE(failed["problem"].get<std::string>().find("no_such_sequence"), std::string::npos);
  const std::string markdown = read_text(out / "bench.md");
  EXPECT_NE(markdown.find("| room-none | room | auto | slam | none | deterministic | "),
            std::string::npos)
      << markdown;

  // --list: the same run command, one per line, for other machines to run.
  const auto list = run_command(cli() + " bench --jobs " + jobs + " --out " + quoted(out.string()) +
                                " --list --only room-none");
  ASSERT_EQ(list.exit_code, 0) << list.output;
  EXPECT_NE(list.output.find(" run --dataset " + room.string() + " --out " +
                             (out / "room-none").string() +
                             " --deterministic --set Dynamics.strategy=none\n"),
            std::string::npos)
      << list.output;

  // --collect from another folder gives the same rows.
  const auto collected = run_command(cli() + " bench --out " + quoted((dir / "merged").string()) +
                                     " --collect " + quoted(out.string()));
  ASSERT_EQ(collected.exit_code, 0) << collected.output;
  const auto merged = read_json(dir / "merged" / "bench.json");
  ASSERT_EQ(merged["jobs"].size(), 1U);  // only finished jobs have a folder to collect
  EXPECT_EQ(merged["jobs"][0]["ate"], row["ate"]);
}

}  // namespace
}  // namespace stillslam::test
