#pragma once
// What moved, by the keyframes' own evidence and independent of any detector: a depth reading
// of keyframe A puts a surface at world point X. If keyframe B, looking along a ray through X,
// reads depth clearly behind X, B saw through the place where A saw something: the space was
// empty when B looked, so what A saw there was transient (a person who walked on). This is the
// visibility (free-space) violation of map cleaning after the fact, as in Removert (Kim & Kim,
// IROS 2020: a map point is removed when a scan's range image sees past it) and the free-space
// carving of volumetric fusion (Curless & Levoy 1996; KinectFusion), here tested per reading
// across keyframes before fusion, so the transient readings never enter the TSDF or the OctoMap.
// What keeps static surfaces from being carved: a reading must be seen through by at least
// min_views keyframes; "behind" must exceed a margin plus noise_sigmas axial depth-noise sigmas;
// and the witness's nearest reading within window_px is the one compared, so projecting a few
// pixels across an occlusion edge does not count.
#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/dense/dense_settings.hpp"
#include "stillslam/geometry/se3.hpp"

namespace stillslam {

class FreeSpaceCheck {
 public:
  FreeSpaceCheck(const FreeSpaceSettings& settings, const PinholeCamera& camera);

  // Keyframe number views() (its index in later calls): all of its depth (CV_32FC1, metres, 0 =
  // no reading; masks not applied: a masked person in B only occludes, never sees through) at
  // its pose. Kept as the nearest reading within window_px, every pixel_step-th pixel, in mm.
  void add_view(const cv::Mat& depth, const SE3& camera_to_world);
  [[nodiscard]] std::size_t views() const { return views_.size(); }

  // CV_8UC1 of depth's size, 255 at the readings of `depth` (view `view`'s depth as it would be
  // fused, CV_32FC1, 0 = left out) that at least min_views witnesses see through. Checked on the
  // pixel_step grid; specks under 3 x 3 grid pixels are dropped (one noisy reading is not a
  // moving object), each flagged grid pixel covers its pixel_step x pixel_step block.
  [[nodiscard]] cv::Mat transient_mask(std::size_t view, const cv::Mat& depth) const;

  // The other views `view` is checked against: at most max_witnesses, those in whose image the
  // largest share (at least min_overlap) of a sparse sample of its readings falls, best first
  // (ties: the earlier view).
  [[nodiscard]] std::vector<std::size_t> witnesses(std::size_t view, const cv::Mat& depth) const;

 private:
  struct View {
    cv::Mat nearest_mm;  // CV_16UC1, (rows / step) x (cols / step), 0 = no reading
    SE3 camera_to_world;
    SE3 world_to_camera;
  };

  // Whether `witness` reads depth clearly behind `world` along its ray (no reading, outside its
  // image or behind it: no evidence).
  [[nodiscard]] bool sees_through(const View& witness, const Eigen::Vector3d& world) const;

  FreeSpaceSettings settings_;
  PinholeCamera camera_;
  std::vector<View> views_;
};

}  // namespace stillslam
