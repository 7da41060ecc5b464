#pragma once
// What the linear two-view estimators (8-point fundamental, DLT homography) share: Hartley's
// normalisation of the pixels (Hartley 1997, "In defence of the eight-point algorithm": translate
// the centroid to the origin and scale so that the mean distance from it is sqrt(2), which keeps
// their linear systems well conditioned) and the least-squares null vector of the system.
#include <cmath>
#include <optional>
#include <span>

#include <Eigen/Core>
#include <Eigen/SVD>

namespace stillslam::solve {

// T with x_normalised = T x.
inline Eigen::Matrix3d hartley_normalisation(std::span<const Eigen::Vector2d> pixels) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& p : pixels) {
    centroid += p;
  }
  centroid /= static_cast<double>(pixels.size());
  double mean_distance = 0.0;
  for (const auto& p : pixels) {
    mean_distance += (p - centroid).norm();
  }
  mean_distance /= static_cast<double>(pixels.size());
  const double scale = mean_distance > 0.0 ? std::sqrt(2.0) / mean_distance : 1.0;
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  T(0, 0) = scale;
  T(1, 1) = scale;
  T(0, 2) = -scale * centroid.x();
  T(1, 2) = -scale * centroid.y();
  return T;
}

// A system A m = 0 in the nine entries of a 3x3 matrix (row-major), at least nine rows (pad with
// zero rows so that nine singular values exist).
using NineColumnSystem = Eigen::Matrix<double, Eigen::Dynamic, 9>;

// The unit m minimising |A m| as a 3x3 matrix: the right singular vector of the smallest singular
// value. nullopt when the system has a second null direction (s_8 <= degeneracy_ratio s_1): the
// sample determines no unique matrix.
inline std::optional<Eigen::Matrix3d> least_squares_null_matrix(const NineColumnSystem& A,
                                                                double degeneracy_ratio) {
  const Eigen::JacobiSVD<NineColumnSystem> svd(A, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 9, 1> singular = svd.singularValues();
  if (!(singular(7) > degeneracy_ratio * singular(0))) {
    return std::nullopt;
  }
  const Eigen::Matrix<double, 9, 1> m = svd.matrixV().col(8);
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.data());
}

}  // namespace stillslam::solve
