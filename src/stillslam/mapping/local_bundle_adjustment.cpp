#include "stillslam/mapping/local_bundle_adjustment.hpp"

#include "stillslam/optimize/line_reprojection_cost.hpp"

namespace stillslam {
namespace {

// The problem's landmarks and observations of one kind.
std::vector<BundlePoint>& entries(BundleProblem& problem, const MapPoint* /*kind*/) {
  return problem.points;
}
std::vector<BundleLine>& entries(BundleProblem& problem, const MapLine* /*kind*/) {
  return problem.lines;
}
std::vector<BundleObservation>& observations_of(BundleProblem& problem, const MapPoint*) {
  return problem.observations;
}
std::vector<BundleLineObservation>& observations_of(BundleProblem& problem, const MapLine*) {
  return problem.line_observations;
}
BundlePoint entry(const MapPoint& point) {
  return {point.id(), point.position(), false};
}
BundleLine entry(const MapLine& line) {
  return {line.id(), line.line(), false};
}

std::optional<BundleObservation> observation_of(const KeyFrame& keyframe, std::size_t index,
                                                std::size_t keyframe_index,
                                                const MapPoint* /*kind*/, std::size_t point_index) {
  return bundle_observation(keyframe, index, keyframe_index, point_index);
}
std::optional<BundleLineObservation> observation_of(const KeyFrame& keyframe, std::size_t index,
                                                    std::size_t keyframe_index, const MapLine* kind,
                                                    std::size_t line_index) {
  return bundle_observation(keyframe, index, keyframe_index, kind, line_index);
}

// The keyframe no longer observes the landmark (an outlier observation), on both sides.
void forget_observation(KeyFrame* observer, MapPoint* point) {
  observer->erase_landmark(point);
  point->erase_observation(observer);
}
void forget_observation(KeyFrame* observer, MapLine* line) {
  if (const auto index = line->index_in(observer)) {
    observer->erase_line_landmark(*index);
  }
  line->erase_observation(observer);
}

struct Window {
  BundleProblem problem;
  std::vector<KeyFrame*> keyframes;
  std::vector<MapPoint*> points;
  std::vector<MapLine*> lines;
  std::vector<std::pair<KeyFrame*, MapPoint*>> observation_owner;
  std::vector<std::pair<KeyFrame*, MapLine*>> line_observation_owner;
};

// The not-yet-collected landmarks of a local keyframe, marked.
template <typename Landmark>
void collect_local(const std::vector<Landmark*>& source, std::uint64_t mark,
                   std::vector<Landmark*>& out) {
  for (Landmark* landmark : source) {
    if (landmark != nullptr && !landmark->is_bad() && landmark->local_ba_for_keyframe != mark) {
      landmark->local_ba_for_keyframe = mark;
      out.push_back(landmark);
    }
  }
}

// Keyframes that see local landmarks but are not local keep the gauge and the scale fixed.
template <typename Landmark>
void add_fixed_observers(const std::vector<Landmark*>& landmarks, std::uint64_t mark,
                         std::unordered_map<const KeyFrame*, std::size_t>& keyframe_index,
                         Window& window) {
  for (const Landmark* landmark : landmarks) {
    for (const auto& [observer, index] : landmark->observations()) {
      if (!observer->is_bad() && observer->local_ba_for_keyframe != mark &&
          observer->fixed_ba_for_keyframe != mark) {
        observer->fixed_ba_for_keyframe = mark;
        keyframe_index[observer] = window.problem.keyframes.size();
        window.problem.keyframes.push_back({observer->id(), observer->pose(), true});
        window.keyframes.push_back(observer);
      }
    }
  }
}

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
    collect_local(kf->landmarks(), mark, window.points);
    collect_local(kf->line_landmarks(), mark, window.lines);
  }
  add_fixed_observers(window.points, mark, keyframe_index, window);
  add_fixed_observers(window.lines, mark, keyframe_index, window);
  for (MapPoint* point : window.points) {
    add_landmark_to_problem(point, keyframe_index, window.problem, &window.observation_owner);
  }
  for (MapLine* line : window.lines) {
    add_landmark_to_problem(line, keyframe_index, window.problem, &window.line_observation_owner);
  }
  return window;
}

