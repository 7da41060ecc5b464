// The SLAM system end to end through the CLI on synthetic sequences: accuracy on a static room,
// recovery from a blackout by relocalisation, bit-for-bit determinism, loop closing on a room
// gone round; and on the real Bonn crowd sequence, dynamic-feature rejection against none.
#include <gtest/gtest.h>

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

class SlamSequences : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dir_ = std::make_unique<TempDir>(); }
  static void TearDownTestSuite() { dir_.reset(); }

  static fs::path path(const std::string& name) { return *dir_ / name; }
  // The static room, 300 frames, rendered when a test first needs it.
  static fs::path room() { return static_room(path("static"), 300, 3); }

  static nlohmann::json run(const fs::path& dataset, const std::string& name,
                            const std::string& extra = "") {
    const auto out = path(name);
    const auto result =
        run_command(cli() + " run --deterministic --dataset " + quoted(dataset.string()) +
                    " --out " + quoted(out.string()) + " " + extra);
    EXPECT_EQ(result.exit_code, 0) << result.output;
    nlohmann::json both;
    both["stats"] = read_json(out / "stats.json");
    both["metrics"] = read_json(out / "metrics.json");
    return both;
  }

  static inline std::unique_ptr<TempDir> dir_;
};

// The synthetic rooms have nothing that moves: the SLAM core alone (Dynamics.strategy=none) is
// what these tests measure, and they need no detector models.
constexpr const char* kNoDetector = "--set Dynamics.strategy=none";

TEST_F(SlamSequences, StaticRoomIsTrackedToMillimetres) {
  const auto result = run(room(), "static-run", kNoDetector);
  EXPECT_EQ(result["stats"]["summary"]["tracked"], 300);
  EXPECT_EQ(result["stats"]["summary"]["lost"], 0);
  EXPECT_GT(result["stats"]["summary"]["tracker"]["keyframes"].get<double>(), 5);
  EXPECT_LE(result["metrics"]["ate"]["rmse"].get<double>(), 0.005);
}

// Lines on (FLD, in tracking and in every bundle adjustment): the static room is still tracked on
// every frame to the points-only test's bound, and the map holds line landmarks.
TEST_F(SlamSequences, StaticRoomWithLinesIsTrackedToMillimetres) {
  const auto result = run(room(), "static-lines-run",
                          std::string(kNoDetector) +
                              " --max-frames 150 --set Lines.enabled=1 --set Lines.detector=fld");
  EXPECT_EQ(result["stats"]["summary"]["tracked"], 150);
  EXPECT_EQ(result["stats"]["summary"]["lost"], 0);
  EXPECT_GT(result["stats"]["summary"]["tracker"]["line_landmarks"].get<double>(), 0);
  EXPECT_LE(result["metrics"]["ate"]["rmse"].get<double>(), 0.005);
}

void expect_identical_runs(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(read_text(a / "trajectory.txt"), read_text(b / "trajectory.txt"));
  EXPECT_EQ(read_text(a / "keyframes.txt"), read_text(b / "keyframes.txt"));
}

TEST_F(SlamSequences, DeterministicModeReproducesBitForBit) {
  run(room(), "det-a", std::string(kNoDetector) + " --max-frames 120");
  run(room(), "det-b", std::string(kNoDetector) + " --max-frames 120");
  expect_identical_runs(path("det-a"), path("det-b"));
}

// With lines: line landmarks in bundle adjustment once keyframes are made (runs used to part
// there: bundle_adjuster eliminated points and lines in the order malloc happened to place them).
TEST_F(SlamSequences, DeterministicModeWithLinesReproducesBitForBit) {
  const std::string settings =
      std::string(kNoDetector) + " --max-frames 120 --set Lines.enabled=1 --set Lines.detector=fld";
  run(path("static"), "det-lines-a", settings);
  run(path("static"), "det-lines-b", settings);
  expect_identical_runs(path("det-lines-a"), path("det-lines-b"));
}

// The same with the default strategy: the detector and the dynamics stage on every frame.
TEST_F(SlamSequences, DeterministicModeWithTheDetectorReproducesBitForBit) {
  STILLSLAM_REQUIRE_SHARED(models, "models/yolox_nano");
  run(room(), "det-detector-a", "--max-frames 60");
  run(room(), "det-detector-b", "--max-frames 60");
  expect_identical_runs(path("det-detector-a"), path("det-detector-b"));
}

