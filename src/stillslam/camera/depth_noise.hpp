#pragma once
// The axial noise of a structured-light depth camera (Kinect v1 / Xtion): the standard
// deviation of a reading grows with the square of its distance,
// sigma(z) = base + quadratic * (z - 0.4)^2 metres (Nguyen, Izadi, Lovell 2012, eq. 7).
namespace stillslam {

// The paper's fit for a Kinect v1 at small angles to the surface normal.
inline constexpr double kKinectSigmaBase = 0.0012;       // m
inline constexpr double kKinectSigmaQuadratic = 0.0019;  // m per m^2

[[nodiscard]] inline double axial_depth_sigma(double z, double base = kKinectSigmaBase,
                                              double quadratic = kKinectSigmaQuadratic) {
  return base + quadratic * (z - 0.4) * (z - 0.4);
}

}  // namespace stillslam
