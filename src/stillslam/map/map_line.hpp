#pragma once
// A 3-D line landmark (YPL-SLAM section 3.5), the second landmark kind beside MapPoint: the
// infinite line in Plücker coordinates (eq 5), which the optimisers constrain, plus endpoints
// for display and culling; what every landmark keeps (observations, here by segment index; the
// most representative LBD descriptor; visibility statistics) is Landmark's. Thread safety: as
// MapPoint (the owning Map's mutex; atomic visibility counters).
#include <cstdint>

#include "stillslam/geometry/plucker_line.hpp"
#include "stillslam/map/landmark.hpp"

namespace stillslam {

class MapLine : public Landmark {
 public:
  MapLine(std::uint64_t id, const LineSegment3d& segment_world, KeyFrame* reference,
          std::uint64_t created_in_frame);

  // World frame. The Plücker line is the one through the endpoints (kept together).
  [[nodiscard]] const LineSegment3d& segment() const { return segment_; }
  [[nodiscard]] const PluckerLine& line() const { return line_; }
  void set_segment(const LineSegment3d& segment_world);
  // An optimiser moved the infinite line: the endpoints follow it (each to its closest point on
  // the new line), so display and culling see the segment where the line now is.
  void set_line(const PluckerLine& line_world);

  // --- observations ------------------------------------------------------------------------
  // Two per keyframe, as ORB-SLAM counts a keypoint with depth: a segment gives two endpoint
  // distances, and line landmarks are made from depth. Culling compares this with the same
  // thresholds as for points.
  [[nodiscard]] int observation_count() const { return 2 * static_cast<int>(observations_.size()); }
  void add_observation(KeyFrame* keyframe, std::size_t segment);
  // Forgets the keyframe; the line turns bad when no keyframe observes it any more.
  void erase_observation(KeyFrame* keyframe);
  // The observation descriptor (LBD) with the least median Hamming distance to the others.
  void compute_distinctive_descriptor();

  void set_bad();

 private:
  LineSegment3d segment_;
  PluckerLine line_;
};

}  // namespace stillslam
