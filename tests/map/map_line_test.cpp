// Line landmarks as the map's second landmark kind: observations, covisibility counting both
// kinds, the life cycle when keyframes go, and culling by the points' rules.
#include <gtest/gtest.h>

#include "map/test_frames.hpp"
#include "stillslam/map/map.hpp"
#include "stillslam/mapping/landmark_culling.hpp"

namespace stillslam {
namespace {

using test::make_frame;

const LineSegment3d kSegment{{0.0, 0.0, 2.0}, {1.0, 0.0, 2.0}};

void observe(MapLine* line, KeyFrame* keyframe, std::size_t index) {
  line->add_observation(keyframe, index);
  keyframe->set_line_landmark(index, line);
}

TEST(MapLine, PluckerLineFollowsTheEndpoints) {
  MapLine line(0, kSegment, nullptr, 0);
  EXPECT_NEAR(line.line().distance_to(kSegment.start), 0.0, 1e-12);
  EXPECT_NEAR(line.line().distance_to(kSegment.end), 0.0, 1e-12);
  const LineSegment3d moved{{0.0, 1.0, 2.0}, {0.0, 1.0, 3.0}};
  line.set_segment(moved);
  EXPECT_NEAR(line.line().distance_to(moved.end), 0.0, 1e-12);
  EXPECT_NEAR(line.line().distance_to(kSegment.end), std::sqrt(2.0), 1e-12);
}

TEST(MapLine, FramesAndKeyframesCarryOneLandmarkSlotPerSegment) {
  Map map;
  Frame frame = make_frame(0, 5, 3);
  EXPECT_EQ(frame.line_landmarks.size(), 3u);
  EXPECT_EQ(frame.line_outliers.size(), 3u);
  EXPECT_EQ(frame.matched_lines(), 0u);
  KeyFrame* keyframe = map.create_keyframe(frame);
  EXPECT_EQ(keyframe->line_landmarks().size(), 3u);
  MapLine* line = map.create_line(kSegment, keyframe, 0);
  observe(line, keyframe, 1);
  EXPECT_EQ(map.line_count(), 1u);
  EXPECT_EQ(line->observation_count(), 2);  // counted as a depth keypoint
  EXPECT_EQ(line->index_in(keyframe), std::optional<std::size_t>(1));
}

TEST(MapLine, DistinctiveDescriptorIsTheMedianOfTheObservations) {
  Map map;
  // Three keyframes see the line with segments whose descriptors are 0xFF, 0x01 and 0x03 in
  // byte 0: Hamming distances 7 (FF-01), 6 (FF-03), 1 (01-03). The median distances are 6, 1
  // and 1: the outlier loses, and of the tie the first observer's (by keyframe id) is kept.
  KeyFrame* a = map.create_keyframe(make_frame(0, 1, 4));
  KeyFrame* b = map.create_keyframe(make_frame(1, 1, 4));
  KeyFrame* c = map.create_keyframe(make_frame(2, 1, 4));
  a->observations().lines.features.descriptors.at<std::uint8_t>(0, 0) = 0xFF;
  MapLine* line = map.create_line(kSegment, a, 0);
  observe(line, a, 0);
  observe(line, b, 1);
  observe(line, c, 3);
  line->compute_distinctive_descriptor();
  ASSERT_FALSE(line->descriptor().empty());
  EXPECT_EQ(line->descriptor().at<std::uint8_t>(0, 0), 1);
}

TEST(MapLine, CovisibilityCountsPointsAndLines) {
  Map map;
  KeyFrame* a = map.create_keyframe(make_frame(0, 20, 10));
  KeyFrame* b = map.create_keyframe(make_frame(1, 20, 10));
  // 10 shared points and 6 shared lines: 16 shared landmarks, over the threshold of 15.
  for (std::size_t i = 0; i < 10; ++i) {
    MapPoint* point = map.create_point({0, 0, 2}, a, 0);
    point->add_observation(a, i);
    a->set_landmark(i, point);
    point->add_observation(b, i);
    b->set_landmark(i, point);
  }
  for (std::size_t i = 0; i < 6; ++i) {
    MapLine* line = map.create_line(kSegment, a, 0);
    observe(line, a, i);
    observe(line, b, i);
  }
  a->update_connections();
  b->update_connections();
  EXPECT_EQ(a->weight(b), 16);
  EXPECT_EQ(b->weight(a), 16);
  EXPECT_EQ(b->parent(), a);
}

TEST(MapLine, CullingAKeyframeMakesItsLinesForgetIt) {
  Map map;
  KeyFrame* origin = map.create_keyframe(make_frame(0, 1, 2));
  KeyFrame* other = map.create_keyframe(make_frame(1, 1, 2));
  MapLine* shared = map.create_line(kSegment, origin, 0);
  observe(shared, origin, 0);
  observe(shared, other, 0);
  MapLine* own = map.create_line(kSegment, other, 1);
  observe(own, other, 1);
  other->update_connections();
  other->set_bad();
  EXPECT_FALSE(shared->is_bad());
  EXPECT_FALSE(shared->is_observed_by(other));
  EXPECT_EQ(shared->reference_keyframe(), origin);
  EXPECT_TRUE(own->is_bad());  // no keyframe sees it any more
  EXPECT_EQ(other->line_landmark(0), nullptr);
  EXPECT_EQ(origin->line_landmark(0), shared);
  EXPECT_EQ(map.lines().size(), 1u);  // `own` is bad, so not listed
}

TEST(MapLine, RecentLinesAreCulledByThePointsRules) {
  Map map;
  std::vector<KeyFrame*> keyframes;
  for (std::uint64_t k = 0; k < 4; ++k) {
    keyframes.push_back(map.create_keyframe(make_frame(k, 1, 2)));
  }
  MappingSettings settings;
  RecentLandmarks<MapLine> recent;
  // Seen by one keyframe only (count 2 <= 3) two keyframes after its creation: culled.
  MapLine* lonely = map.create_line(kSegment, keyframes[0], 0);
  observe(lonely, keyframes[0], 0);
  // Seen by two: survives.
  MapLine* confirmed = map.create_line(kSegment, keyframes[0], 0);
  observe(confirmed, keyframes[0], 1);
  observe(confirmed, keyframes[1], 1);
  recent.add(lonely);
  recent.add(confirmed);
  EXPECT_EQ(recent.cull(map, 1, settings), 0);  // too young to judge
  EXPECT_EQ(recent.cull(map, 2, settings), 1);
  EXPECT_TRUE(lonely->is_bad());
  EXPECT_FALSE(confirmed->is_bad());
  // Matched in too few of the frames that should have seen it: culled as well.
  confirmed->increase_visible(10);
  EXPECT_EQ(recent.cull(map, 2, settings), 1);
  EXPECT_TRUE(confirmed->is_bad());
  EXPECT_EQ(map.line_count(), 0u);
}

TEST(MapLine, MovedLinesAreCulledAfterConsecutiveRejections) {
  Map map;
  KeyFrame* keyframe = map.create_keyframe(make_frame(0, 1, 1));
  MapLine* line = map.create_line(kSegment, keyframe, 0);
  observe(line, keyframe, 0);
  MappingSettings settings;
  for (int i = 0; i < settings.moved_after_rejections; ++i) {
    line->record_pose_check(false);
  }
  EXPECT_EQ(cull_moved_landmarks(map, *keyframe, settings), 1);
  EXPECT_TRUE(line->is_bad());
}

}  // namespace
}  // namespace stillslam
