// The public System (include/stillslam/system.hpp) fed frame by frame from memory: synthetic
// frames are tracked to the ground truth, raw and metric depth give the same result, the
// trajectory files read back, and every kind of bad input is a stillslam::Error that leaves
// the system usable.
#include "stillslam/system.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>

#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/synth/dataset_writer.hpp"
#include "stillslam/synth/synthetic_sequence.hpp"
#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam::test {
namespace {

using ::testing::HasSubstr;

constexpr std::size_t kFrames = 30;

class SystemApi : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    synth::SynthSettings settings;
    settings.scenario = synth::SynthScenario::static_scene;
    settings.frames = static_cast<int>(kFrames);
    settings.seed = 3;
    sequence_ = std::make_unique<synth::SyntheticSequence>(settings);
    std::ofstream(settings_file()) << synth::orbslam_settings_yaml(settings);
  }
  static void TearDownTestSuite() {
    frames_.clear();
    sequence_.reset();
    dir_.reset();
  }

  // Frame i, rendered on first use: a test run on its own (the ThreadSanitizer build runs one
  // test of this suite) renders only the frames it needs, and rendering is most of this suite's
  // time under the sanitizers. A deque, so the references tests hold stay valid while later
  // frames are added.
  static const synth::SynthFrame& frame(std::size_t i) {
    while (frames_.size() <= i) {
      frames_.push_back(sequence_->render(frames_.size()));
    }
    return frames_[i];
  }

  static std::filesystem::path settings_file() { return *dir_ / "orbslam_settings.yaml"; }
  // Deterministic, and no object detector: the room has no people, and the test no models.
  static SystemOptions options() {
    SystemOptions options;
    options.deterministic = true;
    options.overrides = {"Dynamics.strategy=none"};
    return options;
  }
  static cv::Mat metres(const cv::Mat& raw) {
    cv::Mat depth;
    raw.convertTo(depth, CV_32F, 1.0 / sequence_->settings().depth_factor);
    return depth;
  }

  static inline std::unique_ptr<TempDir> dir_;
  static inline std::unique_ptr<synth::SyntheticSequence> sequence_;
  static inline std::deque<synth::SynthFrame> frames_;
};

TEST_F(SystemApi, TracksSyntheticFramesToTheGroundTruth) {
  System slam(settings_file(), options());
  for (std::size_t i = 0; i < kFrames; ++i) {
    const TrackedFrame tracked =
        slam.track_rgbd(frame(i).colour, frame(i).depth, sequence_->timestamp(i));
    ASSERT_EQ(tracked.state, TrackingState::ok) << "frame " << i;
    ASSERT_TRUE(tracked.camera_to_world.has_value()) << "frame " << i;
    // A tracked frame passed the local-map test: at least its 30 inliers.
    ASSERT_TRUE(tracked.inliers.has_value()) << "frame " << i;
    EXPECT_GE(*tracked.inliers, 30) << "frame " << i;
    if (i == 0) {
      EXPECT_TRUE(tracked.keyframe) << "the first frame starts the map";
    }
  }
  slam.shutdown();

  // The map's world is the first camera's frame.
  const Trajectory trajectory = slam.trajectory();
  ASSERT_EQ(trajectory.size(), kFrames);
  const SE3 world_from_gt = sequence_->pose(0).inverse();
  for (std::size_t i = 0; i < kFrames; ++i) {
    EXPECT_DOUBLE_EQ(trajectory[i].timestamp, sequence_->timestamp(i));
    const SE3 error = (world_from_gt * sequence_->pose(i)).inverse() * trajectory[i].pose;
    EXPECT_LT(error.translation().norm(), 0.01) << "frame " << i;
    EXPECT_LT(error.rotation_angle(), 0.5 * std::numbers::pi / 180.0) << "frame " << i;
  }
  const Trajectory keyframes = slam.keyframe_trajectory();
  ASSERT_GE(keyframes.size(), 1U);
  EXPECT_DOUBLE_EQ(keyframes.front().timestamp, sequence_->timestamp(0));
  EXPECT_GE(slam.counters().at("keyframes"), 1.0);

  slam.save_trajectory(*dir_ / "trajectory.txt");
  slam.save_keyframe_trajectory(*dir_ / "keyframes.txt");
  const Trajectory read_back = read_tum_trajectory(*dir_ / "trajectory.txt");
  ASSERT_EQ(read_back.size(), trajectory.size());
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    EXPECT_NEAR(read_back[i].timestamp, trajectory[i].timestamp, 1e-6);
    EXPECT_EQ(read_back[i].pose.translation(), trajectory[i].pose.translation());
  }
  EXPECT_EQ(read_tum_trajectory(*dir_ / "keyframes.txt").size(), keyframes.size());
}

