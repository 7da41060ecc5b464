#include "stillslam/mapping/local_bundle_adjustment.hpp"

#include <unordered_map>

namespace stillslam {
namespace {

struct Window {
  BundleProblem problem;
  std::vector<KeyFrame*> keyframes;
  std::vector<MapPoint*> points;
  std::vector<std::pair<KeyFrame*, MapPoint*>> observation_owner;
};

Window build_window(KeyFrame& keyframe) {
  Window window;
  window.problem.camera = keyframe.rig().camera;
  window.problem.bf = keyframe.rig().bf;
  const std::uint64_t mark = keyframe.id();
  std::unordered_map<const KeyFrame*, std::size_t> keyframe_index;

  std::vector<KeyFrame*> local{&keyframe};
  keyframe.local_ba_for_keyframe = mark;
  for (KeyFrame* neighbour : keyframe.covisibles()) {
    if (!neighbour->is_bad() && neighbour->local_ba_for_keyframe != mark) {
      neighbour->local_ba_for_keyframe = mark;
      local.push_back(neighbour);
    }
  }
  for (KeyFrame* kf : local) {
    keyframe_index[kf] = window.problem.keyframes.size();
    window.problem.keyframes.push_back({kf->id(), kf->pose(), kf->anchors_map()});
    window.keyframes.push_back(kf);
    for (MapPoint* point : kf->landmarks()) {
      if (point != nullptr && !point->is_bad() && point->local_ba_for_keyframe != mark) {
        point->local_ba_for_keyframe = mark;
        window.points.push_back(point);
      }
    }
  }
  // Keyframes that see local landmarks but are not local keep the gauge and the scale fixed.
  for (MapPoint* point : window.points) {
    for (const auto& [observer, index] : point->observations()) {
      if (!observer->is_bad() && observer->local_ba_for_keyframe != mark &&
          observer->fixed_ba_for_keyframe != mark) {
        observer->fixed_ba_for_keyframe = mark;
        keyframe_index[observer] = window.problem.keyframes.size();
        window.problem.keyframes.push_back({observer->id(), observer->pose(), true});
        window.keyframes.push_back(observer);
      }
    }
  }
  for (std::size_t p = 0; p < window.points.size(); ++p) {
    MapPoint* point = window.points[p];
    window.problem.points.push_back({point->id(), point->position(), false});
    for (const auto& [observer, index] : point->observations()) {
      const auto it = keyframe_index.find(observer);
      if (it == keyframe_index.end() || observer->is_bad()) {
        continue;
      }
      window.problem.observations.push_back(bundle_observation(*observer, index, it->second, p));
      window.observation_owner.emplace_back(observer, point);
    }
  }
  return window;
}

}  // namespace

BundleObservation bundle_observation(const KeyFrame& keyframe, std::size_t index,
                                     std::size_t keyframe_index, std::size_t point_index) {
  const auto& features = keyframe.features();
  BundleObservation observation;
  observation.keyframe_index = keyframe_index;
  observation.point_index = point_index;
  observation.measurement.pixel = {features.undistorted[index].x, features.undistorted[index].y};
  const float u_right = keyframe.observations().u_right[index];
  if (u_right >= 0.0F) {
    observation.measurement.u_right = u_right;
  }
  observation.measurement.inv_sigma2 =
      features.pyramid.inverse_sigma2(features.keypoints[index].octave);
  return observation;
}

LocalBundleAdjustmentReport adjust_local_window(Map& map, KeyFrame& keyframe,
                                                const MappingSettings& settings,
                                                const std::atomic<bool>* stop_flag) {
  LocalBundleAdjustmentReport report;
  Window window;
  {
    const auto lock = map.read_lock();
    window = build_window(keyframe);
  }
  report.keyframes = window.keyframes.size();
  report.points = window.points.size();
  report.observations = window.problem.observations.size();
  for (const auto& kf : window.problem.keyframes) {
    report.fixed_keyframes += kf.fixed ? 1 : 0;
  }
  if (window.problem.observations.empty()) {
    return report;
  }
  BundleAdjustmentOptions options = settings.local_ba;
  options.stop_flag = stop_flag;
  const BundleAdjustmentResult result = bundle_adjust(window.problem, options);
  report.aborted = result.aborted;

  const auto lock = map.write_lock();
  for (const std::size_t o : result.outlier_observations) {
    auto [observer, point] = window.observation_owner[o];
    if (point->is_bad() || observer->is_bad()) {
      continue;
    }
    observer->erase_landmark(point);
    point->erase_observation(observer);
    ++report.outliers_removed;
  }
  for (std::size_t k = 0; k < window.keyframes.size(); ++k) {
    if (!window.problem.keyframes[k].fixed && !window.keyframes[k]->is_bad()) {
      window.keyframes[k]->set_pose(window.problem.keyframes[k].T_camera_world);
    }
  }
  for (std::size_t p = 0; p < window.points.size(); ++p) {
    MapPoint* point = window.points[p];
    if (!point->is_bad()) {
      point->set_position(window.problem.points[p].position_world);
      point->update_normal_and_depth();
    } else {
      map.erase_point(point);
    }
  }
  return report;
}

}  // namespace stillslam
