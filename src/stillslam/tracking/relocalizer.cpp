#include "stillslam/tracking/relocalizer.hpp"

#include <set>

#include "stillslam/solve/pnp_ransac.hpp"
#include "stillslam/tracking/pose_refinement.hpp"

namespace stillslam {
namespace {

constexpr int kMinBowMatches = 15;
constexpr int kMinPnpInliers = 10;
constexpr int kAcceptInliers = 50;

std::set<MapPoint*> found_landmarks(const Frame& frame) {
  std::set<MapPoint*> found;
  for (MapPoint* point : frame.landmarks) {
    if (point != nullptr) {
      found.insert(point);
    }
  }
  return found;
}

}  // namespace

Relocalizer::Relocalizer(const TrackingSettings& settings)
    : settings_(settings),
      bow_matcher_(settings.matcher.with_nn_ratio(0.75F)),
      projection_matcher_(settings.matcher.with_nn_ratio(0.9F)) {}

RelocalisationResult Relocalizer::relocalise(Frame& frame, const KeyframeDatabase& database) const {
  RelocalisationResult result;
  const auto candidates = database.relocalisation_candidates(frame.observations().bow);
  result.candidates = candidates.size();
  const auto& features = frame.features();
  for (KeyFrame* candidate : candidates) {
    frame.clear_landmarks();
    if (bow_matcher_.match_by_bow(*candidate, frame) < kMinBowMatches) {
      continue;
    }
    std::vector<solve::PnpCorrespondence> correspondences;
    std::vector<std::size_t> keypoint_of;
    for (std::size_t i = 0; i < frame.size(); ++i) {
      if (frame.landmarks[i] == nullptr) {
        continue;
      }
      correspondences.push_back({frame.landmarks[i]->position(),
                                 {features.undistorted[i].x, features.undistorted[i].y},
                                 features.pyramid.sigma2(features.keypoints[i].octave)});
      keypoint_of.push_back(i);
    }
    const solve::PnpResult pnp =
        solve::estimate_pose_pnp_ransac(correspondences, frame.rig().camera);
    if (!pnp.valid) {
      continue;
    }
    frame.set_pose(pnp.T_camera_world);
    for (std::size_t k = 0; k < keypoint_of.size(); ++k) {
      if (!pnp.inliers[k]) {
        frame.landmarks[keypoint_of[k]] = nullptr;
      }
    }
    int inliers = refine_frame_pose(frame, settings_.pose);
    if (inliers < kMinPnpInliers) {
      continue;
    }
    discard_outlier_matches(frame);
    if (inliers < kAcceptInliers) {
      // More landmarks of the candidate by projection with the PnP pose, then refine again.
      const int more = projection_matcher_.match_keyframe_by_projection(
          frame, *candidate, found_landmarks(frame), 10.0F, 100);
      if (inliers + more >= kAcceptInliers) {
        inliers = refine_frame_pose(frame, settings_.pose);
        if (inliers > 30 && inliers < kAcceptInliers) {
          // A narrower search with the better pose.
          const auto found = found_landmarks(frame);
          const int again =
              projection_matcher_.match_keyframe_by_projection(frame, *candidate, found, 3.0F, 64);
          if (inliers + again >= kAcceptInliers) {
            inliers = refine_frame_pose(frame, settings_.pose);
          }
        }
        discard_outlier_matches(frame);
      }
    }
    if (inliers >= kAcceptInliers) {
      result.success = true;
      result.keyframe = candidate;
      result.inliers = inliers;
      frame.reference_keyframe = candidate;
      return result;
    }
  }
  frame.clear_landmarks();
  return result;
}

}  // namespace stillslam
