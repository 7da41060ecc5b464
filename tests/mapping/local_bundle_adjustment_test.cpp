// Local bundle adjustment with both landmark kinds on a small map: the disturbed keyframes,
// points and lines come back onto their measurements, a wrong line observation is dropped from
// the keyframe and the line (as a point's would be), and every line's endpoints lie on its
// solved line.
#include "stillslam/mapping/local_bundle_adjustment.hpp"

#include <gtest/gtest.h>

#include "mapping/wall_map.hpp"

namespace stillslam {
namespace {

TEST(LocalBundleAdjustment, PointsAndLinesComeBackAndAWrongLineObservationIsDropped) {
  // Six keyframes: with four, this narrow sweep lets a line fitted to the wrong segment and one
  // right one cost as little under Huber's kernel as the true line (the right ones' errors grow
  // linearly along the sweep and sum to the wrong one's).
  auto wall = test::disturbed_wall_map(/*with_lines=*/true, /*keyframes=*/6);
  ASSERT_GT(wall->lines.size(), 10U);
  // Keyframe 5's view of line 4 is a wrong match: its segment 30 px to the side.
  constexpr std::size_t kWrongLine = 4;
  KeyFrame* observer = wall->keyframes[5];
  Segment2d& wrong = observer->observations().lines.features.segments[kWrongLine];
  const Eigen::Vector2d along = (wrong.end - wrong.start).normalized();
  const Eigen::Vector2d sideways(-along.y(), along.x());
  wrong.start += 30.0 * sideways;
  wrong.end += 30.0 * sideways;
  for (KeyFrame* keyframe : wall->keyframes) {
    keyframe->update_connections();
  }
  ASSERT_GT(test::worst_keyframe_error(*wall), 0.02);

  const LocalBundleAdjustmentReport report =
      adjust_local_window(wall->map, *observer, MappingSettings{}, nullptr);

  EXPECT_EQ(report.keyframes, 6U);
  EXPECT_EQ(report.points, wall->world.size());
  EXPECT_EQ(report.lines, wall->lines.size());
  EXPECT_EQ(report.observations, 6 * (wall->world.size() + wall->lines.size()));
  EXPECT_EQ(report.outliers_removed, 1U);
  EXPECT_EQ(observer->line_landmark(kWrongLine), nullptr);
  EXPECT_FALSE(wall->lines[kWrongLine]->is_observed_by(observer));
  EXPECT_FALSE(wall->lines[kWrongLine]->is_bad()) << "five keyframes still observe it";
  EXPECT_LT(test::worst_keyframe_error(*wall), 1e-3);
  for (std::size_t l = 0; l < wall->lines.size(); ++l) {
    const MapLine& line = *wall->lines[l];
    const LineSegment3d& truth = wall->segments[l];
    EXPECT_LT(line.line().distance_to(truth.start), 2e-3) << "line " << l;
    EXPECT_LT(line.line().distance_to(truth.end), 2e-3) << "line " << l;
    // The endpoints were re-fitted onto the solved line.
    EXPECT_LT(line.line().distance_to(line.segment().start), 1e-9) << "line " << l;
    EXPECT_LT(line.line().distance_to(line.segment().end), 1e-9) << "line " << l;
  }
}

}  // namespace
}  // namespace stillslam
