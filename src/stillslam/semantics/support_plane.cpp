#include "stillslam/semantics/support_plane.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "stillslam/camera/depth_noise.hpp"
#include "stillslam/camera/depth_reading.hpp"

namespace stillslam {
namespace {

struct Reading {
  int u = 0;
  int v = 0;
  float z = 0.0F;
};

// The layer's readings in `rows` of the box, every `stride`-th one (the fit needs a few
// hundred, not all of a close person's).
std::vector<Reading> layer_readings(const cv::Mat& mask, const cv::Mat& depth_roi,
                                    const cv::Rect& area, int max_count) {
  std::vector<Reading> all;
  for (int v = area.y; v < area.y + area.height; ++v) {
    const auto* in = mask.ptr<unsigned char>(v);
    const float* z = depth_roi.ptr<float>(v);
    for (int u = area.x; u < area.x + area.width; ++u) {
      if (in[u] != 0 && has_depth_reading(z[u])) {
        all.push_back({u, v, z[u]});
      }
    }
  }
  if (static_cast<int>(all.size()) <= max_count) {
    return all;
  }
  const std::size_t stride = (all.size() + max_count - 1) / max_count;
  std::vector<Reading> sampled;
  for (std::size_t i = 0; i < all.size(); i += stride) {
    sampled.push_back(all[i]);
  }
  return sampled;
}

// The plane w = a u + b v + c through three readings, or nullopt when they are collinear.
std::optional<InversePlane> plane_through(const Reading& p, const Reading& q, const Reading& r) {
  const cv::Matx33d system(p.u, p.v, 1.0, q.u, q.v, 1.0, r.u, r.v, 1.0);
  const cv::Vec3d w(1.0 / p.z, 1.0 / q.z, 1.0 / r.z);
  cv::Vec3d solution;
  if (std::abs(cv::determinant(system)) < 1e-6 || !cv::solve(system, w, solution)) {
    return std::nullopt;
  }
  return InversePlane{solution[0], solution[1], solution[2]};
}

// Least squares over the plane's inliers (the normal equations of w = a u + b v + c).
InversePlane refit(const std::vector<Reading>& inliers, const InversePlane& fallback) {
  cv::Matx33d normal = cv::Matx33d::zeros();
  cv::Vec3d right(0.0, 0.0, 0.0);
  for (const Reading& p : inliers) {
    const cv::Vec3d x(p.u, p.v, 1.0);
    normal += x * x.t();
    right += x * (1.0 / p.z);
  }
  cv::Vec3d solution;
  if (!cv::solve(normal, right, solution, cv::DECOMP_CHOLESKY)) {
    return fallback;
  }
  return {solution[0], solution[1], solution[2]};
}

}  // namespace

bool on_plane(const InversePlane& plane, int u, int v, float z, double sigmas) {
  // |1/z - w| z^2 is the depth error to first order: compared with the sensor's noise there.
  const double depth_error = std::abs(1.0 / z - plane.at(u, v)) * static_cast<double>(z) * z;
  return depth_error <= sigmas * axial_depth_sigma(z);
}

std::optional<InversePlane> find_support_plane(const cv::Mat& mask, const cv::Mat& depth_roi,
                                               const cv::Rect& core, double rows_fraction,
                                               const SupportPlaneSettings& settings) {
  if (settings.sigmas <= 0.0 || rows_fraction <= 0.0 || mask.empty()) {
    return std::nullopt;
  }
  const int first = static_cast<int>(mask.rows * (1.0 - rows_fraction));
  const cv::Rect rows(0, first, mask.cols, mask.rows - first);
  constexpr int kMaxReadings = 1500;
  const std::vector<Reading> readings = layer_readings(mask, depth_roi, rows, kMaxReadings);
  constexpr std::size_t kMinReadings = 50;
  if (readings.size() < kMinReadings) {
    return std::nullopt;
  }
  const auto count_inliers = [&](const InversePlane& plane, const std::vector<Reading>& points) {
    return static_cast<std::size_t>(std::count_if(
        points.begin(), points.end(),
        [&](const Reading& p) { return on_plane(plane, p.u, p.v, p.z, settings.sigmas); }));
  };
  cv::RNG rng(0x5eed);  // fixed: deterministic runs must cut the same masks
  std::optional<InversePlane> best;
  std::size_t best_inliers = 0;
  const int n = static_cast<int>(readings.size());
  for (int iteration = 0; iteration < settings.iterations; ++iteration) {
    const int i = rng.uniform(0, n);
    const int j = rng.uniform(0, n);
    const int k = rng.uniform(0, n);
    if (i == j || j == k || i == k) {
      continue;
    }
    const std::optional<InversePlane> plane = plane_through(readings[i], readings[j], readings[k]);
    if (!plane) {
      continue;
    }
    const std::size_t inliers = count_inliers(*plane, readings);
    if (inliers > best_inliers) {
      best_inliers = inliers;
      best = plane;
    }
  }
  if (!best ||
      static_cast<double>(best_inliers) < settings.min_inlier_share * static_cast<double>(n)) {
    return std::nullopt;
  }
  std::vector<Reading> inliers;
  for (const Reading& p : readings) {
    if (on_plane(*best, p.u, p.v, p.z, settings.sigmas)) {
      inliers.push_back(p);
    }
  }
  const InversePlane plane = refit(inliers, *best);
  // The person is not on the floor's plane: the torso in the core of the box lies off it.
  const std::vector<Reading> torso = layer_readings(mask, depth_roi, core, kMaxReadings);
  if (torso.empty() || static_cast<double>(count_inliers(plane, torso)) >
                           settings.max_core_share * static_cast<double>(torso.size())) {
    return std::nullopt;
  }
  return plane;
}

void remove_plane_pixels(cv::Mat& mask, const cv::Mat& depth_roi, const InversePlane& plane,
                         double sigmas) {
  for (int v = 0; v < mask.rows; ++v) {
    auto* out = mask.ptr<unsigned char>(v);
    const float* z = depth_roi.ptr<float>(v);
    for (int u = 0; u < mask.cols; ++u) {
      if (out[u] != 0 && has_depth_reading(z[u]) && on_plane(plane, u, v, z[u], sigmas)) {
        out[u] = 0;
      }
    }
  }
}

}  // namespace stillslam