TEST_F(SystemApi, RealTimeModeMapsOnItsThreadAndFinishesAtShutdown) {
  SystemOptions real_time = options();
  real_time.deterministic = false;
  System slam(settings_file(), real_time);
  for (std::size_t i = 0; i < kFrames; ++i) {
    slam.track_rgbd(frame(i).colour, frame(i).depth, sequence_->timestamp(i));
    // As a live caller's progress display would: the counters are read while the mapping
    // thread changes the map (ThreadSanitizer runs this test). Tracking made the first
    // keyframe itself, so it is there whatever the mapping thread has done so far.
    const auto counters = slam.counters();
    EXPECT_GE(counters.at("keyframes_created"), 1.0) << "frame " << i;
    EXPECT_LE(counters.at("keyframes"), counters.at("keyframes_created")) << "frame " << i;
  }
  slam.shutdown();
  const Trajectory trajectory = slam.trajectory();
  ASSERT_EQ(trajectory.size(), kFrames);
  const SE3 world_from_gt = sequence_->pose(0).inverse();
  for (std::size_t i = 0; i < kFrames; ++i) {
    const SE3 error = (world_from_gt * sequence_->pose(i)).inverse() * trajectory[i].pose;
    EXPECT_LT(error.translation().norm(), 0.01) << "frame " << i;
  }
  EXPECT_GE(slam.keyframe_trajectory().size(), 1U);
}

TEST_F(SystemApi, ShutdownAdjustsTheWholeMapOnceUnlessTurnedOff) {
  System adjusted(settings_file(), options());
  SystemOptions without = options();
  without.overrides.push_back("Mapping.finalBundleAdjustment=0");
  System unadjusted(settings_file(), without);
  for (std::size_t i = 0; i < kFrames; ++i) {
    adjusted.track_rgbd(frame(i).colour, frame(i).depth, sequence_->timestamp(i));
    unadjusted.track_rgbd(frame(i).colour, frame(i).depth, sequence_->timestamp(i));
  }
  EXPECT_FALSE(adjusted.counters().contains("final_ba_ms")) << "not before the run ends";
  adjusted.shutdown();
  unadjusted.shutdown();
  const auto counters = adjusted.counters();
  ASSERT_TRUE(counters.contains("final_ba_ms"));
  adjusted.shutdown();
  EXPECT_EQ(adjusted.counters().at("final_ba_ms"), counters.at("final_ba_ms"))
      << "a second shutdown adjusts nothing more";
  EXPECT_GT(counters.at("final_ba_observations"), 0.0);
  EXPECT_LE(counters.at("final_ba_final_cost"), counters.at("final_ba_initial_cost"));
  EXPECT_FALSE(unadjusted.counters().contains("final_ba_ms"));

  // Same tracking, so the same frames; the adjusted one stays on the ground truth.
  const Trajectory a = adjusted.trajectory();
  const Trajectory b = unadjusted.trajectory();
  ASSERT_EQ(a.size(), kFrames);
  ASSERT_EQ(b.size(), kFrames);
  const SE3 world_from_gt = sequence_->pose(0).inverse();
  for (std::size_t i = 0; i < kFrames; ++i) {
    EXPECT_EQ(a[i].timestamp, b[i].timestamp);
    const SE3 error = (world_from_gt * sequence_->pose(i)).inverse() * a[i].pose;
    EXPECT_LT(error.translation().norm(), 0.01) << "frame " << i;
  }
}

TEST_F(SystemApi, MetricDepthTracksLikeRawDepth) {
  constexpr std::size_t kCompared = 12;
  System raw(settings_file(), options());
  System metric(settings_file(), options());
  for (std::size_t i = 0; i < kCompared; ++i) {
    raw.track_rgbd(frame(i).colour, frame(i).depth, sequence_->timestamp(i));
    metric.track_rgbd(frame(i).colour, metres(frame(i).depth), sequence_->timestamp(i));
  }
  const Trajectory a = raw.trajectory();
  const Trajectory b = metric.trajectory();
  ASSERT_EQ(a.size(), kCompared);
  ASSERT_EQ(b.size(), kCompared);
  for (std::size_t i = 0; i < kCompared; ++i) {
    EXPECT_EQ(a[i].pose.matrix(), b[i].pose.matrix()) << "frame " << i;
  }
}

