#include "stillslam/mapping/landmark_triangulation.hpp"

#include <algorithm>
#include <cmath>

#include "stillslam/geometry/so3.hpp"

namespace stillslam {
namespace {

constexpr double kNoStereoParallax = 2.0;  // larger than any cosine: "no depth-based parallax"

struct KeypointView {
  const KeyFrame* keyframe;
  std::size_t index;
  Eigen::Vector2d pixel;
  double depth;
  double u_right;
  double sigma2;
  double scale;
};

KeypointView view_of(const KeyFrame& keyframe, std::size_t index) {
  const auto& features = keyframe.features();
  const int octave = features.keypoints[index].octave;
  return {&keyframe,
          index,
          {features.undistorted[index].x, features.undistorted[index].y},
          keyframe.observations().depth[index],
          keyframe.observations().u_right[index],
          features.pyramid.sigma2(octave),
          features.pyramid.scale(octave)};
}

// Chi-square test of a candidate point in one keyframe: 2 dof, or 3 with the right coordinate.
bool reprojects(const KeypointView& view, const Eigen::Vector3d& point_world) {
  const KeyFrame& keyframe = *view.keyframe;
  const Eigen::Vector3d in_camera = keyframe.pose() * point_world;
  if (in_camera.z() <= 0.0) {
    return false;
  }
  const Eigen::Vector2d projected = keyframe.rig().camera.project(in_camera);
  const Eigen::Vector2d error = projected - view.pixel;
  if (view.u_right >= 0.0) {
    const double error_right = projected.x() - keyframe.rig().bf / in_camera.z() - view.u_right;
    return (error.squaredNorm() + error_right * error_right) <= 7.8 * view.sigma2;
  }
  return error.squaredNorm() <= 5.991 * view.sigma2;
}

double stereo_parallax_cosine(const KeypointView& view) {
  if (view.depth <= 0.0) {
    return kNoStereoParallax;
  }
  return std::cos(2.0 * std::atan2(view.keyframe->rig().baseline() / 2.0, view.depth));
}

Eigen::Vector3d ray_in_world(const KeypointView& view) {
  const auto& camera = view.keyframe->rig().camera;
  const Eigen::Vector3d normalised((view.pixel.x() - camera.cx()) / camera.fx(),
                                   (view.pixel.y() - camera.cy()) / camera.fy(), 1.0);
  return view.keyframe->pose_inverse().rotation() * normalised;
}

std::optional<Eigen::Vector3d> candidate_point(const KeypointView& first,
                                               const KeypointView& second) {
  const Eigen::Vector3d ray1 = ray_in_world(first);
  const Eigen::Vector3d ray2 = ray_in_world(second);
  const double rays_cosine = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
  const double stereo1 = stereo_parallax_cosine(first);
  const double stereo2 = stereo_parallax_cosine(second);
  const double stereo = std::min(stereo1, stereo2);
  const bool has_depth = first.depth > 0.0 || second.depth > 0.0;
  if (rays_cosine < stereo && rays_cosine > 0.0 && (has_depth || rays_cosine < 0.9998)) {
    const KeyFrame& kf1 = *first.keyframe;
    const KeyFrame& kf2 = *second.keyframe;
    return solve::triangulate_linear(
        kf1.rig().camera, {kf1.pose(), first.pixel, first.scale, first.sigma2}, kf2.rig().camera,
        {kf2.pose(), second.pixel, second.scale, second.sigma2});
  }
  const auto from_depth = [](const KeypointView& view) {
    const Eigen::Vector3d in_camera = view.keyframe->rig().camera.unproject(view.pixel, view.depth);
    return Eigen::Vector3d(view.keyframe->pose_inverse() * in_camera);
  };
  if (first.depth > 0.0 && stereo1 < stereo2) {
    return from_depth(first);
  }
  if (second.depth > 0.0 && stereo2 < stereo1) {
    return from_depth(second);
  }
  return std::nullopt;  // no parallax from either source
}

// The median depth of a keyframe's landmarks in its camera, 0 without any (ORB-SLAM's
// ComputeSceneMedianDepth): the scale a monocular baseline is measured against.
double scene_median_depth(const KeyFrame& keyframe) {
  std::vector<double> depths;
  for (const MapPoint* point : keyframe.landmarks()) {
    if (point != nullptr && !point->is_bad()) {
      depths.push_back((keyframe.pose() * point->position()).z());
    }
  }
  if (depths.empty()) {
    return 0.0;
  }
  const auto middle = depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2);
  std::nth_element(depths.begin(), middle, depths.end());
  return *middle;
}

}  // namespace

