// Monocular end to end through the CLI: a static synthetic room in TUM layout run with
// --mode mono (colour only) initialises from two views and tracks to the end, its trajectory
// scored after a Sim(3) alignment; a EuRoC-layout folder runs mono on cam0.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_run.hpp"
#include "support/process.hpp"
#include "support/temp_dir.hpp"

namespace stillslam::test {
namespace {

namespace fs = std::filesystem;

constexpr int kMonoFrames = 150;
// Measured on this room (seed 3, 150 frames, deterministic): map from frames 0 and 5, 145 of 145
// frames after it tracked, Sim(3) ATE RMSE 0.0022 m (stereo on the same room: 0.0020 m). The
// bound is the 1 cm issue 11 sets for synthetic stereo: a wrong two-view motion, or scale drift
// without keyframes (the map growing from the first two keyframes only, a bug this caught:
// 0.0196 m), lands above it.
constexpr double kMonoRoomAteBound = 0.01;

class MonocularSequences : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    const auto room = synth_static_room(path("room"), kMonoFrames, 3);
    ASSERT_EQ(room.exit_code, 0) << room.output;
    const auto euroc =
        render_synthetic("--layout euroc --scenario static --frames 40 --seed 3", path("euroc"));
    ASSERT_EQ(euroc.exit_code, 0) << euroc.output;
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static fs::path path(const std::string& name) { return *dir_ / name; }

  static inline std::unique_ptr<TempDir> dir_;
};

TEST_F(MonocularSequences, StaticRoomInitialisesWithinThirtyFramesAndTracksToTheEnd) {
  const auto result = run_without_detector(path("room"), path("room-mono"), "--mode mono");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto stats = read_json(path("room-mono") / "stats.json");
  EXPECT_EQ(stats["run"]["sensor"], "mono");
  const auto& summary = stats["summary"];
  const int before_map = summary["not_initialised"].get<int>();
  std::cout << "mono synthetic room: map from frame " << before_map << ", " << summary["tracked"]
            << " tracked, " << summary["lost"] << " lost\n";
  // Issue 11: initialised within 30 frames, and every frame after that tracked.
  EXPECT_LE(before_map, 30);
  EXPECT_EQ(summary["lost"], 0);
  EXPECT_EQ(summary["tracked"].get<int>(), kMonoFrames - before_map);

  const auto metrics = read_json(path("room-mono") / "metrics.json");
  EXPECT_EQ(metrics["ate"]["alignment"], "sim3");
  const double ate = metrics["ate"]["rmse"].get<double>();
  const double scale = metrics["ate"]["scale"].get<double>();
  std::cout << "mono synthetic room: Sim(3) ATE RMSE " << ate << " m, scale " << scale << '\n';
  // The bound: see kMonoRoomAteBound's comment.
  EXPECT_LT(ate, kMonoRoomAteBound);
  EXPECT_GT(scale, 0.0);
}

TEST_F(MonocularSequences, EurocFolderRunsMonoOnCam0) {
  const auto result = run_without_detector(path("euroc"), path("euroc-mono"), "--mode mono");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto stats = read_json(path("euroc-mono") / "stats.json");
  EXPECT_EQ(stats["run"]["sensor"], "mono");
  EXPECT_GT(stats["summary"]["tracked"].get<int>(), 0);
}

TEST_F(MonocularSequences, DeterministicMonoRunsReproduceBitForBit) {
  ASSERT_EQ(
      run_without_detector(path("room"), path("det-a"), "--mode mono --max-frames 60").exit_code,
      0);
  ASSERT_EQ(
      run_without_detector(path("room"), path("det-b"), "--mode mono --max-frames 60").exit_code,
      0);
  const std::string a = read_text(path("det-a") / "trajectory.txt");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(read_text(path("det-b") / "trajectory.txt"), a);
  EXPECT_EQ(read_text(path("det-b") / "keyframes.txt"), read_text(path("det-a") / "keyframes.txt"));
}

// Issue 11, Sim(3) loop closing: the camera goes round the room one and a half times (the
// sequence slam_test closes an RGB-D loop on). Monocular, the loop must be closed and lower the
// Sim(3) ATE of the same run with loop closing off. Measured (deterministic, this binary):
// 0.0037 m closed in Sim(3), 0.0112 m with loop closing off (0.0049 m when the loop was
// corrected in SE(3), before monocular loops were similarities).
TEST(MonocularLoop, RevisitedStartClosesASim3LoopAndLowersTheAte) {
  const TempDir dir;
  const auto made =
      render_synthetic("--scenario loop --frames 360 --loop-revisit 0.5 --seed 3", dir / "loop");
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const auto closing = run_without_detector(dir / "loop", dir / "on", "--mode mono");
  ASSERT_EQ(closing.exit_code, 0) << closing.output;
  const auto open =
      run_without_detector(dir / "loop", dir / "off", "--mode mono --set Loop.enabled=0");
  ASSERT_EQ(open.exit_code, 0) << open.output;
  const auto closing_stats = read_json(dir / "on" / "stats.json");
  EXPECT_GE(closing_stats["summary"]["tracker"]["loops_closed"].get<double>(), 1.0);
  EXPECT_EQ(closing_stats["summary"]["lost"], 0);
  const double closed_ate = read_json(dir / "on" / "metrics.json")["ate"]["rmse"].get<double>();
  const double open_ate = read_json(dir / "off" / "metrics.json")["ate"]["rmse"].get<double>();
  std::cout << "[ mono loop ] Sim(3) ATE with loop closing " << closed_ate << " m, without "
            << open_ate << " m\n";
  EXPECT_LT(closed_ate, open_ate);
}

}  // namespace
}  // namespace stillslam::test
