// Line matching between consecutive real frames of TUM fr1/desk, checked against the ground
// truth: each segment of frame A is lifted to 3-D with A's depth (line_from_depth), moved into
// frame B with the ground-truth relative motion, projected with eq 7, and its match in B is
// correct when both of the matched segment's endpoints lie within kCorrectPx of that line and
// the two segments overlap along it. Matches whose A segment has no usable depth are not
// judged (they are counted and printed).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "stillslam/features/line_extractor.hpp"
#include "stillslam/features/line_matcher.hpp"
#include "stillslam/geometry/plucker_line.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/odometry/image_undistorter.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/solve/line_triangulation.hpp"
#include "support/shared_data.hpp"

namespace stillslam {
namespace {

// Both endpoints this close to the projected line count as the same edge. The error budget:
// depth noise on the 3-D line (a few mm at 1-2 m, ~1 px), the ground truth's own error
// (mocap, ~1 mm / 0.1 deg: ~1 px) and the colour-depth time offset of fr1 (up to 15 ms of a
// hand-held motion: 1-3 px). A wrong match that survives the matcher's gates (within 10 deg,
// within 40 px) is typically a neighbouring parallel edge, 5-40 px away.
constexpr double kCorrectPx = 5.0;
// Measured here (OpenCV 4.6, Debian 12, features/lbd_descriptor): 90.5 % with LSD (648 of 716
// judged), 92.3 % with FLD (394 of 427); with OpenCV's LBD it was 90.7 % (685 of 755) and
// 92.5 % (417 of 451). The run is deterministic. The bound leaves about 6 points for other
// OpenCV builds, whose LSD/FLD arithmetic can change which segments exist and so which pairs
// are judged. Of the misses only 8 (LSD) and 2 (FLD) lie beyond 10 px; the rest sit between 5
// and 10 px, at the edge of the error budget above rather than on another edge.
constexpr double kMinCorrectFraction = 0.85;

// Ground-truth pose at `time`, linear in translation and slerp in rotation between samples.
SE3 pose_at(const Trajectory& trajectory, double time) {
  const auto after =
      std::lower_bound(trajectory.begin(), trajectory.end(), time,
                       [](const StampedPose& pose, double t) { return pose.timestamp < t; });
  if (after == trajectory.begin()) {
    return after->pose;
  }
  if (after == trajectory.end()) {
    return trajectory.back().pose;
  }
  const StampedPose& before = *(after - 1);
  const double weight = (time - before.timestamp) / (after->timestamp - before.timestamp);
  return SE3(before.pose.rotation().slerp(weight, after->pose.rotation()),
             (1.0 - weight) * before.pose.translation() + weight * after->pose.translation());
}

struct UndistortedFrame {
  cv::Mat grey;
  cv::Mat depth;
  SE3 T_world_colour;
  SE3 T_world_depth;
};

struct MatchTally {
  int matches = 0;
  int judged = 0;
  int correct = 0;
  std::vector<double> errors;  // max endpoint distance of the judged matches, pixels
};

void tally_pair(const UndistortedFrame& a, const UndistortedFrame& b, const PinholeCamera& camera,
                const LineExtractor& extractor, MatchTally& tally) {
  const LineFeatures features_a = extractor.extract(a.grey);
  const LineFeatures features_b = extractor.extract(b.grey);
  const std::vector<cv::DMatch> matches = match_lines(features_a, features_b);
  tally.matches += static_cast<int>(matches.size());
  // A's depth image was taken at its own time: lift in that camera, move into B's colour camera.
  const SE3 T_b_a = b.T_world_colour.inverse() * a.T_world_depth;
  for (const cv::DMatch& match : matches) {
    const Segment2d& segment_a = features_a.segments[static_cast<std::size_t>(match.queryIdx)];
    const Segment2d& segment_b = features_b.segments[static_cast<std::size_t>(match.trainIdx)];
    const auto lifted = solve::line_from_depth(segment_a, a.depth, camera);
    if (!lifted) {
      continue;
    }
    const LineSegment3d in_b{T_b_a * lifted->segment.start, T_b_a * lifted->segment.end};
    if (in_b.start.z() <= 0.0 || in_b.end.z() <= 0.0) {
      continue;
    }
    ++tally.judged;
    const Eigen::Vector3d image_line = project_line(camera, in_b.line());
    const Eigen::Vector2d distances =
        endpoint_line_distances(image_line, segment_b.start, segment_b.end);
    const double error = distances.cwiseAbs().maxCoeff();
    tally.errors.push_back(error);
    const Segment2d predicted{camera.project(in_b.start), camera.project(in_b.end)};
    if (error <= kCorrectPx && line_overlap(predicted, segment_b) > 0.0) {
      ++tally.correct;
    }
  }
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) {
    return 0.0;
  }
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1) + 0.5)];
}

