// Trajectory consistency: reprojection of lifted matches under known motions, the body-to-colour
// offset of a depth-camera ground truth, and on a synthetic sequence read from disk, its exact
// ground truth lands on the matches while the same path with 25 % longer translations does not.
#include "stillslam/eval/trajectory_consistency.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stillslam/eval/frame_pair_matches.hpp"
#include "stillslam/geometry/so3.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/synth/dataset_writer.hpp"
#include "stillslam/system/tracker_factory.hpp"
#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

const PinholeCamera kCamera(500.0, 500.0, 320.0, 240.0, 640, 480);

// Matches of points seen from the first camera, measured exactly where the second sees them.
FramePairMatches exact_pair(const SE3& second_from_first, double t1, double t2) {
  FramePairMatches pair{t1, t2, {}};
  for (double x = -1.0; x <= 1.0; x += 0.5) {
    for (double y = -0.6; y <= 0.6; y += 0.3) {
      const Eigen::Vector3d point(x, y, 2.5 + 0.3 * x);
      pair.matches.push_back({point, kCamera.project(second_from_first * point)});
    }
  }
  return pair;
}

TEST(ReprojectionErrors, ZeroUnderTheTrueMotionAndThePixelShiftOfAWrongOne) {
  const SE3 motion(so3_exp(Eigen::Vector3d(0.0, 0.05, 0.0)), Eigen::Vector3d(0.1, 0.0, 0.02));
  const FramePairMatches pair = exact_pair(motion, 0.0, 1.0);
  for (const double e : reprojection_errors(pair.matches, motion, kCamera)) {
    EXPECT_NEAR(e, 0.0, 1e-9);
  }
  // A point straight ahead at 2 m, the camera 1 cm further right than the match says: the
  // point moves by f * 0.01 / 2 = 2.5 px.
  const std::vector<LiftedMatch> ahead{{Eigen::Vector3d(0.0, 0.0, 2.0), Eigen::Vector2d(320, 240)}};
  const SE3 shifted(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.01, 0.0, 0.0));
  const auto errors = reprojection_errors(ahead, shifted, kCamera);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_NEAR(errors[0], 2.5, 1e-9);
  // Behind the second camera: no error at all rather than a meaningless one.
  const SE3 past(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.0, 0.0, -3.0));
  EXPECT_TRUE(reprojection_errors(ahead, past, kCamera).empty());
}

TEST(TrajectoryConsistency, ADepthCameraTrajectoryIsMovedToTheColourCamera) {
  // The colour camera's path, and a depth camera mounted 20 cm beside it.
  const SE3 world_from_c1(so3_exp(Eigen::Vector3d(0.02, -0.1, 0.0)), Eigen::Vector3d(0, 0, 0));
  const SE3 world_from_c2(so3_exp(Eigen::Vector3d(0.0, 0.15, 0.03)),
                          Eigen::Vector3d(0.3, -0.05, 0.1));
  const SE3 colour_from_depth(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.2, 0.05, 0.0));
  const SE3 depth_from_colour = colour_from_depth.inverse();
  const std::vector<FramePairMatches> pairs{
      exact_pair(world_from_c2.inverse() * world_from_c1, 1.0, 2.0)};
  const Trajectory depth_path{{1.0, world_from_c1 * colour_from_depth},
                              {2.0, world_from_c2 * colour_from_depth}};

  ConsistencyOptions as_depth;
  as_depth.body_from_colour = depth_from_colour;
  const ConsistencyResult right = trajectory_consistency(pairs, depth_path, kCamera, as_depth);
  ASSERT_EQ(right.pairs.size(), 1U);
  EXPECT_EQ(right.matches, pairs[0].matches.size());
  EXPECT_NEAR(right.median_px, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(right.within_2px, 1.0);

  // Read as if it were the colour camera's path, the lever arm turned by the 14 degree rotation
  // between the frames moves the camera by |(R - I) t| ~ 5 cm, several pixels at 2.5 m.
  const ConsistencyResult wrong = trajectory_consistency(pairs, depth_path, kCamera);
  EXPECT_GT(wrong.median_px, 2.0);
}

TEST(TrajectoryConsistency, PosesAreLookedUpByTimestampAndAnUncoveredTrajectoryIsAnError) {
  const SE3 motion(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.05, 0.0, 0.0));
  const std::vector<FramePairMatches> pairs{exact_pair(motion.inverse(), 1.0, 2.0),
                                            exact_pair(motion.inverse(), 5.0, 6.0)};
  // Stamps 5 ms off still count; the second pair has no poses.
  const Trajectory path{{0.995, SE3()}, {2.004, motion}};
  const ConsistencyResult result = trajectory_consistency(pairs, path, kCamera);
  ASSERT_EQ(result.pairs.size(), 1U);
  EXPECT_DOUBLE_EQ(result.pairs[0].first_timestamp, 1.0);
  EXPECT_NEAR(result.median_px, 0.0, 1e-6);

  const Trajectory elsewhere{{10.0, SE3()}, {11.0, motion}};
  EXPECT_THROW((void)trajectory_consistency(pairs, elsewhere, kCamera), Error);
}

TEST(FramePairConsistency, TheExactGroundTruthLandsOnTheMatchesAndALongerPathDoesNot) {
  const test::TempDir temp;
  synth::SynthSettings synth;
  synth.scenario = synth::SynthScenario::static_scene;
  synth.frames = 24;
  synth.seed = 4;
  synth = synth.with_image_size(320, 240);
  synth::write_synthetic_dataset(synth, temp / "seq");

  const Settings settings = load_settings(temp / "seq" / "orbslam_settings.yaml").settings;
  const RgbdDataset dataset = RgbdDataset::open_tum(temp / "seq");
  const RgbdImageExpectations expect{settings.camera.camera.width(),
                                     settings.camera.camera.height(),
                                     settings.depth.depth_map_factor, true};
  const auto rig = make_camera_rig(settings, SensorKind::rgbd);
  const auto pairs = match_frame_pairs(dataset, expect, rig, settings.orb, {.gap = 10, .step = 4});
  ASSERT_EQ(pairs.size(), 4U);  // first frames 0, 4, 8, 12
  for (const auto& pair : pairs) {
    EXPECT_GE(pair.matches.size(), 30U);
  }

  const Trajectory& truth = *dataset.ground_truth();
  const ConsistencyResult exact = trajectory_consistency(pairs, truth, rig->camera);
  EXPECT_EQ(exact.pairs.size(), 4U);
  EXPECT_LT(exact.median_px, 1.0);  // keypoint noise at 320 x 240
  EXPECT_GT(exact.within_2px, 0.9);

  // The same path with translations 25 % longer (rotations unchanged).
  Trajectory longer = truth;
  for (auto& pose : longer) {
    const Eigen::Vector3d from_start = pose.pose.translation() - truth.front().pose.translation();
    pose.pose = SE3(pose.pose.rotation(), truth.front().pose.translation() + 1.25 * from_start);
  }
  const ConsistencyResult scaled = trajectory_consistency(pairs, longer, rig->camera);
  EXPECT_GT(scaled.median_px, 2.0 * exact.median_px);
  EXPECT_LT(scaled.within_2px, exact.within_2px);

  EXPECT_THROW((void)match_frame_pairs(dataset, expect, rig, settings.orb, {.gap = 24, .step = 1}),
               Error);
  EXPECT_THROW((void)match_frame_pairs(dataset, expect, rig, settings.orb, {.gap = 0, .step = 1}),
               Error);
}

}  // namespace
}  // namespace stillslam
