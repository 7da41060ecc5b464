// Keeping the map through the CLI: a run saves its map, a second run loads it and tracks the
// rest of the sequence in localization mode (relocalised at once, no keyframe added, the
// trajectory in the first run's frame); the saved file decodes and re-encodes to the same bytes;
// a map of another camera and a truncated map are refused naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "stillslam/eval/ate.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/persistence/map_file.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/system.hpp"
#include "stillslam/system/tracker_factory.hpp"
#include "stillslam/util/byte_io.hpp"
#include "support/cli_run.hpp"
#include "support/temp_dir.hpp"

namespace stillslam::test {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 120;
constexpr int kFirstSessionFrames = 60;

class MapPersistence : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    const auto synth = synth_static_room(room(), kFrames, 3);
    ASSERT_EQ(synth.exit_code, 0) << synth.output;
    const auto mapped = run_without_detector(room(), path("first"),
                                             "--max-frames " + std::to_string(kFirstSessionFrames) +
                                                 " --save-map " + quoted(map_file().string()));
    ASSERT_EQ(mapped.exit_code, 0) << mapped.output;
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static fs::path path(const std::string& name) { return *dir_ / name; }
  static fs::path room() { return path("room"); }
  static fs::path map_file() { return path("first.map"); }

  static inline std::unique_ptr<TempDir> dir_;
};

TEST_F(MapPersistence, LocalizationTracksTheRestInTheFirstRunsFrame) {
  const auto out = path("second");
  const auto result =
      run_without_detector(room(), out,
                           "--first-frame " + std::to_string(kFirstSessionFrames) +
                               " --localize --load-map " + quoted(map_file().string()));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto stats = read_json(out / "stats.json");
  const auto& frames = stats["frames"];
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames - kFirstSessionFrames));
  EXPECT_EQ(frames.front()["index"], kFirstSessionFrames);
  int first_tracked = -1;
  int keyframes_added = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (first_tracked < 0 && frames[i]["state"] == "ok") {
      first_tracked = static_cast<int>(i);
    }
    keyframes_added += frames[i]["keyframe"].get<bool>() ? 1 : 0;
  }
  EXPECT_GE(first_tracked, 0);
  EXPECT_LT(first_tracked, 10) << "relocalised only after " << first_tracked << " frames";
  EXPECT_EQ(keyframes_added, 0);
  const auto& counters = stats["summary"]["tracker"];
  EXPECT_EQ(counters["keyframes"], counters["keyframes_loaded"]);

  // The second run's poses in the first run's frame: the first run's alignment fits them.
  const Trajectory ground_truth = read_tum_trajectory(room() / "groundtruth.txt");
  const AteResult first =
      compute_ate(ground_truth, read_tum_trajectory(path("first") / "trajectory.txt"));
  AteOptions given;
  given.given_alignment = first.alignment;
  const AteResult second =
      compute_ate(ground_truth, read_tum_trajectory(out / "trajectory.txt"), given);
  std::cout << "first run ATE " << first.statistics.rmse << " m; second run with the first's "
            << "alignment " << second.statistics.rmse << " m over " << second.statistics.pairs
            << " frames, relocalised at frame " << first_tracked << "\n";
  EXPECT_GT(second.statistics.pairs, static_cast<std::size_t>(kFrames - kFirstSessionFrames - 10));
  EXPECT_LT(second.statistics.rmse, 0.02);
}

TEST_F(MapPersistence, SavedMapDecodesAndEncodesToTheSameBytes) {
  const Settings settings = load_settings(room() / "orbslam_settings.yaml").settings;
  const auto rig = make_camera_rig(settings, SensorKind::rgbd);
  const Vocabulary vocabulary = Vocabulary::load(System::shipped_vocabulary());
  const MapIdentity identity = map_identity(*rig, vocabulary);
  const std::string bytes = read_file_bytes(map_file(), "map file");
  DecodedMap decoded = load_map_file(map_file(), identity, rig, vocabulary);
  const std::uint64_t next_frame_id = decoded.next_frame_id;
  EXPECT_EQ(next_frame_id, static_cast<std::uint64_t>(kFirstSessionFrames));
  Map map;
  map.adopt(std::move(decoded.contents));
  EXPECT_GT(map.keyframe_count(), 2u);
  EXPECT_GT(map.point_count(), 500u);
  EXPECT_EQ(encode_map(map, identity, next_frame_id), bytes);
}

TEST_F(MapPersistence, AnotherCameraAndATruncatedFileAreRefused) {
  const auto camera = run_without_detector(
      room(), path("other_camera"),
      "--max-frames 5 --set Camera.fx=500 --load-map " + quoted(map_file().string()));
  EXPECT_NE(camera.exit_code, 0);
  EXPECT_NE(camera.output.find(map_file().string() + ": the map was built with another camera"),
            std::string::npos)
      << camera.output;

  const auto truncated = path("truncated.map");
  const std::string bytes = read_file_bytes(map_file(), "map file");
  write_text(truncated, bytes.substr(0, bytes.size() / 2));
  const auto cut = run_without_detector(room(), path("truncated"),
                                        "--max-frames 5 --load-map " + quoted(truncated.string()));
  EXPECT_NE(cut.exit_code, 0);
  EXPECT_NE(cut.output.find(truncated.string() + ": truncated map file"), std::string::npos)
      << cut.output;

  const auto no_map = run_without_detector(room(), path("no_map"), "--max-frames 5 --localize");
  EXPECT_NE(no_map.exit_code, 0);
  EXPECT_NE(no_map.output.find("--load-map"), std::string::npos) << no_map.output;
}

}  // namespace
}  // namespace stillslam::test
