#pragma once
// Matching of line segments between two frames (YPL-SLAM section 3.4): LBD Hamming nearest
// neighbour among the segments that pass the geometric checks (orientation, perpendicular
// distance, overlap), accepted by the ratio test; each segment of the second frame goes to at
// most one of the first (the closer descriptor wins).
//
// It lives in features/ beside orb_matcher: it matches features to features by descriptor, with
// no map involved. Matching line landmarks by projection (matching/) will predict a segment and
// then call the same checks, line_geometry_agrees, on the prediction.
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/features/line_extractor.hpp"
#include "stillslam/features/line_settings.hpp"

namespace stillslam {

// Smallest angle between the two segments' directions, undirected, in [0, pi/2] radians.
[[nodiscard]] double line_angle_difference(const Segment2d& a, const Segment2d& b);

// Length of b's projection onto a's direction that falls within a, over the shorter segment's
// length: 1 when one contains the other, 0 when they do not overlap along a.
[[nodiscard]] double line_overlap(const Segment2d& a, const Segment2d& b);

// The geometric checks of the matcher: orientation, perpendicular distance of b's midpoint to
// a's line, and overlap.
[[nodiscard]] bool line_geometry_agrees(const Segment2d& a, const Segment2d& b,
                                        const LineMatcherSettings& settings);

// For each query segment, the train segment it matches (DMatch: queryIdx, trainIdx, Hamming
// distance), sorted by queryIdx. The ratio test compares the best with the second best on the
// same LSD octave only (as ORB-SLAM does for keypoints): LSD finds a strong edge again on the
// next octave, and that twin is a second view of the same edge, not an ambiguity.
[[nodiscard]] std::vector<cv::DMatch> match_lines(const LineFeatures& query,
                                                  const LineFeatures& train,
                                                  const LineMatcherSettings& settings = {});

}  // namespace stillslam
