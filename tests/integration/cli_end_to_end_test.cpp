// The CLI end to end, as a user runs it: synth -> run -> eval -> report, real data, and every
// kind of broken input giving a clear error that names the file and a non-zero exit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/cli_run.hpp"
#include "support/process.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace stillslam::test {
namespace {

namespace fs = std::filesystem;

std::size_t count_pose_lines(const fs::path& file) {
  std::ifstream in(file);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') {
      ++lines;
    }
  }
  return lines;
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::trunc);
  out << text;
}

// One synthetic sequence shared by the tests of this file (rendering it is the slow part).
class CliEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    const auto result =
        run_command(cli() + " synth --scenario static --frames 150 --seed 7 --out " +
                    quoted((*dir_ / "room").string()));
    ASSERT_EQ(result.exit_code, 0) << result.output;
    // The broken-input tests copy and damage a short sequence.
    const auto small =
        run_command(cli() + " synth --quiet --scenario static --frames 20 --seed 7 --out " +
                    quoted((*dir_ / "small").string()));
    ASSERT_EQ(small.exit_code, 0) << small.output;
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static fs::path sequence() { return *dir_ / "room"; }
  static fs::path scratch(const std::string& name) { return *dir_ / name; }

  // A copy of the short synthetic sequence that a test may break.
  static fs::path copy_of_sequence(const std::string& name) {
    const auto copy = scratch(name);
    fs::copy(*dir_ / "small", copy, fs::copy_options::recursive);
    return copy;
  }

  // The synthetic room has nothing that moves, so these runs leave the detector out
  // (Dynamics.strategy=none): they test the run path, and need no model files. The default
  // strategy is tested below on real people (with ../shared) and without its models.
  static CommandResult run_on(const fs::path& dataset, const std::string& name,
                              const std::string& extra = "") {
    return run_command(cli() + " run --deterministic --set Dynamics.strategy=none --dataset " +
                       quoted(dataset.string()) + " --out " + quoted(scratch(name).string()) + " " +
                       extra);
  }

  static inline std::unique_ptr<TempDir> dir_;
};

TEST_F(CliEndToEnd, RunWritesTrajectoryStatsAndMetrics) {
  const auto result = run_on(sequence(), "run");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("ATE RMSE"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("warn"), std::string::npos) << result.output;

  const auto out = scratch("run");
  EXPECT_EQ(count_pose_lines(out / "trajectory.txt"), 150u);
  EXPECT_GE(count_pose_lines(out / "keyframes.txt"), 2u);
  const auto stats = read_json(out / "stats.json");
  ASSERT_EQ(stats["frames"].size(), 150u);
  EXPECT_EQ(stats["summary"]["tracked"], 150);
  EXPECT_TRUE(stats["frames"][10]["timings_ms"].contains("features"));
  EXPECT_TRUE(stats["frames"][10]["timings_ms"].contains("tracking"));
  EXPECT_TRUE(stats["frames"][10]["timings_ms"].contains("load"));
  EXPECT_EQ(stats["run"]["tracker"], "slam");
  EXPECT_EQ(stats["settings"]["DepthMapFactor"], "5000");
  const auto metrics = read_json(out / "metrics.json");
  EXPECT_EQ(metrics["ate"]["pairs"], 150);
  // The SLAM system on a noise-free synthetic room: millimetres (issue 3 asks <= 5 mm).
  EXPECT_LT(metrics["ate"]["rmse"].get<double>(), 0.005);
  EXPECT_EQ(metrics["rpe"]["unit"], "s");
}

TEST_F(CliEndToEnd, OdometryBaselineRunsOnTheSameData) {
  const auto result = run_on(sequence(), "odometry", "--tracker rgbd-odometry");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto stats = read_json(scratch("odometry") / "stats.json");
  EXPECT_EQ(stats["run"]["tracker"], "rgbd-odometry");
  EXPECT_TRUE(stats["frames"][10]["timings_ms"].contains("odometry"));
  EXPECT_EQ(stats["summary"]["tracked"], 150);
  // Dense odometry on a noise-free synthetic room over 5 s drifts by centimetres, not more.
  EXPECT_LT(read_json(scratch("odometry") / "metrics.json")["ate"]["rmse"].get<double>(), 0.05);
}

