#pragma once
// Analytic ray intersections and exact distances for the solids of the synthetic room, each in
// its own local frame: an axis-aligned box centred at the origin (seen from outside, or from
// inside for the room itself) and an upright cylinder standing on z = 0. Rays are
// origin + t * direction with an unnormalised direction, so when the camera-frame direction has
// z = 1 the returned t is the depth z of the hit, which the renderer stores directly.
#include <Eigen/Core>

namespace stillslam::synth {

struct LocalRay {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;  // any length
};

// Where a ray meets a solid: the ray parameter and which face (numbering per shape).
struct FaceHit {
  double t = 0.0;
  int face = -1;
};

// The surface frame at a point on a face: outward normal (towards the viewer's side), the
// texture coordinates in metres and the unit directions in which u and v grow.
struct SurfacePoint {
  Eigen::Vector3d normal;
  Eigen::Vector2d uv;
  Eigen::Vector3d tangent_u;
  Eigen::Vector3d tangent_v;
};

// Faces 0..5 are -x, +x, -y, +y, -z, +z. A face normal to axis a is textured with
// u, v along the two other axes in increasing order (x-faces: y, z; y-faces: x, z; z-faces: x, y).
class BoxShape {
 public:
  explicit BoxShape(const Eigen::Vector3d& half_extents) : half_extents_(half_extents) {}

  [[nodiscard]] const Eigen::Vector3d& half_extents() const { return half_extents_; }
  // Nearest hit with 0 < t < t_max from outside (the ray enters the box).
  [[nodiscard]] bool intersect_from_outside(const LocalRay& ray, double t_max, FaceHit& hit) const;
  // Exit hit for a ray starting inside (the room's walls, floor and ceiling).
  [[nodiscard]] bool intersect_from_inside(const LocalRay& ray, FaceHit& hit) const;
  // Normal points out of the box for outside faces; for the inside view it points inwards.
  [[nodiscard]] SurfacePoint surface_at(int face, const Eigen::Vector3d& point,
                                        bool seen_from_inside) const;
  // Width and height (metres) of a face's texture.
  [[nodiscard]] Eigen::Vector2d face_size(int face) const;
  // Signed distance: negative inside, exact (Quilez's box SDF).
  [[nodiscard]] double signed_distance(const Eigen::Vector3d& point) const;

  static constexpr int kFaces = 6;

 private:
  Eigen::Vector3d half_extents_;
};

// Faces: 0 side, 1 top cap (z = height), 2 bottom cap (z = 0). The side is textured with
// u = arc length from angle -pi, v = z; the caps with u = x + r, v = y + r.
class CylinderShape {
 public:
  CylinderShape(double radius, double height) : radius_(radius), height_(height) {}

  [[nodiscard]] double radius() const { return radius_; }
  [[nodiscard]] double height() const { return height_; }
  [[nodiscard]] bool intersect_from_outside(const LocalRay& ray, double t_max, FaceHit& hit) const;
  [[nodiscard]] SurfacePoint surface_at(int face, const Eigen::Vector3d& point) const;
  [[nodiscard]] Eigen::Vector2d face_size(int face) const;
  [[nodiscard]] double signed_distance(const Eigen::Vector3d& point) const;

  static constexpr int kFaces = 3;

 private:
  double radius_;
  double height_;
};

}  // namespace stillslam::synth
