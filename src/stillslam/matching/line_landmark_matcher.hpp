#pragma once
// Line landmarks matched to a frame's segments by projection (YPL-SLAM section 3.4 against the
// map): each map line's endpoints are projected with the frame's predicted pose, the segments
// that agree with the prediction in orientation, distance and overlap (line_geometry_agrees,
// the checks frame-to-frame matching uses) are candidates, and LBD nearest neighbour with the
// ratio test decides. Each segment takes at most one line (the closer descriptor wins).
// The frustum test is the points' (in_image, matching/landmark_matcher.hpp).
#include <optional>
#include <vector>

#include "stillslam/features/line_settings.hpp"
#include "stillslam/map/frame.hpp"
#include "stillslam/map/map_line.hpp"

namespace stillslam {

// Where a line landmark falls in a frame: its endpoints projected (undistorted pixels).
struct LineProjection {
  MapLine* line = nullptr;
  Segment2d predicted;
};

// nullopt when an endpoint is behind the camera (nearer than 0.05 m) or neither endpoint nor
// the midpoint falls inside `bounds`.
[[nodiscard]] std::optional<LineProjection> project_line_landmark(MapLine* line, const SE3& pose_cw,
                                                                  const CameraRig& rig,
                                                                  const ImageBounds& bounds);

class LineLandmarkMatcher {
 public:
  explicit LineLandmarkMatcher(LineMatcherSettings settings = {}) : settings_(settings) {}

  // Matches `visible` into the segments of `frame` that have no line landmark with a keyframe
  // observation yet; writes frame.line_landmarks and returns the number of new matches.
  int match(Frame& frame, const std::vector<LineProjection>& visible) const;

  // The inlier line landmarks of `last` projected with `current`'s predicted pose and matched.
  int match_last_frame(Frame& current, const Frame& last) const;

 private:
  LineMatcherSettings settings_;
};

}  // namespace stillslam
