// Merging two maps of the atlas (loop/map_merger.hpp) driven directly: two sessions mapped the
// same wall, each in its own world frame, and a place-recognition link joins them. The absorbed
// map must land in the kept map's frame where the truth puts it (its culled keyframes too), its
// duplicated landmarks fused into the kept ones, its anchor released and its spanning tree hung
// from the link's candidate.
#include "stillslam/loop/map_merger.hpp"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "mapping/wall_map.hpp"
#include "stillslam/geometry/so3.hpp"

namespace stillslam {
namespace {

constexpr int kKeyframesPerSession = 4;

// The pose of session `s`'s keyframe `k` (T_world_camera, in the kept session's world): both
// sessions sweep sideways past the wall, the second a little higher and turned.
SE3 true_pose_wc(int session, int k) {
  return SE3(so3_exp(Eigen::Vector3d(0.01 * session, 0.03 * k - 0.02 * session, 0.0)),
             Eigen::Vector3d(0.15 * k - 0.05 * session, 0.1 * session, 0.05 * k));
}

struct TwoSessions {
  Map map;
  Atlas atlas;
  std::shared_ptr<CameraRig> rig = std::make_shared<CameraRig>();
  std::vector<Eigen::Vector3d> wall = test::wall_points();
  // The second session's world as the kept one sees it: T_world(kept)_world(absorbed).
  SE3 kept_from_absorbed{so3_exp(Eigen::Vector3d(0.1, -0.3, 0.05)),
                         Eigen::Vector3d(1.2, -0.4, 0.3)};
  std::vector<KeyFrame*> kept;
  std::vector<KeyFrame*> absorbed;
  std::vector<MapPoint*> kept_points;
  KeyFrame* culled = nullptr;  // the absorbed session's, erased from the map before the merge
};

// A session: its keyframes in a chain measuring every wall point exactly, its own landmarks at
// the wall's positions in its own world (`world_from_kept` maps the kept world into it).
std::vector<Eigen::Vector3d> wall_in(const TwoSessions& sessions, const SE3& world_from_kept) {
  std::vector<Eigen::Vector3d> wall_in_world;
  for (const Eigen::Vector3d& point : sessions.wall) {
    wall_in_world.push_back(world_from_kept * point);
  }
  return wall_in_world;
}

void map_session(TwoSessions& sessions, int session, const SE3& world_from_kept,
                 std::vector<KeyFrame*>& keyframes, std::vector<MapPoint*>* points_out) {
  const std::vector<Eigen::Vector3d> wall_in_world = wall_in(sessions, world_from_kept);
  for (int k = 0; k < kKeyframesPerSession; ++k) {
    const SE3 pose_cw = (world_from_kept * true_pose_wc(session, k)).inverse();
    KeyFrame* keyframe = sessions.map.create_keyframe(test::measuring_frame(
        sessions.map.next_keyframe_id(), pose_cw, wall_in_world, sessions.rig));
    if (k == 0) {
      keyframe->set_anchors_map(true);
    } else {
      keyframe->change_parent(keyframes.back());
    }
    keyframes.push_back(keyframe);
  }
  for (std::size_t p = 0; p < wall_in_world.size(); ++p) {
    MapPoint* point = sessions.map.create_point(wall_in_world[p], keyframes[0], p);
    for (KeyFrame* keyframe : keyframes) {
      point->add_observation(keyframe, p);
      keyframe->set_landmark(p, point);
    }
    point->compute_distinctive_descriptor();
    point->update_normal_and_depth();
    if (points_out != nullptr) {
      points_out->push_back(point);
    }
  }
  for (KeyFrame* keyframe : keyframes) {
    keyframe->update_connections();
  }
}

std::unique_ptr<TwoSessions> two_sessions() {
  auto sessions = std::make_unique<TwoSessions>();
  sessions->rig->camera = PinholeCamera(500, 500, 320, 240, 640, 480);
  sessions->rig->bf = test::kWallBf;
  map_session(*sessions, 0, SE3(), sessions->kept, &sessions->kept_points);
  sessions->atlas.start_map(sessions->map.next_keyframe_id());
  map_session(*sessions, 1, sessions->kept_from_absorbed.inverse(), sessions->absorbed, nullptr);
  // A keyframe local mapping culled: out of the pose graph and the bundle adjustments, but the
  // poses of the frames it was the reference of still hang from it.
  sessions->culled = sessions->map.create_keyframe(test::measuring_frame(
      sessions->map.next_keyframe_id(),
      (sessions->kept_from_absorbed.inverse() * true_pose_wc(1, kKeyframesPerSession)).inverse(),
      wall_in(*sessions, sessions->kept_from_absorbed.inverse()), sessions->rig));
  sessions->culled->change_parent(sessions->absorbed.back());
  sessions->map.erase_keyframe(sessions->culled);
  return sessions;
}

// The link place recognition would verify: the absorbed map's last keyframe against the kept
// map's last, its pose in the kept world, each of its keypoints matched to the kept landmark of
// the same wall point.
VerifiedLoop link_of(TwoSessions& sessions) {
  VerifiedLoop link;
  link.candidate = sessions.kept.back();
  link.corrected_S_cw = Sim3(1.0, true_pose_wc(1, kKeyframesPerSession - 1).inverse());
  link.matches = sessions.kept_points;
  link.loop_landmarks = sessions.kept_points;
  link.match_count = static_cast<int>(sessions.kept_points.size());
  return link;
}

TEST(MapMerger, TheAbsorbedMapLandsWhereTheTruthPutsItWithItsLandmarksFused) {
  auto sessions = two_sessions();
  ASSERT_EQ(sessions->atlas.map_count(), 2U);
  ASSERT_EQ(sessions->map.points().size(), 2 * sessions->wall.size());
  KeyFrame& keyframe = *sessions->absorbed.back();

  const MapMergeReport report =
      merge_maps(sessions->map, sessions->atlas, keyframe, link_of(*sessions), LoopSettings{});

  EXPECT_EQ(report.kept, 0U);
  EXPECT_EQ(report.absorbed, 1U);
  EXPECT_EQ(report.moved_keyframes, static_cast<std::size_t>(kKeyframesPerSession) + 1);
  EXPECT_EQ(report.moved_points, sessions->wall.size());
  EXPECT_LT(
      (report.kept_from_absorbed.inverse() * sessions->kept_from_absorbed).translation().norm(),
      1e-9);
  EXPECT_EQ(sessions->atlas.map_count(), 1U);
  EXPECT_TRUE(sessions->atlas.same_map(*sessions->kept.front(), keyframe));

  // Every keyframe of both sessions where the truth puts it in the kept world (measurements are
  // exact, so neither the pose graph nor the welding BA has anything to move).
  for (int session = 0; session < 2; ++session) {
    const auto& keyframes = session == 0 ? sessions->kept : sessions->absorbed;
    for (int k = 0; k < kKeyframesPerSession; ++k) {
      const SE3 error = keyframes[k]->pose() * true_pose_wc(session, k);
      EXPECT_LT(error.translation().norm(), 1e-6) << "session " << session << " keyframe " << k;
      EXPECT_LT(error.rotation_angle(), 1e-6) << "session " << session << " keyframe " << k;
    }
  }
  // The culled keyframe moved with its map (only the rigid move reaches it).
  const SE3 culled_error = sessions->culled->pose() * true_pose_wc(1, kKeyframesPerSession);
  EXPECT_LT(culled_error.translation().norm(), 1e-9);
  EXPECT_LT(culled_error.rotation_angle(), 1e-9);
  // One landmark per wall point is left, and the absorbed keyframes observe the kept ones.
  std::size_t good = 0;
  for (const MapPoint* point : sessions->map.points()) {
    good += point->is_bad() ? 0 : 1;
  }
  EXPECT_EQ(good, sessions->wall.size());
  const std::set<const MapPoint*> kept_points(sessions->kept_points.begin(),
                                              sessions->kept_points.end());
  for (const KeyFrame* absorbed : sessions->absorbed) {
    for (std::size_t p = 0; p < sessions->wall.size(); ++p) {
      EXPECT_TRUE(kept_points.contains(absorbed->landmark(p)))
          << "keyframe " << absorbed->id() << " point " << p;
    }
  }
  // Only the kept map's anchor holds the merged map still; one spanning tree from its root.
  EXPECT_TRUE(sessions->kept.front()->anchors_map());
  for (const KeyFrame* absorbed : sessions->absorbed) {
    EXPECT_FALSE(absorbed->anchors_map());
    const KeyFrame* root = absorbed;
    while (root->parent() != nullptr) {
      root = root->parent();
    }
    EXPECT_EQ(root, sessions->kept.front()) << "keyframe " << absorbed->id();
  }
  EXPECT_EQ(keyframe.parent(), sessions->kept.back());
}

TEST(MapMerger, ALinkWithinOneMapIsALoopNotAMerge) {
  auto sessions = two_sessions();
  VerifiedLoop link = link_of(*sessions);
  link.candidate = sessions->absorbed.front();
  EXPECT_THROW(
      merge_maps(sessions->map, sessions->atlas, *sessions->absorbed.back(), link, LoopSettings{}),
      std::logic_error);
  EXPECT_EQ(sessions->atlas.map_count(), 2U);
}

}  // namespace
}  // namespace stillslam