Eigen::Matrix3d fundamental_between(const KeyFrame& kf1, const KeyFrame& kf2) {
  // T_21 = T_2w T_w1; F_21 = K2^-T [t_21]x R_21 K1^-1.
  const SE3 relative = kf2.pose() * kf1.pose_inverse();
  const Eigen::Matrix3d essential = hat(relative.translation()) * relative.rotation_matrix();
  const Eigen::Matrix3d k1_inverse = kf1.rig().camera.intrinsic_matrix_eigen().inverse();
  const Eigen::Matrix3d k2_inverse = kf2.rig().camera.intrinsic_matrix_eigen().inverse();
  return k2_inverse.transpose() * essential * k1_inverse;
}

std::vector<MapPoint*> triangulate_new_landmarks(Map& map, KeyFrame& keyframe,
                                                 const LandmarkMatcher& matcher,
                                                 const MappingSettings& settings) {
  std::vector<MapPoint*> created;
  const auto neighbours =
      keyframe.best_covisibles(static_cast<std::size_t>(settings.triangulation_neighbours));
  const double ratio_factor = 1.5 * keyframe.features().pyramid.scale_factor();
  for (KeyFrame* neighbour : neighbours) {
    const double baseline = (neighbour->camera_centre() - keyframe.camera_centre()).norm();
    if (keyframe.rig().has_depth()) {
      if (baseline < neighbour->rig().baseline()) {
        continue;  // the depth sensor already resolves what this baseline could
      }
    } else if (baseline < settings.min_baseline_to_depth * scene_median_depth(*neighbour)) {
      continue;  // monocular: too little baseline for the scene's depth to give parallax
    }
    const auto pairs = matcher.match_for_triangulation(keyframe, *neighbour,
                                                       fundamental_between(keyframe, *neighbour));
    for (const auto& [i1, i2] : pairs) {
      const KeypointView first = view_of(keyframe, i1);
      const KeypointView second = view_of(*neighbour, i2);
      const auto point = candidate_point(first, second);
      if (!point || !point->allFinite() || !reprojects(first, *point) ||
          !reprojects(second, *point)) {
        continue;
      }
      const double distance1 = (*point - keyframe.camera_centre()).norm();
      const double distance2 = (*point - neighbour->camera_centre()).norm();
      if (distance1 <= 0.0 || distance2 <= 0.0) {
        continue;
      }
      // The distance ratio must agree with the ratio of the octaves the two keypoints came from.
      const double distance_ratio = distance2 / distance1;
      const double octave_ratio = first.scale / second.scale;
      if (distance_ratio * ratio_factor < octave_ratio ||
          distance_ratio > octave_ratio * ratio_factor) {
        continue;
      }
      MapPoint* landmark = map.create_point(*point, &keyframe, keyframe.frame_id());
      landmark->add_observation(&keyframe, i1);
      landmark->add_observation(neighbour, i2);
      keyframe.set_landmark(i1, landmark);
      neighbour->set_landmark(i2, landmark);
      landmark->compute_distinctive_descriptor();
      landmark->update_normal_and_depth();
      created.push_back(landmark);
    }
  }
  return created;
}

}  // namespace stillslam
