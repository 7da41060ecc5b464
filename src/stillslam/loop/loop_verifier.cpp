#include "stillslam/loop/loop_verifier.hpp"

#include "stillslam/geometry/scale_free_pose.hpp"
#include "stillslam/map/map_point.hpp"

namespace stillslam {
namespace {

OrbMatcherSettings with_ratio(float ratio) {
  OrbMatcherSettings settings;
  settings.nn_ratio = ratio;
  return settings;
}

std::vector<MapPoint*> neighbourhood_landmarks(KeyFrame& candidate) {
  std::vector<KeyFrame*> keyframes = candidate.covisibles();
  keyframes.push_back(&candidate);
  std::vector<MapPoint*> landmarks;
  for (KeyFrame* keyframe : keyframes) {
    for (MapPoint* point : keyframe->landmarks()) {
      if (point != nullptr && !point->is_bad() &&
          point->loop_point_for_keyframe != candidate.id() + 1) {
        point->loop_point_for_keyframe = candidate.id() + 1;
        landmarks.push_back(point);
      }
    }
  }
  return landmarks;
}

}  // namespace

LoopVerifier::LoopVerifier(const LoopSettings& settings)
    : settings_(settings),
      transform_estimator_(settings),
      bow_matcher_(with_ratio(0.75F)),
      projection_matcher_(with_ratio(0.75F)) {}

std::optional<VerifiedLoop> LoopVerifier::verify(KeyFrame& keyframe,
                                                 const std::vector<KeyFrame*>& candidates) const {
  const auto& features = keyframe.features();
  for (KeyFrame* candidate : candidates) {
    if (candidate->is_bad()) {
      continue;
    }
    std::vector<MapPoint*> matches = bow_matcher_.match_keyframes_by_bow(keyframe, *candidate);
    std::vector<solve::PointPairObservation> pairs;
    std::vector<std::size_t> keypoint_of;
    for (std::size_t i = 0; i < matches.size(); ++i) {
      MapPoint* loop_point = matches[i];
      MapPoint* own_point = keyframe.landmark(i);
      if (loop_point == nullptr || own_point == nullptr) {
        continue;
      }
      const auto index_b = loop_point->index_in(candidate);
      if (!index_b) {
        continue;
      }
      const auto& features_b = candidate->features();
      solve::PointPairObservation pair;
      pair.point_a = keyframe.pose() * own_point->position();
      pair.point_b = candidate->pose() * loop_point->position();
      pair.pixel_a = {features.undistorted[i].x, features.undistorted[i].y};
      pair.pixel_b = {features_b.undistorted[*index_b].x, features_b.undistorted[*index_b].y};
      pair.sigma2_a = features.pyramid.sigma2(features.keypoints[i].octave);
      pair.sigma2_b = features_b.pyramid.sigma2(features_b.keypoints[*index_b].octave);
      pairs.push_back(pair);
      keypoint_of.push_back(i);
    }
    if (static_cast<int>(pairs.size()) < settings_.min_bow_matches) {
      continue;
    }
    const auto transform =
        transform_estimator_.estimate(pairs, keyframe.rig().camera, candidate->rig().camera);
    if (!transform) {
      continue;
    }
    // p_keyframe = S_kc p_candidate, so the keyframe's pose seen from the loop is S_kc T_cw.
    VerifiedLoop loop;
    loop.candidate = candidate;
    loop.corrected_S_cw = transform->S_a_b * Sim3(1.0, candidate->pose());
    loop.matches.assign(keyframe.size(), nullptr);
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      if (transform->inliers[k]) {
        loop.matches[keypoint_of[k]] = matches[keypoint_of[k]];
      }
    }
    loop.loop_landmarks = neighbourhood_landmarks(*candidate);
    // The rigid pose that projects as the similarity does guides the search.
    projection_matcher_.match_with_pose(keyframe, scale_free_pose(loop.corrected_S_cw),
                                        loop.loop_landmarks, loop.matches,
                                        settings_.projection_radius);
    for (const MapPoint* point : loop.matches) {
      loop.match_count += point != nullptr ? 1 : 0;
    }
    if (loop.match_count >= settings_.min_projection_matches) {
      return loop;
    }
  }
  return std::nullopt;
}

}  // namespace stillslam
