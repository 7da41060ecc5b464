// The CLI end to end, as a user runs it: synth -> run -> eval -> report, real data, and every
// kind of broken input giving a clear error that names the file and a non-zero exit.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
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

// Synthetic sequences shared by the tests of this file (rendering them is the slow part), each
// rendered when a test first needs it.
class CliEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dir_ = std::make_unique<TempDir>(); }
  static void TearDownTestSuite() { dir_.reset(); }

  static fs::path sequence() { return static_room(*dir_ / "room", 150, 7); }
  static fs::path scratch(const std::string& name) { return *dir_ / name; }

  // A copy of the short synthetic sequence that a test may break.
  static fs::path copy_of_sequence(const std::string& name) {
    const auto copy = scratch(name);
    fs::copy(static_room(*dir_ / "small", 20, 7), copy, fs::copy_options::recursive);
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
  // Every tracked frame passed the local-map test, so it kept at least its 30 inliers
  // (TrackingSettings::min_local_map_inliers, ORB-SLAM2's figure; the first frame counts the
  // landmarks it made).
  ASSERT_TRUE(stats["summary"]["inliers"].is_object()) << stats["summary"].dump();
  EXPECT_EQ(stats["summary"]["inliers"]["frames"], 150);
  EXPECT_GE(stats["summary"]["inliers"]["min"].get<double>(), 30.0);
  EXPECT_GE(stats["frames"][10]["inliers"].get<int>(), 30);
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
  EXPECT_TRUE(stats["summary"]["inliers"].is_null()) << "dense odometry matches no landmarks";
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

TEST_F(CliEndToEnd, MissingImageFailsTheRunWhenAskedTo) {
  const auto dataset = copy_of_sequence("missing-image");
  const auto first_rgb = *fs::directory_iterator(dataset / "rgb");
  const auto name = first_rgb.path().filename().string();
  fs::remove(first_rgb.path());
  expect_clear_error(run_on(dataset, "out-missing-image", "--on-bad-frame fail"), name);
}

TEST_F(CliEndToEnd, CorruptImageFailsTheRunWhenAskedTo) {
  const auto dataset = copy_of_sequence("corrupt-image");
  std::vector<fs::path> depth_files;
  for (const auto& entry : fs::directory_iterator(dataset / "depth")) {
    depth_files.push_back(entry.path());
  }
  std::sort(depth_files.begin(), depth_files.end());
  const auto victim = depth_files.at(3);
  write_text(victim, "this is not a PNG");
  expect_clear_error(run_on(dataset, "out-corrupt-image", "--on-bad-frame fail"),
                     victim.filename().string());
}

TEST_F(CliEndToEnd, EveryFrameBadIsAnError) {
  const auto dataset = copy_of_sequence("all-bad");
  for (const auto& entry : fs::directory_iterator(dataset / "depth")) {
    write_text(entry.path(), "this is not a PNG");
  }
  expect_clear_error(run_on(dataset, "out-all-bad"), "every one of the 20 frames was skipped");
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

// --- a long recording with bad frames and a gap --------------------------------------------

// The frames of a TUM list file, with column 0 (and `second_column`, when >= 0) as timestamps:
// rows with first timestamp in [remove_from, remove_to) are dropped, and later ones moved `shift`
// seconds on, as if the recording had paused (comments are kept).
void rewrite_timestamps(const fs::path& file, double remove_from, double remove_to, double shift,
                        int second_column = -1) {
  std::istringstream lines(read_text(file));
  std::string text;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') {
      text += line + "\n";
      continue;
    }
    std::istringstream fields(line);
    std::vector<std::string> columns;
    for (std::string field; fields >> field;) {
      columns.push_back(field);
    }
    const double timestamp = std::stod(columns.at(0));
    if (timestamp >= remove_from && timestamp < remove_to) {
      continue;
    }
    if (timestamp >= remove_to) {
      for (const int column : {0, second_column}) {
        if (column >= 0) {
          columns.at(static_cast<std::size_t>(column)) = fmt::format(
              "{:.6f}", std::stod(columns.at(static_cast<std::size_t>(column))) + shift);
        }
      }
    }
    std::string joined;
    for (const auto& column : columns) {
      joined += (joined.empty() ? "" : " ") + column;
    }
    text += joined + "\n";
  }
  write_text(file, text);
}

