#pragma once
// Synthetic two-view scenes with known answers for the solver tests. std::normal_distribution is
// fine here: the tests compare against the known truth, not against recorded numbers.
#include <random>
#include <vector>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"

namespace stillslam::solve::test {

// The TUM freiburg3 intrinsics (the project's real camera).
inline PinholeCamera tum_camera() {
  return PinholeCamera(535.4, 539.2, 320.1, 247.6, 640, 480);
}

// A rotation of a few tens of degrees and a translation of ~0.5 m: a generic second view.
inline SE3 generic_motion() {
  return SE3(so3_exp(Eigen::Vector3d(0.05, -0.12, 0.03)), Eigen::Vector3d(0.35, -0.08, 0.12));
}

class SceneRandom {
 public:
  explicit SceneRandom(unsigned seed) : generator_(seed) {}

  double uniform(double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(generator_);
  }
  double normal(double stddev) { return std::normal_distribution<double>(0.0, stddev)(generator_); }
  Eigen::Vector2d pixel_noise(double stddev) { return {normal(stddev), normal(stddev)}; }
  int integer(int low, int high) {
    return std::uniform_int_distribution<int>(low, high)(generator_);
  }

  // A point in front of `camera` (depth 2-6 m) inside its image, expressed in the world frame.
  Eigen::Vector3d visible_point(const PinholeCamera& camera, const SE3& T_camera_world) {
    const Eigen::Vector2d pixel(uniform(20.0, camera.width() - 20.0),
                                uniform(20.0, camera.height() - 20.0));
    return T_camera_world.inverse() * camera.unproject(pixel, uniform(2.0, 6.0));
  }

  Eigen::Vector2d image_pixel(const PinholeCamera& camera) {
    return {uniform(0.0, camera.width()), uniform(0.0, camera.height())};
  }

 private:
  std::mt19937 generator_;
};

// ORB-SLAM's pyramid: sigma^2 at octave l is 1.2^(2l).
inline double octave_sigma2(int octave) {
  double scale = 1.0;
  for (int l = 0; l < octave; ++l) {
    scale *= 1.2;
  }
  return scale * scale;
}

inline double rotation_error_rad(const SE3& a, const SE3& b) {
  return (a.inverse() * b).rotation_angle();
}

}  // namespace stillslam::solve::test
