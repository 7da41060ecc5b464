// Multi-session mapping through the CLI (issue 13 item 3): the camera circles a synthetic room
// one and a half times. Session 1 maps the first half revolution and saves the map; session 2
// starts a quarter revolution past it, looking at walls session 1 never saw, so it cannot
// relocalise and starts a map of its own; when it comes round to the start it sees session 1's
// walls again, place recognition links the maps and they merge. The merged map is one
// connected map holding both sessions' keyframes, both trajectories are in session 1's frame
// (one alignment fits both), the merge's transform matches ground truth, and the merged map
// file decodes and re-encodes to the same bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <filesystem>
#include <iostream>
#include <set>

#include "stillslam/eval/ate.hpp"
#include "stillslam/geometry/so3.hpp"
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

constexpr int kSessionFrames = 360;  // 1.5 revolutions
constexpr int kFirstOfTwoSessionsFrames = 120;
constexpr int kSecondSessionStart = 180;

class MultiSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    const auto made =
        render_synthetic("--scenario loop --frames " + std::to_string(kSessionFrames) +
                             " --loop-revisit 0.5 --seed 3",
                         room());
    ASSERT_EQ(made.exit_code, 0) << made.output;
    const auto first =
        run_without_detector(room(), path("first"),
                             "--max-frames " + std::to_string(kFirstOfTwoSessionsFrames) +
                                 " --save-map " + quoted(first_map().string()));
    ASSERT_EQ(first.exit_code, 0) << first.output;
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static fs::path path(const std::string& name) { return *dir_ / name; }
  static fs::path room() { return path("room"); }
  static fs::path first_map() { return path("first.map"); }

  // Session 2 from kSecondSessionStart with the first map loaded (not localization mode).
  static CommandResult second_session(const std::string& name, const std::string& extra = "") {
    return run_without_detector(room(), path(name),
                                "--first-frame " + std::to_string(kSecondSessionStart) +
                                    " --load-map " + quoted(first_map().string()) + " " + extra);
  }

  // Session 1's trajectory followed by the named session 2 run's: one alignment must fit both.
  static Trajectory both_sessions(const std::string& second) {
    Trajectory both = read_tum_trajectory(path("first") / "trajectory.txt");
    const Trajectory second_run = read_tum_trajectory(path(second) / "trajectory.txt");
    both.insert(both.end(), second_run.begin(), second_run.end());
    return both;
  }

  static inline std::unique_ptr<TempDir> dir_;
};

struct DecodedFile {
  std::string bytes;
  DecodedMap decoded;
  MapIdentity identity;
};

DecodedFile decode(const fs::path& dataset, const fs::path& file) {
  const Settings settings = load_settings(dataset / "orbslam_settings.yaml").settings;
  const auto rig = make_camera_rig(settings, SensorKind::rgbd);
  static const Vocabulary vocabulary = Vocabulary::load(System::shipped_vocabulary());
  const MapIdentity identity = map_identity(*rig, vocabulary);
  return {read_file_bytes(file, "map file"), load_map_file(file, identity, rig, vocabulary),
          identity};
}

// The keyframes reachable from the map's origin through covisibility, spanning tree and loop
// edges.
std::set<std::uint64_t> connected_to_origin(const Map& map) {
  std::set<std::uint64_t> reached;
  std::deque<const KeyFrame*> open{map.origin()};
  reached.insert(map.origin()->id());
  const auto visit = [&](const KeyFrame* other) {
    if (other != nullptr && !other->is_bad() && reached.insert(other->id()).second) {
      open.push_back(other);
    }
  };
  while (!open.empty()) {
    const KeyFrame* keyframe = open.front();
    open.pop_front();
    for (const auto& [other, weight] : keyframe->connections()) {
      visit(other);
    }
    visit(keyframe->parent());
    for (const KeyFrame* child : keyframe->children()) {
      visit(child);
    }
    for (const KeyFrame* other : keyframe->loop_edges()) {
      visit(other);
    }
  }
  return reached;
}

const SE3& ground_truth_at(const Trajectory& ground_truth, double timestamp) {
  for (const StampedPose& pose : ground_truth) {
    if (std::abs(pose.timestamp - timestamp) < 1e-4) {
      return pose.pose;
    }
  }
  throw std::runtime_error("no ground truth at " + std::to_string(timestamp));
}

