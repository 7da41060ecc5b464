// `run --dense-map` on a short synthetic room: the dense map's files are written beside the
// run's, the trajectory is the one the same run writes without it, and a sensor without depth
// is refused before any frame is tracked.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "stillslam/dense/occupancy_map.hpp"
#include "stillslam/dense/point_cloud_ply.hpp"
#include "support/cli_run.hpp"
#include "support/process.hpp"
#include "support/temp_dir.hpp"

namespace stillslam::test {
namespace {

TEST(DenseMapRun, WritesTheMapBesideAnUnchangedTrajectory) {
  const TempDir dir;
  const auto room = dir / "room";
  const auto synth = synth_static_room(room, 40, 5);
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  const auto plain = run_without_detector(room, dir / "plain");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const auto dense = run_without_detector(room, dir / "dense", "--dense-map");
  ASSERT_EQ(dense.exit_code, 0) << dense.output;

  EXPECT_EQ(read_text(dir / "dense" / "trajectory.txt"),
            read_text(dir / "plain" / "trajectory.txt"));
  EXPECT_FALSE(std::filesystem::exists(dir / "plain" / "dense_map.ply"));
  const auto report = read_json(dir / "dense" / "dense_map.json");
  const auto keyframes = read_json(dir / "dense" / "stats.json")["summary"]["tracker"]["keyframes"];
  EXPECT_EQ(report["keyframes"].get<double>(), keyframes.get<double>());
  EXPECT_EQ(report["masked_keyframes"].get<int>(), 0);  // strategy none masks nothing
  const SurfaceCloud cloud = read_ply(dir / "dense" / "dense_map.ply");
  EXPECT_EQ(cloud.size(), report["surface_points"].get<std::size_t>());
  EXPECT_GT(cloud.size(), 10000U);
  const OccupancyMap occupancy = OccupancyMap::read(dir / "dense" / "dense_map.bt");
  EXPECT_EQ(occupancy.occupied_leaves(), report["occupied_leaves"].get<std::size_t>());
  EXPECT_EQ(read_json(dir / "dense" / "stats.json")["settings"]["Dense.enabled"], "1");
}

TEST(DenseMapRun, AStereoSequenceIsRefusedNamingTheProblem) {
  const TempDir dir;
  const auto pair = dir / "pair";
  const auto synth = render_synthetic("--layout euroc --scenario static --frames 5", pair);
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  const auto run = run_without_detector(pair, dir / "out", "--dense-map");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("needs depth images"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace stillslam::test
