#pragma once
// The surface an object stands on, inside its box. A depth layer holds whatever lies in the
// object's depth band and touches it, and the floor at a person's feet does both: its depth
// is continuous with the feet. It is told from the person by geometry: it is a plane, and the
// person's torso (the middle of the box) is not on it. In a pinhole image a plane's inverse
// depth is affine in the pixel, w = 1/z = a u + b v + c (no intrinsics needed), so the plane is
// fitted by RANSAC (Fischler & Bolles 1981) to the layer's pixels in the lowest rows of the
// box, with the inlier band from the sensor's axial noise (camera/depth_noise.hpp), and kept
// when almost none of the box's core lies on it (a planar billboard of a person, or a close
// person's legs filling the rows, is the person: the core lies on that plane too).
#include <optional>

#include <opencv2/core.hpp>

namespace stillslam {

struct SupportPlaneSettings {
  // Pixels within this many standard deviations of the axial depth noise (at their depth) of
  // the plane are on it; 0 (the default) disables the test. Not on by default: with 3 (and
  // Dynamics.maskMarginBehindSigmas=3, Dynamics.regionOwnPoints=1) the dynaug close composite
  // lost recall (seed 0: 0.858 -> 0.819): a person close to the camera is nearly one plane
  // in the lowest rows (a billboard with relief) whose torso lies off it by more than the
  // noise, so his own body was taken for the support (frame 193: recall 0.98 -> 0.61).
  double sigmas = 0.0;
  // The plane, fitted in the lowest rows of the box (where the feet stand), must hold at least
  // this share of the layer's pixels there ...
  double min_inlier_share = 0.2;
  // ... and at most this share of the layer's pixels in the box's core (the torso).
  double max_core_share = 0.05;
  int iterations = 64;  // RANSAC draws (fixed seed: the same frame gives the same mask)
};

// Inverse depth of a plane over the box-local pixel grid.
struct InversePlane {
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;
  [[nodiscard]] double at(int u, int v) const { return a * u + b * v + c; }
};

// Whether inverse depth w of a reading at depth z (metres) lies on `plane` at (u, v).
[[nodiscard]] bool on_plane(const InversePlane& plane, int u, int v, float z, double sigmas);

// The support plane under the object whose layer is `mask` (box-local CV_8U, 255 = layer) in
// `depth_roi` (CV_32F metres of the box, 0 = no reading), fitted in the lowest
// `rows_fraction` of the box's rows, or nullopt when they show none. `core` is box-local.
[[nodiscard]] std::optional<InversePlane> find_support_plane(const cv::Mat& mask,
                                                             const cv::Mat& depth_roi,
                                                             const cv::Rect& core,
                                                             double rows_fraction,
                                                             const SupportPlaneSettings& settings);

// Clears the mask's pixels on `plane`.
void remove_plane_pixels(cv::Mat& mask, const cv::Mat& depth_roi, const InversePlane& plane,
                         double sigmas);

}  // namespace stillslam