template <typename Call>
void expect_error(Call&& call, const std::string& part) {
  try {
    call();
    ADD_FAILURE() << "no stillslam::Error (expected one saying '" << part << "')";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr(part));
  }
}

TEST_F(SystemApi, BadFramesAreErrorsThatLeaveTheSystemUsable) {
  System slam(settings_file(), options());
  const cv::Mat& colour = frame(0).colour;
  const cv::Mat& depth = frame(0).depth;
  const double t0 = sequence_->timestamp(0);

  expect_error([&] { slam.track_rgbd(cv::Mat(240, 320, CV_8UC3), depth, t0); },
               "colour image is 320x240, expected 640x480");
  expect_error([&] { slam.track_rgbd(colour, cv::Mat(), t0); }, "depth image is 0x0");
  expect_error([&] { slam.track_rgbd(cv::Mat(480, 640, CV_16UC3), depth, t0); },
               "colour image must be 8-bit");
  expect_error([&] { slam.track_rgbd(cv::Mat(480, 640, CV_8UC2), depth, t0); },
               "1, 3 or 4 channels");
  expect_error([&] { slam.track_rgbd(colour, cv::Mat(480, 640, CV_8UC1), t0); },
               "depth image must be CV_16UC1 (raw, / DepthMapFactor) or CV_32FC1");
  expect_error([&] { slam.track_rgbd(colour, cv::Mat(480, 640, CV_32FC3), t0); },
               "got 32-bit float 3-channel");
  expect_error([&] { slam.track_rgbd(colour, depth, std::numeric_limits<double>::quiet_NaN()); },
               "is not finite");

  // None of that reached the tracker: the first good frame initialises the map.
  EXPECT_EQ(slam.track_rgbd(colour, depth, t0).state, TrackingState::ok);
  expect_error([&] { slam.track_rgbd(frame(1).colour, frame(1).depth, t0); },
               "does not follow the previous frame's");
  expect_error([&] { slam.track_rgbd(frame(1).colour, frame(1).depth, t0 - 1.0); },
               "timestamps must increase");
  EXPECT_EQ(slam.track_rgbd(frame(1).colour, frame(1).depth, sequence_->timestamp(1)).state,
            TrackingState::ok);
  EXPECT_EQ(slam.trajectory().size(), 2U);

  slam.shutdown();
  slam.shutdown();  // idempotent
  expect_error([&] { slam.track_rgbd(frame(2).colour, frame(2).depth, sequence_->timestamp(2)); },
               "shut down");
  EXPECT_EQ(slam.trajectory().size(), 2U);
}

TEST_F(SystemApi, MetricDepthWithoutReadingsIsNoReading) {
  // NaN, infinite and negative metres are "no reading", not depth.
  System slam(settings_file(), options());
  cv::Mat depth = metres(frame(0).depth);
  depth.rowRange(0, 240).setTo(std::numeric_limits<float>::quiet_NaN());
  depth.rowRange(240, 300).setTo(std::numeric_limits<float>::infinity());
  depth.rowRange(300, 480).setTo(-1.0F);
  const TrackedFrame tracked = slam.track_rgbd(frame(0).colour, depth, sequence_->timestamp(0));
  EXPECT_EQ(tracked.state, TrackingState::not_initialised) << "no depth, no map";
}

TEST_F(SystemApi, BadSetupIsAnErrorNamingWhatIsWrong) {
  expect_error([&] { System slam(*dir_ / "missing.yaml", options()); }, "missing.yaml");

  const auto no_depth_factor = *dir_ / "no_depth_factor.yaml";
  {
    std::ifstream in(settings_file());
    std::ofstream out(no_depth_factor);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("DepthMapFactor", 0) != 0) {
        out << line << '\n';
      }
    }
  }
  expect_error([&] { System slam(no_depth_factor, options()); }, "DepthMapFactor");

  SystemOptions bad_override = options();
  bad_override.overrides.push_back("Loop.nonsense=1");
  expect_error([&] { System slam(settings_file(), bad_override); }, "Loop.nonsense");

  SystemOptions bad_vocabulary = options();
  bad_vocabulary.vocabulary = *dir_ / "missing.voc";
  expect_error([&] { System slam(settings_file(), bad_vocabulary); }, "missing.voc");
}

}  // namespace
}  // namespace stillslam::test