TEST_F(CliEndToEnd, EvalReproducesTheRunsMetricsAndReportRenders) {
  ASSERT_EQ(run_on(sequence(), "eval-run").exit_code, 0);
  const auto out = scratch("eval-run");
  const auto json = scratch("eval.json");
  const auto eval =
      run_command(cli() + " eval --gt " + quoted((out / "groundtruth.txt").string()) + " --est " +
                  quoted((out / "trajectory.txt").string()) + " --json " + quoted(json.string()));
  ASSERT_EQ(eval.exit_code, 0) << eval.output;
  const auto from_eval = read_json(json);
  const auto from_run = read_json(out / "metrics.json");
  // The files hold the same poses; reading normalises each quaternion again, which may move
  // the last bits, so agreement is to rounding (1e-12 m), not to the bit.
  EXPECT_NEAR(from_eval["ate"]["rmse"].get<double>(), from_run["ate"]["rmse"].get<double>(), 1e-12);
  EXPECT_NEAR(from_eval["rpe"]["translation"]["rmse"].get<double>(),
              from_run["rpe"]["translation"]["rmse"].get<double>(), 1e-12);

  const auto report = run_command(cli() + " report " + quoted(out.string()));
  ASSERT_EQ(report.exit_code, 0) << report.output;
  const auto html = read_text(out / "report.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("Trajectory, top view"), std::string::npos);
  EXPECT_NE(html.find("Translational error over time"), std::string::npos);
  EXPECT_NE(html.find("tracking"), std::string::npos);
}

TEST_F(CliEndToEnd, ConsistencyScoresTheGroundTruthAndARunAgainstTheImages) {
  ASSERT_EQ(run_on(sequence(), "consistency-run").exit_code, 0);
  const auto trajectory = scratch("consistency-run") / "trajectory.txt";
  const auto pairs = scratch("consistency-pairs.txt");
  const auto result =
      run_command(cli() + " consistency --dataset " + quoted(sequence().string()) +
                  " --trajectory " + quoted(trajectory.string()) + " --gap 30 --step 30 " +
                  "--pairs-output " + quoted(pairs.string()));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("4 frame pairs 30 frames apart"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("ground-truth (colour camera)"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find(trajectory.string()), std::string::npos) << result.output;
  EXPECT_EQ(count_pose_lines(pairs), 8u);  // 4 pairs x (ground truth, the run)

  // The synthetic room's settings have no depth camera to move a ground truth from.
  const auto depth = run_command(cli() + " consistency --dataset " + quoted(sequence().string()) +
                                 " --ground-truth-camera depth");
  EXPECT_NE(depth.exit_code, 0);
  EXPECT_NE(depth.output.find("orbslam_settings.yaml"), std::string::npos) << depth.output;
  EXPECT_NE(depth.output.find("DepthCamera"), std::string::npos) << depth.output;
}

TEST_F(CliEndToEnd, DeterministicRunsAreIdentical) {
  ASSERT_EQ(run_on(sequence(), "det-a", "--max-frames 40").exit_code, 0);
  ASSERT_EQ(run_on(sequence(), "det-b", "--max-frames 40").exit_code, 0);
  EXPECT_EQ(read_text(scratch("det-a") / "trajectory.txt"),
            read_text(scratch("det-b") / "trajectory.txt"));
  EXPECT_EQ(count_pose_lines(scratch("det-a") / "trajectory.txt"), 40u);
}

TEST_F(CliEndToEnd, PlaybackRateFeedsInRecordedTime) {
  const auto out = scratch("playback");
  const auto result = run_command(cli() +
                                  " run --set Dynamics.strategy=none --playback-rate 2 "
                                  "--max-frames 60 --dataset " +
                                  quoted(sequence().string()) + " --out " + quoted(out.string()));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto stats = read_json(out / "stats.json");
  const std::size_t handled = stats["frames"].size();
  const std::size_t dropped = stats["summary"]["dropped"].get<std::size_t>();
  EXPECT_EQ(handled + dropped, 60u);
  // 60 frames at 30 Hz played twice as fast take about a second of wall time.
  EXPECT_GE(stats["summary"]["wall_s"].get<double>(), 0.9);
}

// --- broken inputs: each names the file and the problem, exit code 2 -----------------------

void expect_clear_error(const CommandResult& result, const std::string& must_name) {
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("error"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find(must_name), std::string::npos) << result.output;
}

TEST_F(CliEndToEnd, MissingSettingsFileIsAnError) {
  const auto dataset = copy_of_sequence("no-settings");
  fs::remove(dataset / "orbslam_settings.yaml");
  expect_clear_error(run_on(dataset, "out-no-settings"), "orbslam_settings.yaml");
}

TEST_F(CliEndToEnd, InvalidSettingsValueNamesTheKey) {
  const auto dataset = copy_of_sequence("bad-settings");
  const auto settings = dataset / "orbslam_settings.yaml";
  std::string text = read_text(settings);
  const auto at = text.find("DepthMapFactor:");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "DepthMapFactor: 0.0");
  write_text(settings, text);
  expect_clear_error(run_on(dataset, "out-bad-settings"), "DepthMapFactor");
}

TEST_F(CliEndToEnd, MissingImageNamesTheFile) {
  const auto dataset = copy_of_sequence("missing-image");
  const auto first_rgb = *fs::directory_iterator(dataset / "rgb");
  const auto name = first_rgb.path().filename().string();
  fs::remove(first_rgb.path());
  expect_clear_error(run_on(dataset, "out-missing-image"), name);
}

TEST_F(CliEndToEnd, CorruptImageNamesTheFile) {
  const auto dataset = copy_of_sequence("corrupt-image");
  std::vector<fs::path> depth_files;
  for (const auto& entry : fs::directory_iterator(dataset / "depth")) {
    depth_files.push_back(entry.path());
  }
  std::sort(depth_files.begin(), depth_files.end());
  const auto victim = depth_files.at(3);
  write_text(victim, "this is not a PNG");
  expect_clear_error(run_on(dataset, "out-corrupt-image"), victim.filename().string());
}

TEST_F(CliEndToEnd, UnorderedTimestampsNameTheList) {
  const auto dataset = copy_of_sequence("unordered");
  fs::remove(dataset / "associations.txt");
  std::istringstream lines(read_text(dataset / "rgb.txt"));
  std::vector<std::string> kept;
  for (std::string line; std::getline(lines, line);) {
    kept.push_back(line);
  }
  ASSERT_GT(kept.size(), 10u);
  std::swap(kept[6], kept[8]);
  std::string text;
  for (const auto& line : kept) {
    text += line + "\n";
  }
  write_text(dataset / "rgb.txt", text);
  expect_clear_error(run_on(dataset, "out-unordered"), "rgb.txt");
}

// A fresh clone has no detector models: the default strategy must say which file is missing and
// how to get it, before any frame is tracked.
TEST_F(CliEndToEnd, DefaultStrategyWithoutModelsNamesTheMissingModel) {
  const TempDir empty_models;
  const auto result = run_command(cli() + " run --deterministic --set Semantics.modelsDir=" +
                                  quoted(empty_models.path().string()) + " --dataset " +
                                  quoted(sequence().string()) + " --out " +
                                  quoted(scratch("out-no-models").string()));
  expect_clear_error(result, empty_models.path().string());
  EXPECT_NE(result.output.find("download_models.sh"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(scratch("out-no-models") / "trajectory.txt"));
}

TEST_F(CliEndToEnd, MissingDatasetIsAnError) {
  const auto result = run_on(scratch("does-not-exist"), "out-missing");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find("does-not-exist"), std::string::npos) << result.output;
}

// --- real data from ../shared ----------------------------------------------------------------

// The default strategy (the detector on every frame) on real data: needs the data and the models.
void expect_clean_run_on_shared(const std::string& relative, const fs::path& out, int max_frames) {
  STILLSLAM_REQUIRE_SHARED(dataset, relative);
  STILLSLAM_REQUIRE_SHARED(models, "models/yolox_nano");
  const auto result =
      run_command(cli() + " run --deterministic --max-frames " + std::to_string(max_frames) +
                  " --dataset " + quoted(dataset.string()) + " --out " + quoted(out.string()));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(result.output.find("warn"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("ATE RMSE"), std::string::npos) << result.output;
  EXPECT_EQ(read_json(out / "stats.json")["frames"].size(), static_cast<std::size_t>(max_frames));
}

TEST_F(CliEndToEnd, ReadsBonnCrowdWithoutWarnings) {
  expect_clean_run_on_shared("data/bonn_crowd_f000-399", scratch("bonn"), 30);
}

TEST_F(CliEndToEnd, ReadsSevenScenesWithoutWarnings) {
  expect_clean_run_on_shared("data/7scenes_redkitchen_f000-599", scratch("7scenes"), 30);
}

TEST_F(CliEndToEnd, ReadsTumDeskWithoutWarnings) {
  expect_clean_run_on_shared("data/tum/rgbd_dataset_freiburg1_desk_9frames", scratch("tum"), 9);
}

}  // namespace
}  // namespace stillslam::test
