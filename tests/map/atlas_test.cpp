// The atlas's bookkeeping: each keyframe belongs to the map active when it was made, relocalising
// into an earlier map makes it active again, and merged maps answer as the kept one.
#include "stillslam/map/atlas.hpp"

#include <gtest/gtest.h>

#include "map/test_frames.hpp"
#include "stillslam/map/map.hpp"

namespace stillslam::test {
namespace {

TEST(Atlas, KeyframesBelongToTheMapActiveWhenTheyWereMade) {
  Map map;
  Atlas atlas;
  KeyFrame* loaded = map.create_keyframe(make_frame(0, 1, 4));
  const MapIndex second = atlas.start_map(map.next_keyframe_id());
  KeyFrame* own = map.create_keyframe(make_frame(1, 1, 4));
  KeyFrame* own_later = map.create_keyframe(make_frame(2, 1, 4));
  EXPECT_EQ(second, 1u);
  EXPECT_EQ(atlas.map_of(*loaded), 0u);
  EXPECT_EQ(atlas.map_of(*own), 1u);
  EXPECT_EQ(atlas.map_of(*own_later), 1u);
  EXPECT_EQ(atlas.active_map(), 1u);
  EXPECT_FALSE(atlas.same_map(*loaded, *own));
  EXPECT_EQ(atlas.map_count(), 2u);

  // Relocalised into map 0: what comes next is map 0's again.
  atlas.activate(0, map.next_keyframe_id());
  KeyFrame* back = map.create_keyframe(make_frame(3, 1, 4));
  EXPECT_EQ(atlas.map_of(*back), 0u);
  EXPECT_EQ(atlas.map_of(*own), 1u);
  EXPECT_EQ(atlas.active_map(), 0u);
}

TEST(Atlas, AMergedMapAnswersAsTheKeptOne) {
  Map map;
  Atlas atlas;
  KeyFrame* loaded = map.create_keyframe(make_frame(0, 1, 4));
  atlas.start_map(map.next_keyframe_id());
  KeyFrame* own = map.create_keyframe(make_frame(1, 1, 4));
  atlas.start_map(map.next_keyframe_id());
  KeyFrame* third = map.create_keyframe(make_frame(2, 1, 4));
  EXPECT_EQ(atlas.map_count(), 3u);

  atlas.merge(0, 1);
  EXPECT_TRUE(atlas.same_map(*loaded, *own));
  EXPECT_EQ(atlas.map_of(*own), 0u);
  EXPECT_EQ(atlas.map_count(), 2u);
  atlas.merge(2, 1);  // map 1 is part of map 0 now: map 0 goes into map 2 with it
  EXPECT_EQ(atlas.map_of(*third), 2u);
  EXPECT_EQ(atlas.map_of(*loaded), 2u);
  EXPECT_EQ(atlas.map_count(), 1u);
  EXPECT_EQ(atlas.merges(), 2);
  atlas.merge(0, 2);  // already one map: nothing to merge
  EXPECT_EQ(atlas.merges(), 2);
}

TEST(Atlas, TheFirstKeyframeOfAMapAnchorsIt) {
  Map map;
  KeyFrame* origin = map.create_keyframe(make_frame(0, 1, 4));
  KeyFrame* next = map.create_keyframe(make_frame(1, 1, 4));
  EXPECT_TRUE(origin->anchors_map());
  EXPECT_FALSE(next->anchors_map());
  next->set_bad();
  origin->set_bad();  // an anchor is never culled
  EXPECT_FALSE(origin->is_bad());
  EXPECT_TRUE(next->is_bad());
}

}  // namespace
}  // namespace stillslam::test
