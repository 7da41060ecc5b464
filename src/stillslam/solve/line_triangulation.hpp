#pragma once
// 3-D line segments from image segments (YPL-SLAM section 3.5 needs lines in the map): from one
// RGB-D view, by back-projecting depth samples along the segment and fitting a line robustly
// (RANSAC, then least squares on the inliers), and from two views, by intersecting the planes
// that each view's image line spans with its camera centre. Both keep endpoints: the points of
// the 3-D line closest to the viewing rays of the measured endpoints.
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/features/line_extractor.hpp"
#include "stillslam/geometry/plucker_line.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/solve/ransac_sampling.hpp"

namespace stillslam::solve {

struct LineFromDepthSettings {
  double sample_step = 2.0;  // pixels between depth samples along the segment
  double min_depth = 0.1;    // metres; readings outside [min, max] are ignored
  double max_depth = 6.0;
  // A sample is an inlier within a + b z^2 metres of the line: Kinect-class depth noise grows
  // with the square of the depth (sigma ~ 1.5e-3 z^2, Khoshelham & Elberink 2012), and at an
  // occlusion edge the wrong side is tens of centimetres away. 1 cm + 1 cm z^2: 2 cm at 1 m,
  // 5 cm at 2 m.
  double inlier_base = 0.01;
  double inlier_per_depth2 = 0.01;
  int min_inliers = 8;
  double min_inlier_fraction = 0.6;  // of the samples with a valid depth
  // Two-point samples: at most this many, and no more than the adaptive count for the inlier
  // ratio seen so far at `probability` (required_ransac_iterations): 3 at 90 % inliers, 11 at
  // 60 %; the cap is far more than 0.99 needs at 60 %.
  int ransac_iterations = 60;
  double probability = 0.99;
  std::uint32_t seed = kDefaultRansacSeed;
  // The viewing ray of an endpoint must meet the fitted line at more than this angle (degrees);
  // otherwise the endpoint's position along the line is unconstrained.
  double min_ray_angle_deg = 5.0;
};

struct LineFromDepth {
  LineSegment3d segment;  // camera frame
  int samples = 0;        // samples with a valid depth
  int inliers = 0;
};

// `segment`: undistorted pixels; `depth`: CV_32F metres on the same pixel grid, 0 = no reading.
[[nodiscard]] std::optional<LineFromDepth> line_from_depth(
    const Segment2d& segment, const cv::Mat& depth, const PinholeCamera& camera,
    const LineFromDepthSettings& settings = {});

struct LineTriangulationSettings {
  // The two back-projected planes must meet at more than this angle (degrees): below it the
  // intersection (and its depth) is dominated by pixel noise.
  double min_plane_angle_deg = 2.0;
  double min_ray_angle_deg = 5.0;  // as in LineFromDepthSettings
};

// Two-view triangulation: the world line common to the plane through camera 1's centre and its
// image line and the plane through camera 2's centre and its image line; endpoints from view 1.
// nullopt when the planes are (nearly) parallel or an endpoint is behind either camera.
[[nodiscard]] std::optional<LineSegment3d> triangulate_line(
    const PinholeCamera& camera, const SE3& T_camera1_world, const Segment2d& segment1,
    const SE3& T_camera2_world, const Segment2d& segment2,
    const LineTriangulationSettings& settings = {});

// The point of `line` closest to the ray from the origin along `ray` (both in one frame);
// nullopt when they meet at less than min_angle_deg.
[[nodiscard]] std::optional<Eigen::Vector3d> closest_point_to_ray(const PluckerLine& line,
                                                                  const Eigen::Vector3d& ray,
                                                                  double min_angle_deg);

}  // namespace stillslam::solve
