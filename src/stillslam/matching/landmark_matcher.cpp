#include "stillslam/matching/landmark_matcher.hpp"

#include <cmath>
#include <limits>

namespace stillslam {
namespace {

constexpr int kNoMatch = -1;
constexpr int kMaxDistance = std::numeric_limits<int>::max();

// A landmark whose keyframe observations exist is a real match; one without any (a temporary
// point of the last frame) may be overwritten.
bool has_real_landmark(const std::vector<MapPoint*>& landmarks, std::size_t index) {
  const MapPoint* point = landmarks[index];
  return point != nullptr && point->observation_count() > 0;
}

int distance_to(const MapPoint& point, const OrbFeatures& features, std::size_t index) {
  return hamming_distance(point.descriptor().ptr<std::uint8_t>(), features.descriptor(index));
}

// Keeps only the matches whose rotation agrees with the dominant ones; clears the others in
// `landmarks` and returns how many remain.
int apply_rotation_check(const OrbMatcherSettings& settings, const RotationHistogram& histogram,
                         std::vector<MapPoint*>& landmarks, const std::vector<std::size_t>& added,
                         int count) {
  if (!settings.check_orientation) {
    return count;
  }
  const auto kept =
      histogram.consistent(settings.orientation_kept_bins, settings.orientation_min_bin_fraction);
  std::vector<bool> keep(added.size(), false);
  for (const std::size_t k : kept) {
    keep[k] = true;
  }
  for (std::size_t k = 0; k < added.size(); ++k) {
    if (!keep[k]) {
      landmarks[added[k]] = nullptr;
      --count;
    }
  }
  return count;
}

// Merge-join of two feature vectors (both sorted by node): calls visit(features1, features2)
// for each node they share.
template <typename Visit>
void for_each_common_node(const FeatureVector& a, const FeatureVector& b, Visit&& visit) {
  auto it_a = a.entries().begin();
  auto it_b = b.entries().begin();
  while (it_a != a.entries().end() && it_b != b.entries().end()) {
    if (it_a->node == it_b->node) {
      visit(it_a->features, it_b->features);
      ++it_a;
      ++it_b;
    } else if (it_a->node < it_b->node) {
      ++it_a;
    } else {
      ++it_b;
    }
  }
}

}  // namespace

bool in_image(const ImageBounds& bounds, const Eigen::Vector2d& pixel) {
  return pixel.x() >= bounds.min_x && pixel.x() < bounds.max_x && pixel.y() >= bounds.min_y &&
         pixel.y() < bounds.max_y;
}

std::optional<LandmarkProjection> project_landmark(MapPoint* point, const SE3& pose_cw,
                                                   const CameraRig& rig,
                                                   const OrbFeatures& features,
                                                   double min_view_cosine) {
  const Eigen::Vector3d in_camera = pose_cw * point->position();
  if (in_camera.z() <= 0.0) {
    return std::nullopt;
  }
  LandmarkProjection projection;
  projection.point = point;
  projection.pixel = rig.camera.project(in_camera);
  if (!in_image(features.grid.bounds(), projection.pixel)) {
    return std::nullopt;
  }
  const Eigen::Vector3d centre = pose_cw.inverse().translation();
  const Eigen::Vector3d ray = point->position() - centre;
  projection.distance = ray.norm();
  if (projection.distance < point->min_distance() || projection.distance > point->max_distance()) {
    return std::nullopt;
  }
  projection.view_cosine = ray.dot(point->normal()) / projection.distance;
  if (projection.view_cosine < min_view_cosine) {
    return std::nullopt;
  }
  projection.predicted_octave = point->predict_octave(projection.distance, features.pyramid);
  projection.u_right = projection.pixel.x() - rig.bf / in_camera.z();
  return projection;
}

int LandmarkMatcher::match_last_frame(Frame& current, const Frame& last,
                                      float radius_factor) const {
  const SE3& pose_cw = *current.pose();
  const CameraRig& rig = current.rig();
  const OrbFeatures& features = current.features();
  // Moving towards the scene, landmarks look bigger and are found at a higher octave; moving
  // away, at a lower one (ORB-SLAM's forward/backward test, RGB-D and stereo only).
  const Eigen::Vector3d centre_in_last = *last.pose() * current.camera_centre();
  const bool has_depth = rig.has_depth();
  const bool forward = has_depth && centre_in_last.z() > rig.baseline();
  const bool backward = has_depth && -centre_in_last.z() > rig.baseline();

  RotationHistogram histogram(settings_.orientation_bins);
  std::vector<std::size_t> added;
  int matches = 0;
  for (std::size_t i = 0; i < last.size(); ++i) {
    MapPoint* point = last.landmarks[i];
    if (point == nullptr || last.outliers[i] || point->is_bad() || point->descriptor().empty()) {
      continue;
    }
    const Eigen::Vector3d in_camera = pose_cw * point->position();
    if (in_camera.z() <= 0.0) {
      continue;
    }
    const Eigen::Vector2d pixel = rig.camera.project(in_camera);
    if (!in_image(features.grid.bounds(), pixel)) {
      continue;
    }
    const int last_octave = last.features().keypoints[i].octave;
    const float radius = radius_factor * static_cast<float>(features.pyramid.scale(last_octave));
    std::vector<std::size_t> candidates;
    if (forward) {
      candidates = features.grid.features_in_area(
          static_cast<float>(pixel.x()), static_cast<float>(pixel.y()), radius, last_octave, -1);
    } else if (backward) {
      candidates = features.grid.features_in_area(
          static_cast<float>(pixel.x()), static_cast<float>(pixel.y()), radius, 0, last_octave);
    } else {
      candidates = features.grid.features_in_area(static_cast<float>(pixel.x()),
                                                  static_cast<float>(pixel.y()), radius,
                                                  std::max(0, last_octave - 1), last_octave + 1);
    }
    const double u_right = pixel.x() - rig.bf / in_camera.z();
    int best_distance = kMaxDistance;
    int best_index = kNoMatch;
    for (const std::size_t j : candidates) {
      if (has_real_landmark(current.landmarks, j)) {
        continue;
      }
      const float measured_right = current.observations().u_right[j];
      if (measured_right > 0.0F && std::abs(u_right - measured_right) > radius) {
        continue;
      }
      const int distance = distance_to(*point, features, j);
      if (distance < best_distance) {
        best_distance = distance;
        best_index = static_cast<int>(j);
      }
    }
    if (best_index != kNoMatch && best_distance <= settings_.th_high) {
      const auto j = static_cast<std::size_t>(best_index);
      current.landmarks[j] = point;
      histogram.add(added.size(), last.features().keypoints[i].angle, features.keypoints[j].angle);
      added.push_back(j);
      ++matches;
    }
  }
  return apply_rotation_check(settings_, histogram, current.landmarks, added, matches);
}

int LandmarkMatcher::match_local_landmarks(Frame& current,
                                           const std::vector<LandmarkProjection>& visible,
                                           float radius_factor) const {
  const OrbFeatures& features = current.features();
  int matches = 0;
  for (const auto& projection : visible) {
    const MapPoint* point = projection.point;
    if (point->is_bad() || point->descriptor().empty()) {
      continue;
    }
    const int level = projection.predicted_octave;
    // Search wider when the landmark is seen obliquely (its appearance is less predictable).
    const float view_factor = projection.view_cosine > 0.998 ? 2.5F : 4.0F;
    const float radius =
        view_factor * radius_factor * static_cast<float>(features.pyramid.scale(level));
    const auto candidates = features.grid.features_in_area(static_cast<float>(projection.pixel.x()),
                                                           static_cast<float>(projection.pixel.y()),
                                                           radius, std::max(0, level - 1), level);
    int best_distance = kMaxDistance;
    int second_distance = kMaxDistance;
    int best_level = -1;
    int second_level = -1;
    int best_index = kNoMatch;
    for (const std::size_t j : candidates) {
      if (has_real_landmark(current.landmarks, j)) {
        continue;
      }
      const float measured_right = current.observations().u_right[j];
      if (measured_right > 0.0F && std::abs(projection.u_right - measured_right) > radius) {
        continue;
      }
      const int distance = distance_to(*point, features, j);
      if (distance < best_distance) {
        second_distance = best_distance;
        second_level = best_level;
        best_distance = distance;
        best_level = features.keypoints[j].octave;
        best_index = static_cast<int>(j);
      } else if (distance < second_distance) {
        second_distance = distance;
        second_level = features.keypoints[j].octave;
      }
    }
    if (best_index == kNoMatch || best_distance > settings_.th_high) {
      continue;
    }
    // Ambiguous only when the runner-up is at the same scale (ORB-SLAM's rule).
    if (best_level == second_level &&
        static_cast<float>(best_distance) >
            settings_.nn_ratio * static_cast<float>(second_distance)) {
      continue;
    }
    current.landmarks[static_cast<std::size_t>(best_index)] = projection.point;
    ++matches;
  }
  return matches;
}

int LandmarkMatcher::match_by_bow(const KeyFrame& keyframe, Frame& frame) const {
  const OrbFeatures& kf_features = keyframe.features();
  const OrbFeatures& features = frame.features();
  RotationHistogram histogram(settings_.orientation_bins);
  std::vector<std::size_t> added;
  int matches = 0;
  for_each_common_node(keyframe.observations().feature_vector, frame.observations().feature_vector,
                       [&](const std::vector<std::uint32_t>& kf_indices,
                           const std::vector<std::uint32_t>& frame_indices) {
                         for (const std::uint32_t i : kf_indices) {
                           MapPoint* point = keyframe.landmark(i);
                           if (point == nullptr || point->is_bad()) {
                             continue;
                           }
                           int best_distance = kMaxDistance;
                           int second_distance = kMaxDistance;
                           int best_index = kNoMatch;
                           for (const std::uint32_t j : frame_indices) {
                             if (frame.landmarks[j] != nullptr) {
                               continue;
                             }
                             const int distance = hamming_distance(kf_features.descriptor(i),
                                                                   features.descriptor(j));
                             if (distance < best_distance) {
                               second_distance = best_distance;
                               best_distance = distance;
                               best_index = static_cast<int>(j);
                             } else if (distance < second_distance) {
                               second_distance = distance;
                             }
                           }
                           if (best_index != kNoMatch && best_distance <= settings_.th_low &&
                               static_cast<float>(best_distance) <
                                   settings_.nn_ratio * static_cast<float>(second_distance)) {
                             const auto j = static_cast<std::size_t>(best_index);
                             frame.landmarks[j] = point;
                             histogram.add(added.size(), kf_features.keypoints[i].angle,
                                           features.keypoints[j].angle);
                             added.push_back(j);
                             ++matches;
                           }
                         }
                       });
  return apply_rotation_check(settings_, histogram, frame.landmarks, added, matches);
}

std::vector<MapPoint*> LandmarkMatcher::match_keyframes_by_bow(const KeyFrame& kf1,
                                                               const KeyFrame& kf2) const {
  const OrbFeatures& f1 = kf1.features();
  const OrbFeatures& f2 = kf2.features();
  std::vector<MapPoint*> matches(kf1.size(), nullptr);
  std::vector<bool> taken(kf2.size(), false);
  RotationHistogram histogram(settings_.orientation_bins);
  std::vector<std::size_t> added;
  for_each_common_node(
      kf1.observations().feature_vector, kf2.observations().feature_vector,
      [&](const std::vector<std::uint32_t>& indices1, const std::vector<std::uint32_t>& indices2) {
        for (const std::uint32_t i1 : indices1) {
          const MapPoint* point1 = kf1.landmark(i1);
          if (point1 == nullptr || point1->is_bad()) {
            continue;
          }
          int best_distance = kMaxDistance;
          int second_distance = kMaxDistance;
          int best_index = kNoMatch;
          for (const std::uint32_t i2 : indices2) {
            const MapPoint* point2 = kf2.landmark(i2);
            if (taken[i2] || point2 == nullptr || point2->is_bad()) {
              continue;
            }
            const int distance = hamming_distance(f1.descriptor(i1), f2.descriptor(i2));
            if (distance < best_distance) {
              second_distance = best_distance;
              best_distance = distance;
              best_index = static_cast<int>(i2);
            } else if (distance < second_distance) {
              second_distance = distance;
            }
          }
          if (best_index != kNoMatch && best_distance < settings_.th_low &&
              static_cast<float>(best_distance) <
                  settings_.nn_ratio * static_cast<float>(second_distance)) {
            const auto i2 = static_cast<std::size_t>(best_index);
            matches[i1] = kf2.landmark(i2);
            taken[i2] = true;
            histogram.add(added.size(), f1.keypoints[i1].angle, f2.keypoints[i2].angle);
            added.push_back(i1);
          }
        }
      });
  apply_rotation_check(settings_, histogram, matches, added, static_cast<int>(added.size()));
  return matches;
}

int LandmarkMatcher::match_keyframe_by_projection(Frame& frame, const KeyFrame& keyframe,
                                                  const std::set<MapPoint*>& already_found,
                                                  float radius, int max_distance) const {
  const SE3& pose_cw = *frame.pose();
  const CameraRig& rig = frame.rig();
  const OrbFeatures& features = frame.features();
  RotationHistogram histogram(settings_.orientation_bins);
  std::vector<std::size_t> added;
  int matches = 0;
  for (MapPoint* point : keyframe.landmarks()) {
    if (point == nullptr || point->is_bad() || already_found.contains(point) ||
        point->descriptor().empty()) {
      continue;
    }
    const auto projection = project_landmark(point, pose_cw, rig, features, kAnyViewAngle);
    if (!projection) {
      continue;
    }
    const Eigen::Vector2d& pixel = projection->pixel;
    const int level = projection->predicted_octave;
    const float r = radius * static_cast<float>(features.pyramid.scale(level));
    const auto candidates =
        features.grid.features_in_area(static_cast<float>(pixel.x()), static_cast<float>(pixel.y()),
                                       r, std::max(0, level - 1), level + 1);
    int best_distance = kMaxDistance;
    int best_index = kNoMatch;
    for (const std::size_t j : candidates) {
      if (frame.landmarks[j] != nullptr) {
        continue;
      }
      const int d = distance_to(*point, features, j);
      if (d < best_distance) {
        best_distance = d;
        best_index = static_cast<int>(j);
      }
    }
    if (best_index != kNoMatch && best_distance <= max_distance) {
      const auto j = static_cast<std::size_t>(best_index);
      frame.landmarks[j] = point;
      const auto kf_index = point->index_in(&keyframe);
      const float kf_angle = kf_index ? keyframe.features().keypoints[*kf_index].angle : 0.0F;
      histogram.add(added.size(), kf_angle, features.keypoints[j].angle);
      added.push_back(j);
      ++matches;
    }
  }
  return apply_rotation_check(settings_, histogram, frame.landmarks, added, matches);
}

std::vector<std::pair<std::size_t, std::size_t>> LandmarkMatcher::match_for_triangulation(
    const KeyFrame& kf1, const KeyFrame& kf2, const Eigen::Matrix3d& fundamental_21) const {
  const OrbFeatures& f1 = kf1.features();
  const OrbFeatures& f2 = kf2.features();
  const CameraRig& rig2 = kf2.rig();
  // Epipole: kf1's centre seen from kf2. Monocular matches too close to it carry no depth.
  const Eigen::Vector3d centre1_in_2 = kf2.pose() * kf1.camera_centre();
  const Eigen::Vector2d epipole = rig2.camera.project(centre1_in_2);

  std::vector<int> match_of_1(kf1.size(), kNoMatch);
  std::vector<bool> taken_2(kf2.size(), false);
  RotationHistogram histogram(settings_.orientation_bins);
  std::vector<std::size_t> added_1;

  for_each_common_node(
      kf1.observations().feature_vector, kf2.observations().feature_vector,
      [&](const std::vector<std::uint32_t>& indices1, const std::vector<std::uint32_t>& indices2) {
        for (const std::uint32_t i1 : indices1) {
          if (kf1.landmark(i1) != nullptr) {
            continue;
          }
          const bool depth1 = kf1.observations().u_right[i1] >= 0.0F;
          const cv::Point2f& p1 = f1.undistorted[i1];
          const Eigen::Vector3d line = fundamental_21 * Eigen::Vector3d(p1.x, p1.y, 1.0);
          const double line_norm2 = line.x() * line.x() + line.y() * line.y();
          if (line_norm2 <= 0.0) {
            continue;
          }
          int best_distance = settings_.th_low;
          int best_index = kNoMatch;
          for (const std::uint32_t i2 : indices2) {
            if (taken_2[i2] || kf2.landmark(i2) != nullptr) {
              continue;
            }
            const int distance = hamming_distance(f1.descriptor(i1), f2.descriptor(i2));
            if (distance > best_distance) {
              continue;
            }
            const cv::Point2f& p2 = f2.undistorted[i2];
            const int octave2 = f2.keypoints[i2].octave;
            const bool depth2 = kf2.observations().u_right[i2] >= 0.0F;
            if (!depth1 && !depth2) {
              const double dx = epipole.x() - p2.x;
              const double dy = epipole.y() - p2.y;
              if (dx * dx + dy * dy < 100.0 * f2.pyramid.scale(octave2)) {
                continue;
              }
            }
            // Squared distance of p2 to the epipolar line, within 3.84 sigma^2 (chi2, 1 dof).
            const double residual = line.x() * p2.x + line.y() * p2.y + line.z();
            if (residual * residual / line_norm2 >= 3.84 * f2.pyramid.sigma2(octave2)) {
              continue;
            }
            best_distance = distance;
            best_index = static_cast<int>(i2);
          }
          if (best_index != kNoMatch) {
            match_of_1[i1] = best_index;
            taken_2[static_cast<std::size_t>(best_index)] = true;
            histogram.add(added_1.size(), f1.keypoints[i1].angle,
                          f2.keypoints[static_cast<std::size_t>(best_index)].angle);
            added_1.push_back(i1);
          }
        }
      });

  std::vector<bool> keep(added_1.size(), true);
  if (settings_.check_orientation) {
    std::fill(keep.begin(), keep.end(), false);
    for (const std::size_t k : histogram.consistent(settings_.orientation_kept_bins,
                                                    settings_.orientation_min_bin_fraction)) {
      keep[k] = true;
    }
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t k = 0; k < added_1.size(); ++k) {
    if (keep[k]) {
      pairs.emplace_back(added_1[k], static_cast<std::size_t>(match_of_1[added_1[k]]));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

int LandmarkMatcher::fuse(KeyFrame& keyframe, const std::vector<MapPoint*>& points,
                          float radius_factor) const {
  const SE3& pose_cw = keyframe.pose();
  const CameraRig& rig = keyframe.rig();
  const OrbFeatures& features = keyframe.features();
  int fused = 0;
  for (MapPoint* point : points) {
    if (point == nullptr || point->is_bad() || point->is_observed_by(&keyframe) ||
        point->descriptor().empty()) {
      continue;
    }
    const auto projection = project_landmark(point, pose_cw, rig, features);
    if (!projection) {
      continue;
    }
    const Eigen::Vector2d& pixel = projection->pixel;
    const double u_right = projection->u_right;
    const int level = projection->predicted_octave;
    const float radius = radius_factor * static_cast<float>(features.pyramid.scale(level));
    const auto candidates = features.grid.features_in_area(static_cast<float>(pixel.x()),
                                                           static_cast<float>(pixel.y()), radius);
    int best_distance = kMaxDistance;
    int best_index = kNoMatch;
    for (const std::size_t j : candidates) {
      const int octave = features.keypoints[j].octave;
      if (octave < level - 1 || octave > level) {
        continue;
      }
      const double ex = pixel.x() - features.undistorted[j].x;
      const double ey = pixel.y() - features.undistorted[j].y;
      const double inverse_sigma2 = features.pyramid.inverse_sigma2(octave);
      const float measured_right = keyframe.observations().u_right[j];
      if (measured_right >= 0.0F) {
        const double er = u_right - measured_right;
        if ((ex * ex + ey * ey + er * er) * inverse_sigma2 > 7.8) {  // chi2, 3 dof, 95 %
          continue;
        }
      } else if ((ex * ex + ey * ey) * inverse_sigma2 > 5.99) {  // chi2, 2 dof, 95 %
        continue;
      }
      const int d = distance_to(*point, features, j);
      if (d < best_distance) {
        best_distance = d;
        best_index = static_cast<int>(j);
      }
    }
    if (best_index == kNoMatch || best_distance > settings_.th_low) {
      continue;
    }
    const auto j = static_cast<std::size_t>(best_index);
    MapPoint* existing = keyframe.landmark(j);
    if (existing != nullptr && !existing->is_bad()) {
      // Two landmarks for one physical point: keep the better-supported one.
      if (existing->observation_count() > point->observation_count()) {
        point->replace_with(existing);
      } else {
        existing->replace_with(point);
      }
    } else {
      point->add_observation(&keyframe, j);
      keyframe.set_landmark(j, point);
    }
    ++fused;
  }
  return fused;
}

int LandmarkMatcher::match_with_pose(const KeyFrame& keyframe, const SE3& pose_cw,
                                     const std::vector<MapPoint*>& points,
                                     std::vector<MapPoint*>& matches, float radius) const {
  const CameraRig& rig = keyframe.rig();
  const OrbFeatures& features = keyframe.features();
  const std::set<MapPoint*> already(matches.begin(), matches.end());
  int found = 0;
  for (MapPoint* point : points) {
    if (point == nullptr || point->is_bad() || already.contains(point) ||
        point->descriptor().empty()) {
      continue;
    }
    const auto projection = project_landmark(point, pose_cw, rig, features);
    if (!projection) {
      continue;
    }
    const Eigen::Vector2d& pixel = projection->pixel;
    const int level = projection->predicted_octave;
    const float r = radius * static_cast<float>(features.pyramid.scale(level));
    const auto candidates = features.grid.features_in_area(static_cast<float>(pixel.x()),
                                                           static_cast<float>(pixel.y()), r);
    int best_distance = kMaxDistance;
    int best_index = kNoMatch;
    for (const std::size_t j : candidates) {
      if (matches[j] != nullptr) {
        continue;
      }
      const int octave = features.keypoints[j].octave;
      if (octave < level - 1 || octave > level) {
        continue;
      }
      const int d = distance_to(*point, features, j);
      if (d < best_distance) {
        best_distance = d;
        best_index = static_cast<int>(j);
      }
    }
    if (best_index != kNoMatch && best_distance <= settings_.th_low) {
      matches[static_cast<std::size_t>(best_index)] = point;
      ++found;
    }
  }
  return found;
}

}  // namespace stillslam