class LineMatchingRealFrames : public ::testing::TestWithParam<LineDetectorKind> {};

TEST_P(LineMatchingRealFrames, ConsecutiveFr1DeskFramesMatchMostlyCorrectly) {
  STILLSLAM_REQUIRE_SHARED(sequence, "data/tum/rgbd_dataset_freiburg1_desk_9frames");
  const Settings settings = load_settings(sequence / "orbslam_settings.yaml").settings;
  const PinholeCamera& distorted = settings.camera.camera;
  const PinholeCamera camera(distorted.fx(), distorted.fy(), distorted.cx(), distorted.cy(),
                             distorted.width(), distorted.height());
  const ImageUndistorter undistorter(distorted);
  const RgbdDataset dataset = RgbdDataset::open_tum(sequence);
  ASSERT_TRUE(dataset.ground_truth().has_value());
  RgbdImageExpectations expect;
  expect.depth_map_factor = settings.depth.depth_map_factor;

  std::vector<UndistortedFrame> frames;
  for (std::size_t i = 0; i < dataset.size(); ++i) {
    const RgbdFrame frame = dataset.load(i, expect);
    frames.push_back({undistorter.undistort_intensity(frame.grey),
                      undistorter.undistort_depth(frame.depth),
                      pose_at(*dataset.ground_truth(), dataset.record(i).timestamp),
                      pose_at(*dataset.ground_truth(), dataset.record(i).depth_timestamp)});
  }
  ASSERT_GE(frames.size(), 2U);

  LineExtractorSettings extractor_settings;
  extractor_settings.detector = GetParam();
  const LineExtractor extractor(extractor_settings);
  MatchTally tally;
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    tally_pair(frames[i], frames[i + 1], camera, extractor, tally);
  }
  const double fraction =
      tally.judged > 0 ? static_cast<double>(tally.correct) / tally.judged : 0.0;
  std::cout << "[ lines ] " << to_string(GetParam()) << ": " << frames.size() - 1 << " pairs, "
            << tally.matches << " matches, " << tally.judged << " judged (depth), " << tally.correct
            << " correct (" << 100.0 * fraction << " %), endpoint distance p50 "
            << quantile(tally.errors, 0.5) << " px, p90 " << quantile(tally.errors, 0.9)
            << " px, beyond " << 2.0 * kCorrectPx << " px: "
            << std::count_if(tally.errors.begin(), tally.errors.end(),
                             [](double e) { return e > 2.0 * kCorrectPx; })
            << "\n";
  RecordProperty("correct_fraction", std::to_string(fraction));
  // Enough matches to be worth judging: tens per pair.
  EXPECT_GT(tally.matches, 20 * static_cast<int>(frames.size() - 1));
  EXPECT_GT(tally.judged, tally.matches / 2);
  EXPECT_GT(fraction, kMinCorrectFraction);
}

INSTANTIATE_TEST_SUITE_P(Detectors, LineMatchingRealFrames,
                         ::testing::Values(LineDetectorKind::lsd, LineDetectorKind::fld),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace stillslam