template <typename Landmark>
std::size_t remove_outliers(const std::vector<std::size_t>& outliers,
                            const std::vector<std::pair<KeyFrame*, Landmark*>>& owners) {
  std::size_t removed = 0;
  for (const std::size_t o : outliers) {
    auto [observer, landmark] = owners[o];
    if (landmark->is_bad() || observer->is_bad()) {
      continue;
    }
    forget_observation(observer, landmark);
    ++removed;
  }
  return removed;
}

template <typename Landmark, typename Solved>
void write_landmarks(Map& map, const std::vector<Landmark*>& landmarks,
                     const std::vector<Solved>& solved) {
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    Landmark* landmark = landmarks[i];
    if (!landmark->is_bad()) {
      apply_solution(*landmark, solved[i]);
    } else {
      map.erase(landmark);
    }
  }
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
  observation.measurement.weight *= keyframe.term_weights().point;
  return observation;
}

std::optional<BundleLineObservation> bundle_observation(const KeyFrame& keyframe, std::size_t index,
                                                        std::size_t keyframe_index,
                                                        const MapLine* /*kind*/,
                                                        std::size_t line_index) {
  const double weight = keyframe.term_weights().line;
  if (!(weight > 0.0)) {
    return std::nullopt;
  }
  BundleLineObservation observation;
  observation.keyframe_index = keyframe_index;
  observation.line_index = line_index;
  observation.measurement = segment_measurement(keyframe.observations().lines.features, index);
  observation.measurement.weight = weight;
  return observation;
}

void apply_solution(MapPoint& point, const BundlePoint& solved) {
  point.set_position(solved.position_world);
  point.update_normal_and_depth();
}

void apply_solution(MapLine& line, const BundleLine& solved) {
  line.set_line(solved.line_world);  // endpoints re-fitted onto the moved line
}

template <typename Landmark>
void add_landmark_to_problem(Landmark* landmark,
                             const std::unordered_map<const KeyFrame*, std::size_t>& keyframe_index,
                             BundleProblem& problem,
                             std::vector<std::pair<KeyFrame*, Landmark*>>* owners) {
  auto& landmarks = entries(problem, landmark);
  const std::size_t landmark_index = landmarks.size();
  landmarks.push_back(entry(*landmark));
  auto& observations = observations_of(problem, landmark);
  for (const auto& [observer, index] : landmark->observations()) {
    const auto it = keyframe_index.find(observer);
    if (it == keyframe_index.end() || observer->is_bad()) {
      continue;
    }
    if (auto observation = observation_of(*observer, index, it->second, landmark, landmark_index)) {
      observations.push_back(*observation);
      if (owners != nullptr) {
        owners->emplace_back(observer, landmark);
      }
    }
  }
}

template void add_landmark_to_problem(MapPoint*,
                                      const std::unordered_map<const KeyFrame*, std::size_t>&,
                                      BundleProblem&,
                                      std::vector<std::pair<KeyFrame*, MapPoint*>>*);
template void add_landmark_to_problem(MapLine*,
                                      const std::unordered_map<const KeyFrame*, std::size_t>&,
                                      BundleProblem&, std::vector<std::pair<KeyFrame*, MapLine*>>*);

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
  report.lines = window.lines.size();
  report.observations =
      window.problem.observations.size() + window.problem.line_observations.size();
  for (const auto& kf : window.problem.keyframes) {
    report.fixed_keyframes += kf.fixed ? 1 : 0;
  }
  if (report.observations == 0) {
    return report;
  }
  BundleAdjustmentOptions options = settings.local_ba;
  options.stop_flag = stop_flag;
  const BundleAdjustmentResult result = bundle_adjust(window.problem, options);
  report.aborted = result.aborted;

  const auto lock = map.write_lock();
  report.outliers_removed =
      remove_outliers(result.outlier_observations, window.observation_owner) +
      remove_outliers(result.outlier_line_observations, window.line_observation_owner);
  for (std::size_t k = 0; k < window.keyframes.size(); ++k) {
    if (!window.problem.keyframes[k].fixed && !window.keyframes[k]->is_bad()) {
      window.keyframes[k]->set_pose(window.problem.keyframes[k].T_camera_world);
    }
  }
  write_landmarks(map, window.points, window.problem.points);
  write_landmarks(map, window.lines, window.problem.lines);
  return report;
}

}  // namespace stillslam
