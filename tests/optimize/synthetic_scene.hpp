#pragma once
// Synthetic scenes for the optimiser tests and benchmarks: a camera sliding sideways past a box of
// points, with noisy keypoint measurements whose noise matches their inv_sigma2 (sigma =
// 1.2^octave pixels), so whitened residuals of the true geometry are standard normal.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/plucker_line.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/geometry/so3.hpp"
#include "stillslam/optimize/bundle_adjuster.hpp"
#include "stillslam/optimize/line_reprojection_cost.hpp"
#include "stillslam/optimize/reprojection.hpp"

namespace stillslam::test {

inline PinholeCamera synthetic_camera() {
  return {525.0, 525.0, 319.5, 239.5, 640, 480};
}
inline constexpr double kSyntheticBf = 40.0;  // TUM RGB-D's Camera.bf
inline constexpr double kScaleFactor = 1.2;

inline Eigen::Vector3d gaussian_vector(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> normal(0.0, sigma);
  return {normal(rng), normal(rng), normal(rng)};
}

// exp(noise) * pose with the given standard deviations per axis (metres, radians).
inline SE3 perturb(const SE3& pose, double translation_sigma, double rotation_sigma,
                   std::mt19937& rng) {
  Vector6d xi;
  xi.head<3>() = gaussian_vector(rng, translation_sigma);
  xi.tail<3>() = gaussian_vector(rng, rotation_sigma);
  return SE3::exp(xi) * pose;
}

// Keyframe k: T_camera_world of a camera at x = k * spacing (with a little wobble in y and z)
// looking at `target`, so that the views converge on the scene as a real camera sweep does.
inline SE3 synthetic_keyframe_pose(int k, double spacing,
                                   const Eigen::Vector3d& target = {0.0, 0.0, 3.0}) {
  const Eigen::Vector3d position(k * spacing, 0.05 * std::sin(k), 0.1 * std::cos(0.7 * k));
  const Eigen::Vector3d z = (target - position).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized();  // image y is down
  Eigen::Matrix3d R_world_camera;
  R_world_camera << x, z.cross(x), z;
  const SE3 T_world_camera(R_world_camera, position);
  return T_world_camera.inverse();
}

// A point in front of the keyframes, in the box they all look at.
inline Eigen::Vector3d synthetic_point(std::mt19937& rng, double x_min, double x_max) {
  std::uniform_real_distribution<double> x(x_min, x_max);
  std::uniform_real_distribution<double> y(-1.2, 1.2);
  std::uniform_real_distribution<double> z(1.2, 3.5);
  return {x(rng), y(rng), z(rng)};
}

// Noisy measurement of point_world seen from T_camera_world, or nullopt when it falls outside
// the image. Stereo-like when `stereo`.
inline std::optional<KeypointMeasurement> observe(const PinholeCamera& camera, double bf,
                                                  const SE3& T_camera_world,
                                                  const Eigen::Vector3d& point_world, bool stereo,
                                                  int octave, std::mt19937& rng,
                                                  double noise_scale = 1.0) {
  const Eigen::Vector3d point_camera = T_camera_world * point_world;
  if (point_camera.z() <= 0.1) {
    return std::nullopt;
  }
  const Eigen::Vector2d pixel = camera.project(point_camera);
  if (!camera.is_inside(pixel, 5.0)) {
    return std::nullopt;
  }
  const double sigma = std::pow(kScaleFactor, octave);
  std::normal_distribution<double> noise(0.0, noise_scale * sigma);
  KeypointMeasurement measurement;
  measurement.pixel = pixel + Eigen::Vector2d(noise(rng), noise(rng));
  if (stereo) {
    measurement.u_right = pixel.x() - bf / point_camera.z() + noise(rng);
  }
  measurement.inv_sigma2 = 1.0 / (sigma * sigma);
  return measurement;
}

// Shifts a measurement by a gross error of `magnitude` pixels in a random direction.
inline void make_gross_outlier(KeypointMeasurement& measurement, double magnitude,
                               std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  const double a = angle(rng);
  const Eigen::Vector2d shift = magnitude * Eigen::Vector2d(std::cos(a), std::sin(a));
  measurement.pixel += shift;
  if (measurement.u_right) {
    *measurement.u_right += shift.x();
  }
}

// A segment's endpoints seen from `T_camera_world`, each with Gaussian noise of `noise_px`
// (inv_sigma2 to match). nullopt when an endpoint is behind or outside, or the segment is
// shorter than 30 px.
inline std::optional<LineMeasurement> observe_segment(const PinholeCamera& camera,
                                                      const SE3& T_camera_world,
                                                      const LineSegment3d& segment, double noise_px,
                                                      std::mt19937& rng) {
  const Eigen::Vector3d start = T_camera_world * segment.start;
  const Eigen::Vector3d end = T_camera_world * segment.end;
  if (start.z() < 0.3 || end.z() < 0.3) {
    return std::nullopt;
  }
  std::normal_distribution<double> noise(0.0, noise_px);
  LineMeasurement measurement;
  measurement.start = camera.project(start) + Eigen::Vector2d(noise(rng), noise(rng));
  measurement.end = camera.project(end) + Eigen::Vector2d(noise(rng), noise(rng));
  if (!camera.is_inside(measurement.start) || !camera.is_inside(measurement.end) ||
      (measurement.end - measurement.start).norm() < 30.0) {
    return std::nullopt;
  }
  measurement.inv_sigma2 = 1.0 / (noise_px * noise_px);
  return measurement;
}

// A segment about 1 m long in the box the synthetic keyframes look at.
inline LineSegment3d random_segment(std::mt19937& rng, double x_min = -1.5, double x_max = 1.5) {
  const Eigen::Vector3d a = synthetic_point(rng, x_min, x_max);
  return {a, a + gaussian_vector(rng, 0.6)};
}

// Ground truth and a perturbed bundle-adjustment problem built from it.
struct SyntheticBundle {
  std::vector<SE3> true_T_camera_world;
  std::vector<Eigen::Vector3d> true_points;
  std::vector<bool> is_gross_outlier;  // per observation
  BundleProblem problem;
};

struct SyntheticBundleSpec {
  int keyframes = 8;
  int points = 300;
  int max_observations_per_point = 1000;  // each point is seen by at most this many keyframes
  int min_observations_per_point = 2;     // points seen by fewer keyframes are not used
  double keyframe_spacing = 0.25;         // metres between consecutive keyframes
  double noise_scale = 1.0;               // 0: exact measurements
  double stereo_fraction = 0.7;
  double gross_outlier_fraction = 0.0;
  double pose_translation_sigma = 0.03;  // initial perturbation (keyframe 0 stays exact)
  double pose_rotation_sigma = 0.01;
  double point_sigma = 0.05;
  std::uint32_t seed = 7;
};

inline SyntheticBundle make_synthetic_bundle(const SyntheticBundleSpec& spec) {
  std::mt19937 rng(spec.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> octave(0, 3);
  SyntheticBundle bundle;
  BundleProblem& problem = bundle.problem;
  problem.camera = synthetic_camera();
  problem.bf = kSyntheticBf;
  const double x_max = (spec.keyframes - 1) * spec.keyframe_spacing;
  const Eigen::Vector3d target(0.5 * x_max, 0.0, 2.3);
  for (int k = 0; k < spec.keyframes; ++k) {
    bundle.true_T_camera_world.push_back(synthetic_keyframe_pose(k, spec.keyframe_spacing, target));
    const SE3 initial = k == 0
                            ? bundle.true_T_camera_world.back()
                            : perturb(bundle.true_T_camera_world.back(),
                                      spec.pose_translation_sigma, spec.pose_rotation_sigma, rng);
    problem.keyframes.push_back({static_cast<std::uint64_t>(100 + k), initial, k == 0});
  }
  while (static_cast<int>(problem.points.size()) < spec.points) {
    const Eigen::Vector3d point = synthetic_point(rng, -0.8, x_max + 0.8);
    std::vector<BundleObservation> observations;
    const int first = std::uniform_int_distribution<int>(0, spec.keyframes - 1)(rng);
    for (int n = 0; n < spec.keyframes; ++n) {
      if (static_cast<int>(observations.size()) >= spec.max_observations_per_point) {
        break;
      }
      const int k = (first + n) % spec.keyframes;
      const bool stereo = unit(rng) < spec.stereo_fraction;
      if (auto measurement = observe(problem.camera, problem.bf, bundle.true_T_camera_world[k],
                                     point, stereo, octave(rng), rng, spec.noise_scale)) {
        observations.push_back({static_cast<std::size_t>(k), problem.points.size(), *measurement});
      }
    }
    if (static_cast<int>(observations.size()) < spec.min_observations_per_point) {
      continue;
    }
    bundle.true_points.push_back(point);
    problem.points.push_back({static_cast<std::uint64_t>(problem.points.size()),
                              point + gaussian_vector(rng, spec.point_sigma), false});
    for (BundleObservation& observation : observations) {
      const bool gross = unit(rng) < spec.gross_outlier_fraction;
      if (gross) {
        make_gross_outlier(observation.measurement, 25.0, rng);
      }
      bundle.is_gross_outlier.push_back(gross);
      problem.observations.push_back(observation);
    }
  }
  return bundle;
}

// Camera-to-world poses on a circle of radius 5 m, each camera looking along the tangent (the
// pose-graph tests' loop).
inline std::vector<SE3> circle_poses(int count) {
  std::vector<SE3> poses;
  for (int i = 0; i < count; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / count;
    const Eigen::Vector3d position(5.0 * std::cos(angle), 5.0 * std::sin(angle),
                                   0.3 * std::sin(3.0 * angle));
    poses.emplace_back(so3_exp(Eigen::Vector3d(0.0, 0.0, angle + std::numbers::pi / 2)), position);
  }
  return poses;
}

}  // namespace stillslam::test