TEST_F(MultiSession, ASessionThatCannotRelocaliseStartsAMapThatMergesIntoTheLoadedOne) {
  const fs::path merged_map = path("merged.map");
  const auto second = second_session("second", "--save-map " + quoted(merged_map.string()));
  ASSERT_EQ(second.exit_code, 0) << second.output;
  const auto stats = read_json(path("second") / "stats.json");
  const auto& counters = stats["summary"]["tracker"];
  EXPECT_EQ(counters["maps"].get<double>(), 1.0);
  EXPECT_GE(counters["maps_merged"].get<double>(), 1.0);
  ASSERT_TRUE(counters.contains("first_merge_timestamp")) << counters.dump();

  // Session 2 started a map of its own: after Map.sessionRelocFrames frames lost, it tracked,
  // well before it came round to session 1's walls (the merge).
  const auto& frames = stats["frames"];
  int first_tracked = -1;
  for (std::size_t i = 0; i < frames.size() && first_tracked < 0; ++i) {
    if (frames[i]["state"] == "ok") {
      first_tracked = static_cast<int>(i);
    }
  }
  EXPECT_EQ(first_tracked, 10) << "the default Map.sessionRelocFrames is 10";
  const double merged_at = counters["first_merge_timestamp"].get<double>();
  const double origin_at = counters["first_merge_origin_timestamp"].get<double>();
  int frames_before_merge = 0;
  for (const auto& frame : frames) {
    frames_before_merge += frame["timestamp"].get<double>() < merged_at ? 1 : 0;
  }

  // The merge's T_kept_absorbed against ground truth: session 1's world is its first
  // keyframe's camera, session 2's map's world the camera of that map's first keyframe.
  const Trajectory ground_truth = read_tum_trajectory(room() / "groundtruth.txt");
  const Trajectory first_run = read_tum_trajectory(path("first") / "trajectory.txt");
  const SE3 truth = ground_truth_at(ground_truth, first_run.front().timestamp).inverse() *
                    ground_truth_at(ground_truth, origin_at);
  const Eigen::Vector3d translation(counters["first_merge_translation_x"].get<double>(),
                                    counters["first_merge_translation_y"].get<double>(),
                                    counters["first_merge_translation_z"].get<double>());
  const Eigen::Vector3d rotation(counters["first_merge_rotation_x"].get<double>(),
                                 counters["first_merge_rotation_y"].get<double>(),
                                 counters["first_merge_rotation_z"].get<double>());
  const SE3 estimated(so3_exp(rotation), translation);
  const SE3 error = truth.inverse() * estimated;
  const double translation_error = error.translation().norm();
  const double rotation_error_deg = so3_log(error.rotation()).norm() * 180.0 / M_PI;

  // One alignment for both sessions: fitted on their concatenation, and session 1's own.
  const Trajectory second_run = read_tum_trajectory(path("second") / "trajectory.txt");
  const AteResult joint = compute_ate(ground_truth, both_sessions("second"));
  const AteResult first_alone = compute_ate(ground_truth, first_run);
  AteOptions given;
  given.given_alignment = first_alone.alignment;
  const AteResult second_in_first = compute_ate(ground_truth, second_run, given);
  std::cout << "[ multi-session ] session 2 tracked from its frame " << first_tracked << ", "
            << frames_before_merge << " frames before the merge; merge transform error "
            << translation_error << " m, " << rotation_error_deg << " deg; ATE both sessions, one "
            << "alignment " << joint.statistics.rmse << " m over " << joint.statistics.pairs
            << " frames; session 2 with session 1's alignment " << second_in_first.statistics.rmse
            << " m\n";
  EXPECT_GT(frames_before_merge, 30) << "the merge came before session 2 saw session 1's walls";
  EXPECT_LT(translation_error, 0.05);
  EXPECT_LT(rotation_error_deg, 2.0);
  EXPECT_GT(joint.statistics.pairs,
            static_cast<std::size_t>(kFirstOfTwoSessionsFrames + kSessionFrames -
                                     kSecondSessionStart - 20));
  EXPECT_LT(joint.statistics.rmse, 0.03);
  EXPECT_LT(second_in_first.statistics.rmse, 0.03);

  // One map: every keyframe of both sessions is connected to session 1's origin, and some
  // covisibility edge joins a session-1 keyframe to a session-2 one.
  DecodedFile file = decode(room(), merged_map);
  const std::uint64_t first_session_keyframes =
      decode(room(), first_map()).decoded.contents.next_keyframe_id;
  const std::uint64_t next_frame_id = file.decoded.next_frame_id;
  Map map;
  map.adopt(std::move(file.decoded.contents));
  const std::set<std::uint64_t> reached = connected_to_origin(map);
  EXPECT_EQ(reached.size(), map.keyframe_count());
  int session_two = 0;
  int edges_across = 0;
  for (const KeyFrame* keyframe : map.keyframes()) {
    if (keyframe->id() < first_session_keyframes) {
      continue;
    }
    ++session_two;
    for (const auto& [other, weight] : keyframe->connections()) {
      edges_across += other->id() < first_session_keyframes ? 1 : 0;
    }
  }
  std::cout << "[ multi-session ] merged map: " << map.keyframe_count() << " keyframes ("
            << session_two << " of session 2), " << edges_across
            << " covisibility edges across the sessions\n";
  EXPECT_GT(session_two, 3);
  EXPECT_GT(edges_across, 0);
  // The merged map round-trips through its file.
  EXPECT_EQ(encode_map(map, file.identity, next_frame_id), file.bytes);
}

