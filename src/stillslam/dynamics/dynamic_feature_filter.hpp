#pragma once
// Which keypoints of a frame lie on moving objects, by the strategy the settings choose. The
// strategies differ in how they use the regions and the epipolar test:
//
//  yolov7_epipolar  a point in the box of a dynamic or potentially dynamic class is dynamic when
//                   its epipolar distance exceeds ε (and, in a dynamic class's box, when it has
//                   no reliable correspondence to test); every other point is kept.
//  ypl              dynamic regions lose their epipolar outliers (their static points are kept);
//                   a potentially dynamic region is moving by eq. 4 and then loses all points.
//  mobility         points inside masks are dynamic when their class's mobility exceeds the
//                   adaptive m_th (eq. 1).
//  combined         masks of dynamic classes, and of potentially dynamic regions that eq. 4
//                   finds moving, by eq. 1 with the adaptive m_th. The epipolar test judges the
//                   potentially dynamic regions only: beside a person inside the box is
//                   background by the mask, and flow there fails at the moving silhouette
//                   (measured on dynaug: the box test's rejections were mostly still points).
//
// Points that no region covers are always kept: the pose optimiser's robust kernel and the
// map's culling handle what detection misses.
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/dynamics/dynamics_settings.hpp"
#include "stillslam/dynamics/epipolar_check.hpp"
#include "stillslam/dynamics/semantic_regions.hpp"
#include "stillslam/features/orb_extractor.hpp"

namespace stillslam {

struct DynamicClassification {
  std::vector<bool> dynamic;         // per keypoint
  std::vector<bool> region_moving;   // per region: judged moving in this frame
  bool dynamic_frame = false;        // eq. 3
  bool filtering_abandoned = false;  // eq. 1's m_th reached 1 (mobility and combined)

  [[nodiscard]] int dynamic_count() const;
};

class DynamicFeatureFilter {
 public:
  DynamicFeatureFilter(DynamicsSettings settings, PinholeCamera camera);

  // `grey` is the image the features come from; it is remembered for the next frame's
  // epipolar test, so frames must come in order. `depth` (CV_32F metres, optional) lets a
  // keypoint within the mask margin that lies behind the mask stay (see
  // DynamicsSettings::margin_behind_sigmas).
  DynamicClassification classify(const cv::Mat& grey, const OrbFeatures& features,
                                 const std::vector<SemanticRegion>& regions,
                                 const cv::Mat& depth = {});

 private:
  DynamicsSettings settings_;
  EpipolarCheck epipolar_;
};

}  // namespace stillslam
