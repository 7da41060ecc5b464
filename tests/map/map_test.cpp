// The map's bookkeeping: observations, covisibility weights, the spanning tree, culling.
#include <gtest/gtest.h>

#include "map/test_frames.hpp"
#include "stillslam/map/map.hpp"
#include "stillslam/mapping/landmark_culling.hpp"

namespace stillslam {
namespace {

using test::make_frame;

// Keyframes a, b, c where a-b share `ab` landmarks and b-c share `bc`.
struct Chain {
  Map map;
  KeyFrame* a = nullptr;
  KeyFrame* b = nullptr;
  KeyFrame* c = nullptr;
};

void observe(MapPoint* point, KeyFrame* keyframe, std::size_t index) {
  point->add_observation(keyframe, index);
  keyframe->set_landmark(index, point);
}

std::unique_ptr<Chain> make_chain(std::size_t ab, std::size_t bc) {
  auto chain = std::make_unique<Chain>();
  const std::size_t n = 60;
  chain->a = chain->map.create_keyframe(make_frame(0, n));
  chain->b = chain->map.create_keyframe(make_frame(1, n));
  chain->c = chain->map.create_keyframe(make_frame(2, n));
  for (std::size_t i = 0; i < ab; ++i) {
    MapPoint* point = chain->map.create_point({0, 0, 2}, chain->a, 0);
    observe(point, chain->a, i);
    observe(point, chain->b, i);
  }
  for (std::size_t i = 0; i < bc; ++i) {
    MapPoint* point = chain->map.create_point({0, 0, 2}, chain->b, 1);
    observe(point, chain->b, 30 + i);
    observe(point, chain->c, i);
  }
  chain->a->update_connections();
  chain->b->update_connections();
  chain->c->update_connections();
  return chain;
}

TEST(MapTest, ObservationsWithDepthCountTwice) {
  auto chain = make_chain(20, 20);
  const MapPoint* point = chain->a->landmark(0);
  ASSERT_NE(point, nullptr);
  EXPECT_EQ(point->observations().size(), 2u);
  EXPECT_EQ(point->observation_count(), 4);  // two RGB-D keyframes
  EXPECT_TRUE(point->is_observed_by(chain->b));
  EXPECT_EQ(point->index_in(chain->b), std::optional<std::size_t>(0));
}

TEST(MapTest, CovisibilityWeightsAreSharedLandmarks) {
  auto chain = make_chain(25, 18);
  EXPECT_EQ(chain->a->weight(chain->b), 25);
  EXPECT_EQ(chain->b->weight(chain->a), 25);
  EXPECT_EQ(chain->b->weight(chain->c), 18);
  EXPECT_EQ(chain->a->weight(chain->c), 0);
  // Ordered by weight, strongest first.
  ASSERT_EQ(chain->b->covisibles().size(), 2u);
  EXPECT_EQ(chain->b->covisibles().front(), chain->a);
  EXPECT_EQ(chain->b->covisibles_with_weight_at_least(20).size(), 1u);
}

TEST(MapTest, WeakLinksKeepOnlyTheBestNeighbour) {
  // Below ORB-SLAM's 15 shared landmarks an edge exists only as the keyframe's single best.
  auto chain = make_chain(10, 5);
  EXPECT_EQ(chain->c->covisibles().size(), 1u);
  EXPECT_EQ(chain->c->covisibles().front(), chain->b);
}

TEST(MapTest, SpanningTreeParentIsTheStrongestCovisibleAtInsertion) {
  auto chain = make_chain(25, 18);
  EXPECT_EQ(chain->a->parent(), nullptr);  // the origin
  EXPECT_EQ(chain->b->parent(), chain->a);
  EXPECT_EQ(chain->c->parent(), chain->b);
  EXPECT_TRUE(chain->a->children().contains(chain->b));
}

TEST(MapTest, CullingAKeyframeReparentsItsChildrenAndForgetsItsObservations) {
  auto chain = make_chain(25, 18);
  MapPoint* shared_bc = chain->c->landmark(0);
  chain->b->set_bad();
  EXPECT_TRUE(chain->b->is_bad());
  EXPECT_EQ(chain->c->parent(), chain->a);  // no covisibility with a: falls back to b's parent
  EXPECT_FALSE(shared_bc->is_observed_by(chain->b));
  // One RGB-D observation left (count 2): the landmark is no longer triangulated -> bad.
  EXPECT_TRUE(shared_bc->is_bad());
  EXPECT_EQ(chain->map.keyframes().size(), 3u - 1u);
  EXPECT_EQ(chain->a->weight(chain->b), 0);
}

TEST(MapTest, ReplacingALandmarkMovesItsObservations) {
  auto chain = make_chain(25, 18);
  MapPoint* kept = chain->a->landmark(0);
  MapPoint* duplicate = chain->c->landmark(5);  // observed by b and c
  duplicate->replace_with(kept);
  EXPECT_TRUE(duplicate->is_bad());
  EXPECT_EQ(duplicate->replaced_by(), kept);
  EXPECT_TRUE(kept->is_observed_by(chain->c));
  EXPECT_EQ(chain->c->landmark(5), kept);
  // b saw both: it keeps its original match to `kept` and drops the duplicate's.
  EXPECT_EQ(chain->b->landmark(35), nullptr);
  EXPECT_EQ(chain->b->landmark(0), kept);
}

TEST(MapTest, OriginCannotBeCulled) {
  auto chain = make_chain(25, 18);
  chain->a->set_bad();
  EXPECT_FALSE(chain->a->is_bad());
}

}  // namespace
}  // namespace stillslam

namespace stillslam {
namespace {

TEST(MovedLandmarks, AreCulledAfterConsecutiveRejectionsAndForgivenByAnInlier) {
  auto chain = make_chain(20, 20);
  MapPoint* moved = chain->b->landmark(0);
  MapPoint* forgiven = chain->b->landmark(1);
  MapPoint* still = chain->b->landmark(2);
  for (int frame = 0; frame < 3; ++frame) {
    moved->record_pose_check(false);
    forgiven->record_pose_check(frame == 2);  // rejected twice, then accepted
    still->record_pose_check(true);
  }
  forgiven->record_pose_check(false);
  MappingSettings settings;
  settings.moved_after_rejections = 3;
  EXPECT_EQ(cull_moved_landmarks(chain->map, *chain->b, settings), 1);
  EXPECT_TRUE(moved->is_bad());
  EXPECT_FALSE(forgiven->is_bad());
  EXPECT_FALSE(still->is_bad());
}

}  // namespace
}  // namespace stillslam
