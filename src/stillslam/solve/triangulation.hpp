#pragma once
// Two-view linear triangulation with ORB-SLAM's acceptance checks (LocalMapping::
// CreateNewMapPoints): enough parallax, positive depth in both views, reprojection inside the
// chi-square gate in both views, and distances to the two centres consistent with the octaves the
// keypoint was detected at. Each rejection says why, for tests and run statistics.
#include <optional>
#include <string_view>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"

namespace stillslam::solve {

struct TriangulationSettings {
  // Rays closer than ~1.15 degrees (cos 0.9998) give depth dominated by pixel noise.
  double max_parallax_cosine = 0.9998;
  // chi-square, 2 degrees of freedom, 95 %: squared reprojection error / sigma^2 must stay below.
  double reprojection_chi2 = 5.991;
  // ORB-SLAM's ratioFactor = 1.5 * scale factor: allowed slack between the distance ratio and the
  // octave scale ratio of the two keypoints.
  double scale_consistency_factor = 1.5 * 1.2;
  bool check_scale_consistency = true;
};

// One view of the point: where the camera is, the undistorted pixel, and the keypoint's octave.
struct TriangulationView {
  SE3 T_camera_world;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double octave_scale = 1.0;  // scale_factor^octave
  double sigma2 = 1.0;        // variance of the pixel position, octave_scale^2 in ORB-SLAM
};

enum class TriangulationRejection {
  accepted,
  insufficient_parallax,  // rays (nearly) parallel or diverging: cos >= max or <= 0
  degenerate,             // the DLT solution is at infinity (homogeneous w ~ 0) or not finite
  behind_first_camera,
  behind_second_camera,
  reprojection_first,  // chi-square gate failed in the first view
  reprojection_second,
  scale_inconsistent,  // distance ratio contradicts the octave ratio
};

std::string_view rejection_name(TriangulationRejection reason);

struct TriangulationResult {
  std::optional<Eigen::Vector3d> point_world;  // set exactly when reason == accepted
  TriangulationRejection reason = TriangulationRejection::degenerate;
  double parallax_cosine = 1.0;  // cosine between the two viewing rays (computed first)

  [[nodiscard]] bool accepted() const { return point_world.has_value(); }
};

// Linear (DLT) triangulation, Hartley & Zisserman sec. 12.2: the point X whose projections best
// satisfy x cross (P X) = 0 in both views, as the right singular vector of the 4x4 system built
// in normalised image coordinates. Returns nullopt when the solution is at infinity.
std::optional<Eigen::Vector3d> triangulate_linear(const PinholeCamera& camera_first,
                                                  const TriangulationView& first,
                                                  const PinholeCamera& camera_second,
                                                  const TriangulationView& second);

// triangulate_linear followed by ORB-SLAM's checks, in ORB-SLAM's order.
TriangulationResult triangulate_checked(const PinholeCamera& camera_first,
                                        const TriangulationView& first,
                                        const PinholeCamera& camera_second,
                                        const TriangulationView& second,
                                        const TriangulationSettings& settings = {});

}  // namespace stillslam::solve