// The same second session in real time: mapping and loop closing on their own threads, so the
// merge moves the map while tracking goes on (the tracker takes its last frame's pose from its
// reference keyframe, which the merge moved). Both trajectories still share one frame.
TEST_F(MultiSession, ARealTimeSessionMergesWhileTrackingGoesOn) {
  const auto second = run_command(
      cli() + " run --set Dynamics.strategy=none --dataset " + quoted(room().string()) + " --out " +
      quoted(path("realtime").string()) + " --first-frame " + std::to_string(kSecondSessionStart) +
      " --load-map " + quoted(first_map().string()));
  ASSERT_EQ(second.exit_code, 0) << second.output;
  const auto stats = read_json(path("realtime") / "stats.json");
  const auto& counters = stats["summary"]["tracker"];
  EXPECT_EQ(counters["maps"].get<double>(), 1.0);
  EXPECT_GE(counters["maps_merged"].get<double>(), 1.0);
  const AteResult joint =
      compute_ate(read_tum_trajectory(room() / "groundtruth.txt"), both_sessions("realtime"));
  // Measured here (six runs each): 0.0130-0.0133 m; before the tracker kept each frame's pose
  // relative to its reference as it was when tracked, 2 of 6 runs put the frame after the merge
  // 0.5 m off (0.034 m). The deterministic session: 0.0134 m.
  std::cout << "[ multi-session ] real time: ATE both sessions, one alignment "
            << joint.statistics.rmse << " m over " << joint.statistics.pairs << " frames\n";
  EXPECT_GT(joint.statistics.pairs,
            static_cast<std::size_t>(kFirstOfTwoSessionsFrames + kSessionFrames -
                                     kSecondSessionStart - 20));
  EXPECT_LT(joint.statistics.rmse, 0.03);
  // No frame left in the absorbed map's old frame (measured: at most 0.026 m; such a frame was
  // 0.5 m off).
  EXPECT_LT(joint.statistics.max, 0.1);
}

// Without loop closing nothing links the maps: session 2 keeps its own map, in its own frame.
TEST_F(MultiSession, WithoutPlaceRecognitionTheMapsStaySeparate) {
  const auto second = second_session("separate", "--set Loop.enabled=0");
  ASSERT_EQ(second.exit_code, 0) << second.output;
  const auto stats = read_json(path("separate") / "stats.json");
  const auto& counters = stats["summary"]["tracker"];
  EXPECT_EQ(counters["maps"].get<double>(), 2.0);
  EXPECT_EQ(counters["maps_merged"].get<double>(), 0.0);
  const double joint =
      compute_ate(read_tum_trajectory(room() / "groundtruth.txt"), both_sessions("separate"))
          .statistics.rmse;
  std::cout << "[ multi-session ] unmerged: ATE both sessions, one alignment " << joint << " m\n";
  EXPECT_GT(joint, 0.1) << "two frames cannot share one alignment";
}

}  // namespace
}  // namespace stillslam::test