TEST_F(SlamSequences, RelocalisesAfterThirtyBlackFrames) {
  // Frames 150-179 go black (the lens covered); depth stays, colour has no features.
  const auto dataset = path("blackout");
  fs::copy(room(), dataset, fs::copy_options::recursive);
  std::vector<fs::path> colour;
  for (const auto& entry : fs::directory_iterator(dataset / "rgb")) {
    colour.push_back(entry.path());
  }
  std::sort(colour.begin(), colour.end());
  const cv::Mat black = cv::Mat::zeros(480, 640, CV_8UC3);
  for (std::size_t i = 150; i < 180; ++i) {
    ASSERT_TRUE(cv::imwrite(colour.at(i).string(), black));
  }
  const auto result = run(dataset, "blackout-run", kNoDetector);
  const auto& frames = result["stats"]["frames"];
  ASSERT_EQ(frames.size(), 300u);
  for (std::size_t i = 150; i < 180; ++i) {
    EXPECT_EQ(frames[i]["state"], "lost") << "frame " << i;
  }
  // Tracking is back within a few frames of the light returning, and stays.
  int first_ok = -1;
  for (std::size_t i = 180; i < 300; ++i) {
    if (frames[i]["state"] == "ok") {
      first_ok = static_cast<int>(i);
      break;
    }
  }
  ASSERT_GE(first_ok, 180);
  EXPECT_LE(first_ok, 190);
  for (std::size_t i = static_cast<std::size_t>(first_ok); i < 300; ++i) {
    EXPECT_EQ(frames[i]["state"], "ok") << "frame " << i;
  }
  EXPECT_LE(result["metrics"]["ate"]["rmse"].get<double>(), 0.005);
}

// Issue 3, loop closing: the camera goes round the room one and a half times, so its revisit of
// the start spans the three consecutive keyframes that ORB-SLAM2's consistency check wants (a
// sequence ending where it began gives one or two). The loop must be closed, and closing it
// must lower the ATE of the same run with loop closing off.
TEST_F(SlamSequences, RevisitedStartClosesALoopAndLowersTheAte) {
  const auto dataset = path("loop");
  const auto made =
      render_synthetic("--scenario loop --frames 360 --loop-revisit 0.5 --seed 3", dataset);
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const auto closing = run(dataset, "loop-on", kNoDetector);
  const auto open = run(dataset, "loop-off", std::string(kNoDetector) + " --set Loop.enabled=0");
  EXPECT_EQ(closing["stats"]["summary"]["lost"], 0);
  EXPECT_GE(closing["stats"]["summary"]["tracker"]["loops_closed"].get<double>(), 1.0);
  EXPECT_EQ(open["stats"]["summary"]["tracker"]["loops_closed"].get<double>(), 0.0);
  const double closed_ate = closing["metrics"]["ate"]["rmse"].get<double>();
  const double open_ate = open["metrics"]["ate"]["rmse"].get<double>();
  std::cout << "[ loop ] ATE with loop closing " << closed_ate << " m, without " << open_ate
            << " m\n";
  EXPECT_LT(closed_ate, open_ate);
}

// Issue "dynamic feature rejection": real people walking through the Bonn crowd sequence. The
// combined strategy must track every frame within 0.025 m and beat ORB-SLAM behaviour (none)
// at least five times over.
TEST(DynamicSequences, BonnCrowdCombinedTracksEveryFrameAndBeatsNoRejection) {
  STILLSLAM_REQUIRE_SHARED(bonn, "data/bonn_crowd_f000-399");
  STILLSLAM_REQUIRE_SHARED(models, "models/yolox_nano");
  const TempDir dir;
  auto run = [&](const std::string& strategy) {
    const auto out = dir / strategy;
    const auto result =
        run_command(cli() + " run --deterministic --dataset " + quoted(bonn.string()) + " --out " +
                    quoted(out.string()) + " --set Dynamics.strategy=" + strategy);
    EXPECT_EQ(result.exit_code, 0) << result.output;
    nlohmann::json both;
    both["stats"] = read_json(out / "stats.json");
    both["metrics"] = read_json(out / "metrics.json");
    return both;
  };
  const auto combined = run("combined");
  const auto none = run("none");
  EXPECT_EQ(combined["stats"]["summary"]["tracked"], 400);
  EXPECT_EQ(combined["stats"]["summary"]["lost"], 0);
  const double combined_ate = combined["metrics"]["ate"]["rmse"].get<double>();
  const double none_ate = none["metrics"]["ate"]["rmse"].get<double>();
  std::cout << "[ bonn_crowd ] ATE combined " << combined_ate << " m, none " << none_ate << " m\n";
  EXPECT_LE(combined_ate, 0.025);
  EXPECT_GE(none_ate, 5.0 * combined_ate);
}

}  // namespace
}  // namespace stillslam::test
