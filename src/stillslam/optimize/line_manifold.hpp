#pragma once
// A 3-D line as a Ceres manifold with a 4-dof tangent (YPL-SLAM section 3.5, after eq 5: the
// orthonormal representation is the minimal parameterisation the optimiser steps on).
//
// Ambient layout (6 doubles): the Plücker vector [n; v] (geometry/plucker_line.hpp), kept with
// |v| = 1. Plus goes through the orthonormal form: (U, W) = from_plucker(x), then
// OrthonormalLine::plus(delta), then back to Plücker, so every point Ceres visits satisfies the
// Plücker constraint n . v = 0. PlusJacobian is the true 6 x 4 derivative of that map, so cost
// functions on a line block write their Jacobian with respect to [n; v] (unlike Se3Manifold's
// lifted convention).
#include <array>

#include <ceres/manifold.h>

#include "stillslam/geometry/plucker_line.hpp"

namespace stillslam {

inline constexpr int kLineAmbientSize = 6;
inline constexpr int kLineTangentSize = 4;

using LineParameters = std::array<double, kLineAmbientSize>;

// The line scaled to |v| = 1, the manifold's ambient form.
[[nodiscard]] LineParameters to_parameters(const PluckerLine& line);
[[nodiscard]] PluckerLine line_from_parameters(const double* parameters);

class OrthonormalLineManifold final : public ceres::Manifold {
 public:
  [[nodiscard]] int AmbientSize() const override { return kLineAmbientSize; }
  [[nodiscard]] int TangentSize() const override { return kLineTangentSize; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  // The left inverse (J^T J)^-1 J^T of PlusJacobian: Minus(Plus(x, delta), x) = delta.
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

}  // namespace stillslam
