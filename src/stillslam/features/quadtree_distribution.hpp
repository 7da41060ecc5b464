#pragma once
// Spatial thinning of FAST corners with a quadtree (ORB-SLAM's DistributeOctTree behaviour):
// nodes are split into quadrants until there are about `target` non-empty nodes, then each node
// keeps its strongest corner. Textured areas cannot crowd out the rest of the image that way.
#include <vector>

#include <opencv2/core.hpp>

namespace stillslam {

// `area`: the region the corners were detected in (same coordinates as the keypoints). Returns at
// exactly min(target, keypoints.size()) keypoints unless the corners cannot be separated any
// further (coincident positions): the last split that would overshoot the target keeps only its
// strongest quadrants. The order of the result is deterministic (node order).
[[nodiscard]] std::vector<cv::KeyPoint> distribute_quadtree(std::vector<cv::KeyPoint> keypoints,
                                                            const cv::Rect2f& area, int target);

}  // namespace stillslam
