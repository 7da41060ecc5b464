// `stillslam view`'s content: a finished run's files read once; frames served by number; a run
// folder without its map, or with a broken one, is an error naming the file.
#include "stillslam/viewer/recorded_run.hpp"

#include <gtest/gtest.h>

#include "stillslam/io/map_files.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

void write_run(const std::filesystem::path& dir) {
  nlohmann::json stats;
  stats["frames"] = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    stats["frames"].push_back({{"index", i},
                               {"timestamp", 10.0 + 0.1 * i},
                               {"state", "ok"},
                               {"timings_ms", {{"tracking", 1.0 + i}}}});
  }
  stats["summary"]["tracker"] = {{"loops_closed", 1}};
  write_file_atomically(dir / "stats.json", stats.dump());
  Trajectory trajectory;
  for (int i = 0; i < 3; ++i) {
    trajectory.push_back(
        {10.0 + 0.1 * i, SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.1 * i, 0, 0))});
  }
  write_tum_trajectory(dir / "trajectory.txt", trajectory);
  MapView map;
  map.landmarks = {Eigen::Vector3f(1, 2, 3), Eigen::Vector3f(4, 5, 6)};
  map.keyframes = {{0, 10.0, SE3()}, {1, 10.2, trajectory[2].pose}};
  map.covisibility = {{0, 1, 30}};
  write_map_files(dir, map);
}

TEST(RecordedRun, ServesTheRunsFramesMapAndPoses) {
  const test::TempDir dir;
  write_run(dir.path());
  const RecordedRun run(dir.path());
  EXPECT_EQ(run.info()["mode"], "recorded");
  EXPECT_EQ(run.info()["frames"], 3);
  EXPECT_EQ(run.frames().size(), 3U);
  const auto frame = run.frame(2);
  ASSERT_TRUE(frame);
  EXPECT_EQ((*frame)["index"], 2);
  ASSERT_TRUE((*frame)["pose"].is_array());
  EXPECT_NEAR((*frame)["pose"][0].get<double>(), 0.2, 1e-9);
  EXPECT_FALSE(run.frame(3));  // past the end
  const auto map = run.map();
  EXPECT_EQ(map["landmarks"].size(), 2U);
  EXPECT_EQ(map["keyframes"].size(), 2U);
  EXPECT_EQ(map["covisibility"].size(), 1U);
  EXPECT_EQ(map["trajectory"].size(), 9U);
  EXPECT_EQ(map["counters"]["loops_closed"], 1);
  EXPECT_TRUE(run.ground_truth().empty());  // no groundtruth.txt
  EXPECT_FALSE(run.frame_jpeg(0));
}

TEST(RecordedRun, NamesTheMissingOrBrokenFile) {
  const test::TempDir dir;
  write_run(dir.path());
  std::filesystem::remove(dir / "map.json");
  try {
    const RecordedRun run(dir.path());
    FAIL() << "a run without map.json was read";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("map.json"), std::string::npos);
  }
  write_file_atomically(dir / "map.json", R"({"landmarks": [[1, 2]], "keyframes": [],
                                              "covisibility": []})");
  EXPECT_THROW(RecordedRun{dir.path()}, Error);
  write_run(dir.path());
  write_file_atomically(dir / "stats.json", R"({"frames": 3})");
  EXPECT_THROW(RecordedRun{dir.path()}, Error);
}

}  // namespace
}  // namespace stillslam
