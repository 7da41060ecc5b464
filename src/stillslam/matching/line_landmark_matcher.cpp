#include "stillslam/matching/line_landmark_matcher.hpp"

#include <limits>

#include "stillslam/features/line_matcher.hpp"
#include "stillslam/features/orb_matcher.hpp"
#include "stillslam/matching/landmark_matcher.hpp"

namespace stillslam {
namespace {

// Endpoints nearer than this to the image plane project unstably (or behind the camera).
constexpr double kMinEndpointDepth = 0.05;

struct SegmentClaim {
  int distance = std::numeric_limits<int>::max();
  std::size_t projection = 0;
  bool claimed = false;
};

}  // namespace

std::optional<LineProjection> project_line_landmark(MapLine* line, const SE3& pose_cw,
                                                    const CameraRig& rig,
                                                    const ImageBounds& bounds) {
  const Eigen::Vector3d start = pose_cw * line->segment().start;
  const Eigen::Vector3d end = pose_cw * line->segment().end;
  if (start.z() < kMinEndpointDepth || end.z() < kMinEndpointDepth) {
    return std::nullopt;
  }
  LineProjection projection;
  projection.line = line;
  projection.predicted.start = rig.camera.project(start);
  projection.predicted.end = rig.camera.project(end);
  if (!in_image(bounds, projection.predicted.start) &&
      !in_image(bounds, projection.predicted.end) &&
      !in_image(bounds, projection.predicted.midpoint())) {
    return std::nullopt;
  }
  return projection;
}

int LineLandmarkMatcher::match(Frame& frame, const std::vector<LineProjection>& visible) const {
  const LineFeatures& features = frame.observations().lines.features;
  std::vector<SegmentClaim> claims(features.size());
  for (std::size_t p = 0; p < visible.size(); ++p) {
    const MapLine* line = visible[p].line;
    if (line->is_bad() || line->descriptor().empty()) {
      continue;
    }
    BestTwo candidates;
    for (std::size_t j = 0; j < features.size(); ++j) {
      const MapLine* existing = frame.line_landmarks[j];
      if ((existing != nullptr && existing->observation_count() > 0) ||
          !line_geometry_agrees(visible[p].predicted, features.segments[j], settings_)) {
        continue;
      }
      candidates.offer(
          hamming_distance(line->descriptor().ptr<std::uint8_t>(), features.descriptor(j)),
          static_cast<int>(j), features.keylines[j].octave);
    }
    if (candidates.best_index < 0 || candidates.best_distance > settings_.max_distance) {
      continue;
    }
    // Ambiguous only against a runner-up on the same octave (line_matcher.hpp says why).
    if (candidates.best_level == candidates.second_level &&
        !candidates.passes_ratio(settings_.nn_ratio)) {
      continue;
    }
    const int best_distance = candidates.best_distance;
    const auto best_index = static_cast<std::size_t>(candidates.best_index);
    SegmentClaim& claim = claims[best_index];
    if (!claim.claimed || best_distance < claim.distance) {
      claim = {best_distance, p, true};
    }
  }
  int matches = 0;
  for (std::size_t j = 0; j < claims.size(); ++j) {
    if (claims[j].claimed) {
      frame.line_landmarks[j] = visible[claims[j].projection].line;
      ++matches;
    }
  }
  return matches;
}

int LineLandmarkMatcher::match_last_frame(Frame& current, const Frame& last) const {
  std::vector<LineProjection> visible;
  for (std::size_t i = 0; i < last.line_landmarks.size(); ++i) {
    MapLine* line = last.line_landmarks[i];
    if (line == nullptr || last.line_outliers[i] || line->is_bad()) {
      continue;
    }
    if (auto projection = project_line_landmark(line, *current.pose(), current.rig(),
                                                current.features().grid.bounds())) {
      visible.push_back(*projection);
    }
  }
  return visible.empty() ? 0 : match(current, visible);
}

}  // namespace stillslam