std::vector<std::pair<double, std::string>> associated_frames(const fs::path& dataset) {
  std::istringstream lines(read_text(dataset / "associations.txt"));
  std::vector<std::pair<double, std::string>> frames;
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line[0] != '#') {
      std::istringstream fields(line);
      double timestamp = 0.0;
      std::string colour;
      fields >> timestamp >> colour;
      frames.emplace_back(timestamp, colour);
    }
  }
  return frames;
}

// Issue 16, bad frames: one truncated JPEG, one 8-bit depth, one missing depth file and a
// 5-second gap (frames 60-89 missing, the clock moved on by 4 s more). The run goes to the end,
// names each bad file in the log and in stats.json, relocalises after the gap and tracks every
// good frame.
TEST_F(CliEndToEnd, BadFramesAreSkippedByNameAndAGapIsRelocalised) {
  const auto dataset = scratch("bad-frames");
  fs::copy(sequence(), dataset, fs::copy_options::recursive);
  const auto frames = associated_frames(dataset);
  ASSERT_EQ(frames.size(), 150u);
  const auto colour_of = [&](std::size_t i) { return dataset / frames.at(i).second; };
  const auto depth_of = [&](std::size_t i) { return dataset / "depth" / colour_of(i).filename(); };

  const fs::path truncated = colour_of(20);
  const cv::Mat colour = cv::imread(truncated.string());
  std::vector<unsigned char> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", colour, jpeg));
  jpeg.resize(jpeg.size() / 2);
  write_text(truncated, std::string(jpeg.begin(), jpeg.end()));
  ASSERT_FALSE(cv::imread(truncated.string()).empty()) << "OpenCV decodes half a JPEG silently";

  const fs::path shallow = depth_of(40);
  cv::Mat eight_bit;
  cv::imread(shallow.string(), cv::IMREAD_UNCHANGED).convertTo(eight_bit, CV_8U, 1.0 / 256.0);
  ASSERT_TRUE(cv::imwrite(shallow.string(), eight_bit));

  const fs::path missing = depth_of(50);
  fs::remove(missing);

  const double gap_from = frames.at(60).first;
  const double gap_to = frames.at(90).first;
  rewrite_timestamps(dataset / "associations.txt", gap_from, gap_to, 4.0, 2);
  rewrite_timestamps(dataset / "groundtruth.txt", gap_from, gap_to, 4.0);
  rewrite_timestamps(dataset / "masks.txt", gap_from, gap_to, 4.0);

  const auto result = run_on(dataset, "out-bad-frames");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (const auto& bad : {truncated, shallow, missing}) {
    EXPECT_NE(result.output.find(bad.string()), std::string::npos) << bad << result.output;
  }
  const auto stats = read_json(scratch("out-bad-frames") / "stats.json");
  ASSERT_EQ(stats["skipped"].size(), 3u) << stats["skipped"].dump(1);
  EXPECT_EQ(stats["skipped"][0]["file"], truncated.string());
  EXPECT_NE(stats["skipped"][0]["problem"].get<std::string>().find("truncated JPEG"),
            std::string::npos);
  EXPECT_EQ(stats["skipped"][1]["file"], shallow.string());
  EXPECT_NE(stats["skipped"][1]["problem"].get<std::string>().find("8-bit unsigned"),
            std::string::npos);
  EXPECT_EQ(stats["skipped"][2]["file"], missing.string());
  EXPECT_EQ(stats["skipped"][2]["problem"], "image file does not exist");
  EXPECT_EQ(stats["summary"]["skipped"], 3);

  // 150 frames less the 30 of the gap and the 3 bad ones: every one tracked.
  EXPECT_EQ(stats["frames"].size(), 117u);
  EXPECT_EQ(stats["summary"]["tracked"], 117);
  EXPECT_GE(stats["summary"]["tracker"]["relocalisations"].get<double>(), 1.0);
  const auto metrics = read_json(scratch("out-bad-frames") / "metrics.json");
  EXPECT_EQ(metrics["ate"]["pairs"], 117);
  EXPECT_LT(metrics["ate"]["rmse"].get<double>(), 0.005);
  std::cout << "[ bad frames ] ATE " << metrics["ate"]["rmse"].get<double>() << " m, "
            << stats["summary"]["tracker"]["relocalisations"] << " relocalisation(s)\n";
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
