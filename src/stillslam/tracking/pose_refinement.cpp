#include "stillslam/tracking/pose_refinement.hpp"

#include "stillslam/map/map_point.hpp"

namespace stillslam {

int refine_frame_pose(Frame& frame, const PoseOptimizerSettings& settings) {
  const auto& features = frame.features();
  const auto& measurements = frame.observations();
  std::vector<PoseObservation> observations;
  std::vector<std::size_t> keypoint_of;
  observations.reserve(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const MapPoint* point = frame.landmarks[i];
    if (point == nullptr) {
      continue;
    }
    PoseObservation observation;
    observation.point_world = point->position();
    observation.measurement.pixel = {features.undistorted[i].x, features.undistorted[i].y};
    if (measurements.u_right[i] >= 0.0F) {
      observation.measurement.u_right = measurements.u_right[i];
    }
    observation.measurement.inv_sigma2 =
        features.pyramid.inverse_sigma2(features.keypoints[i].octave);
    observations.push_back(observation);
    keypoint_of.push_back(i);
  }
  const PoseOptimizationResult result =
      optimize_pose(*frame.pose(), frame.rig().camera, frame.rig().bf, observations, settings);
  frame.set_pose(result.T_camera_world);
  for (std::size_t k = 0; k < observations.size(); ++k) {
    frame.outliers[keypoint_of[k]] = observations[k].is_outlier;
  }
  return result.inlier_count;
}

int discard_outlier_matches(Frame& frame) {
  int remaining = 0;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (frame.landmarks[i] == nullptr) {
      continue;
    }
    if (frame.outliers[i]) {
      // Seen but rejected in this frame: the local-map search must not offer it again.
      frame.landmarks[i]->last_frame_seen = frame.id();
      frame.landmarks[i] = nullptr;
      frame.outliers[i] = false;
    } else if (frame.landmarks[i]->observation_count() > 0) {
      ++remaining;
    }
  }
  return remaining;
}

}  // namespace stillslam
