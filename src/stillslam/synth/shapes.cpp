#include "stillslam/synth/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace stillslam::synth {
namespace {

// Hits closer than this along the ray (in depth units) are the ray's own origin.
constexpr double kMinT = 1e-9;

// The two axes other than `axis`, in increasing order.
std::pair<int, int> other_axes(int axis) {
  switch (axis) {
    case 0:
      return {1, 2};
    case 1:
      return {0, 2};
    default:
      return {0, 1};
  }
}

}  // namespace

bool BoxShape::intersect_from_outside(const LocalRay& ray, double t_max, FaceHit& hit) const {
  // Slab method (Kay and Kajiya 1986): the ray is inside the box between the largest entry and
  // the smallest exit parameter over the three slabs.
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = t_max;
  int near_axis = -1;
  for (int axis = 0; axis < 3; ++axis) {
    const double o = ray.origin[axis];
    const double d = ray.direction[axis];
    const double h = half_extents_[axis];
    if (d == 0.0) {
      if (o < -h || o > h) {
        return false;
      }
      continue;
    }
    const double inverse = 1.0 / d;
    double t0 = (-h - o) * inverse;
    double t1 = (h - o) * inverse;
    if (t0 > t1) {
      std::swap(t0, t1);
    }
    if (t0 > t_near) {
      t_near = t0;
      near_axis = axis;
    }
    t_far = std::min(t_far, t1);
    if (t_near > t_far) {
      return false;
    }
  }
  if (near_axis < 0 || t_near <= kMinT || t_near >= t_max) {
    return false;  // origin inside the box, box behind the ray, or something nearer already
  }
  hit.t = t_near;
  // Moving towards -axis the ray enters through the + face.
  hit.face = 2 * near_axis + (ray.direction[near_axis] < 0.0 ? 1 : 0);
  return true;
}

bool BoxShape::intersect_from_inside(const LocalRay& ray, FaceHit& hit) const {
  double t_exit = std::numeric_limits<double>::infinity();
  int exit_face = -1;
  for (int axis = 0; axis < 3; ++axis) {
    const double d = ray.direction[axis];
    if (d == 0.0) {
      continue;
    }
    const double bound = d > 0.0 ? half_extents_[axis] : -half_extents_[axis];
    const double t = (bound - ray.origin[axis]) / d;
    if (t < t_exit) {
      t_exit = t;
      exit_face = 2 * axis + (d > 0.0 ? 1 : 0);
    }
  }
  if (exit_face < 0 || t_exit <= kMinT) {
    return false;
  }
  hit.t = t_exit;
  hit.face = exit_face;
  return true;
}

SurfacePoint BoxShape::surface_at(int face, const Eigen::Vector3d& point,
                                  bool seen_from_inside) const {
  const int axis = face / 2;
  const double outward = (face % 2 == 1) ? 1.0 : -1.0;
  const auto [u_axis, v_axis] = other_axes(axis);
  SurfacePoint surface;
  surface.normal = Eigen::Vector3d::Zero();
  surface.normal[axis] = seen_from_inside ? -outward : outward;
  surface.uv = {point[u_axis] + half_extents_[u_axis], point[v_axis] + half_extents_[v_axis]};
  surface.tangent_u = Eigen::Vector3d::Unit(u_axis);
  surface.tangent_v = Eigen::Vector3d::Unit(v_axis);
  return surface;
}

Eigen::Vector2d BoxShape::face_size(int face) const {
  const auto [u_axis, v_axis] = other_axes(face / 2);
  return {2.0 * half_extents_[u_axis], 2.0 * half_extents_[v_axis]};
}

double BoxShape::signed_distance(const Eigen::Vector3d& point) const {
  const Eigen::Vector3d q = point.cwiseAbs() - half_extents_;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

bool CylinderShape::intersect_from_outside(const LocalRay& ray, double t_max, FaceHit& hit) const {
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  double best = t_max;
  int best_face = -1;
  // Side: |(o + t d)_xy|^2 = r^2; the smaller root is where an outside ray enters.
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0.0) {
    const double b = o.x() * d.x() + o.y() * d.y();  // half of the usual b
    const double c = o.x() * o.x() + o.y() * o.y() - radius_ * radius_;
    const double discriminant = b * b - a * c;
    if (c > 0.0 && discriminant >= 0.0) {
      const double t = (-b - std::sqrt(discriminant)) / a;
      const double z = o.z() + t * d.z();
      if (t > kMinT && t < best && z >= 0.0 && z <= height_) {
        best = t;
        best_face = 0;
      }
    }
  }
  // Caps, seen only from their outer side.
  if (d.z() != 0.0) {
    const auto try_cap = [&](double cap_z, int face, bool outside) {
      if (!outside) {
        return;
      }
      const double t = (cap_z - o.z()) / d.z();
      if (t <= kMinT || t >= best) {
        return;
      }
      const double x = o.x() + t * d.x();
      const double y = o.y() + t * d.y();
      if (x * x + y * y <= radius_ * radius_) {
        best = t;
        best_face = face;
      }
    };
    try_cap(height_, 1, o.z() > height_);
    try_cap(0.0, 2, o.z() < 0.0);
  }
  if (best_face < 0) {
    return false;
  }
  hit.t = best;
  hit.face = best_face;
  return true;
}

SurfacePoint CylinderShape::surface_at(int face, const Eigen::Vector3d& point) const {
  SurfacePoint surface;
  if (face == 0) {
    const double angle = std::atan2(point.y(), point.x());
    surface.normal = {std::cos(angle), std::sin(angle), 0.0};
    surface.uv = {radius_ * (angle + std::numbers::pi), point.z()};
    surface.tangent_u = {-std::sin(angle), std::cos(angle), 0.0};
    surface.tangent_v = Eigen::Vector3d::UnitZ();
    return surface;
  }
  surface.normal =
      face == 1 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
  surface.uv = {point.x() + radius_, point.y() + radius_};
  surface.tangent_u = Eigen::Vector3d::UnitX();
  surface.tangent_v = Eigen::Vector3d::UnitY();
  return surface;
}

Eigen::Vector2d CylinderShape::face_size(int face) const {
  if (face == 0) {
    return {2.0 * std::numbers::pi * radius_, height_};
  }
  return {2.0 * radius_, 2.0 * radius_};
}

double CylinderShape::signed_distance(const Eigen::Vector3d& point) const {
  const Eigen::Vector2d q(std::hypot(point.x(), point.y()) - radius_,
                          std::abs(point.z() - 0.5 * height_) - 0.5 * height_);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

}  // namespace stillslam::synth
