#include "stillslam/tracking/pose_refinement.hpp"

#include "stillslam/map/map_line.hpp"
#include "stillslam/map/map_point.hpp"
#include "stillslam/optimize/line_reprojection_cost.hpp"
#include "stillslam/optimize/point_line_pose_solver.hpp"

namespace stillslam {
namespace {

// The frame's matched segments as observations of their map lines.
std::vector<LineObservation> line_observations(const Frame& frame,
                                               std::vector<std::size_t>& segment_of) {
  const LineFeatures& features = frame.observations().lines.features;
  std::vector<LineObservation> observations;
  for (std::size_t i = 0; i < frame.line_landmarks.size(); ++i) {
    const MapLine* line = frame.line_landmarks[i];
    if (line == nullptr) {
      continue;
    }
    LineObservation observation;
    observation.line_world = line->line();
    observation.measurement = segment_measurement(features, i);
    observation.is_outlier = frame.line_outliers[i];
    observations.push_back(observation);
    segment_of.push_back(i);
  }
  return observations;
}

// Drops the outlier matches of one landmark kind; returns the inliers with a keyframe
// observation (temporary landmarks serve the pose only).
template <typename Landmark>
int discard_outliers(std::vector<Landmark*>& landmarks, std::vector<bool>& outliers,
                     std::uint64_t frame_id) {
  int remaining = 0;
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    if (landmarks[i] == nullptr) {
      continue;
    }
    if (outliers[i]) {
      // Seen but rejected in this frame: the local-map search must not offer it again.
      landmarks[i]->last_frame_seen = frame_id;
      landmarks[i] = nullptr;
      outliers[i] = false;
    } else if (landmarks[i]->observation_count() > 0) {
      ++remaining;
    }
  }
  return remaining;
}

}  // namespace

int refine_frame_pose(Frame& frame, const PoseOptimizerSettings& settings,
                      const LineTerms& line_terms) {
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
  std::vector<std::size_t> segment_of;
  std::vector<LineObservation> lines = line_observations(frame, segment_of);
  if (frame.observations().lines.size() > 0) {
    // The weights this image's terms get (also in BA, through its keyframe); points only: {1, 0}.
    frame.term_weights = line_terms.weights;
  }
  int inliers = 0;
  if (lines.empty()) {
    const PoseOptimizationResult result =
        optimize_pose(*frame.pose(), frame.rig().camera, frame.rig().bf, observations, settings);
    frame.set_pose(result.T_camera_world);
    inliers = result.inlier_count;
  } else {
    PointLinePoseSettings solve;
    solve.pose = point_line_rounds(settings);
    solve.line_huber_delta_px = line_terms.huber_delta_px;
    const PointLinePoseResult result =
        optimize_pose_points_lines(*frame.pose(), frame.rig().camera, frame.rig().bf, observations,
                                   lines, line_terms.weights, solve);
    frame.set_pose(result.T_camera_world);
    inliers = result.point_inliers + result.line_inliers;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      frame.line_outliers[segment_of[k]] = lines[k].is_outlier;
    }
  }
  for (std::size_t k = 0; k < observations.size(); ++k) {
    frame.outliers[keypoint_of[k]] = observations[k].is_outlier;
  }
  return inliers;
}

int discard_outlier_matches(Frame& frame) {
  return discard_outliers(frame.landmarks, frame.outliers, frame.id()) +
         discard_outliers(frame.line_landmarks, frame.line_outliers, frame.id());
}

}  // namespace stillslam
