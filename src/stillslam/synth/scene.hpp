#pragma once
// The synthetic room: its solids (the room itself, static boxes along the short walls, moving
// people-like cylinders and a cart on lanes along the long walls), their motion, their textures
// and the light. The world frame is the room's: z up, floor at z = 0, centred in x and y.
// The layout keeps a free region around the room's centre for the camera (see CameraPath).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stillslam/geometry/se3.hpp"
#include "stillslam/synth/shapes.hpp"
#include "stillslam/synth/synth_settings.hpp"
#include "stillslam/synth/texture.hpp"

namespace stillslam::synth {

// Fixed dimensions of the room and of the zones its contents keep to.
struct RoomLayout {
  Eigen::Vector3d size{4.0, 5.0, 2.6};  // x, y, z extent in metres
  double box_zone_min_abs_y = 1.45;     // static boxes lie entirely at |y| >= this
  double inner_lane_abs_x = 1.25;       // people walk along y at x = +-this
  double outer_lane_abs_x = 1.75;       // the cart rolls along y at x = +-this
  double lane_half_length = 0.9;        // movers stay within |y| <= this (plus their size)
  double crossing_lane_abs_y = 1.2;     // crowd: people also cross along x at y = +-this
  double crossing_half_length = 1.3;    // ... within |x| <= this
  // The camera's free region: |x| <= camera_half_x (smaller when people walk), |y| <= ...
  double camera_half_x_static = 0.7;
  double camera_half_x_dynamic = 0.45;
  double camera_half_y = 0.8;
  double camera_height = 1.42;
  Eigen::Vector3d light_position{0.4, -0.6, 2.45};
};

enum class SolidKind { room, box, cylinder };

// A rigid object moving as position(t) = centre + direction * amplitude * sin(w t + phase),
// yaw(t) = yaw + yaw_amplitude * sin(yaw_w t + yaw_phase). Static solids have zero amplitudes.
struct SolidMotion {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();
  double amplitude = 0.0;          // m
  double angular_frequency = 0.0;  // rad/s
  double phase = 0.0;              // rad
  double yaw = 0.0;                // rad about world z
  double yaw_amplitude = 0.0;
  double yaw_angular_frequency = 0.0;
  double yaw_phase = 0.0;

  // T_world_object at time t (seconds since the first frame).
  [[nodiscard]] SE3 pose_at(double time) const;
};

struct Solid {
  std::string name;
  SolidKind kind = SolidKind::box;
  BoxShape box{Eigen::Vector3d::Zero()};  // room and box: centred at the local origin
  CylinderShape cylinder{0.0, 0.0};       // cylinder: standing on local z = 0
  SolidMotion motion;
  bool dynamic = false;
  int first_texture = 0;  // face f uses texture first_texture + f

  [[nodiscard]] int face_count() const {
    return kind == SolidKind::cylinder ? CylinderShape::kFaces : BoxShape::kFaces;
  }
  [[nodiscard]] Eigen::Vector2d face_size(int face) const {
    return kind == SolidKind::cylinder ? cylinder.face_size(face) : box.face_size(face);
  }
  // Signed distance in the solid's local frame; for the room, positive inside it.
  [[nodiscard]] double local_signed_distance(const Eigen::Vector3d& point) const;
};

enum class SurfaceFilter { all, static_only, dynamic_only };

class Scene {
 public:
  // Lays out the room for settings.seed and settings.scenario and generates every texture
  // (in parallel). The static part depends on the seed only, not on the scenario.
  static Scene build(const SynthSettings& settings, const RoomLayout& layout = {});

  [[nodiscard]] const std::vector<Solid>& solids() const { return solids_; }
  [[nodiscard]] const MipmappedTexture& texture(int index) const {
    return textures_.at(static_cast<std::size_t>(index));
  }
  [[nodiscard]] const RoomLayout& layout() const { return layout_; }
  [[nodiscard]] const Eigen::Vector3d& light_position() const { return layout_.light_position; }
  [[nodiscard]] bool has_dynamic_solids() const;

  // Exact distance from a world point to the nearest surface of the selected solids at `time`;
  // +infinity when the filter selects none.
  [[nodiscard]] double distance_to_surface(const Eigen::Vector3d& point_world, double time,
                                           SurfaceFilter filter = SurfaceFilter::all) const;
  // Distance to the nearest surface from free space; negative inside a solid or outside the room.
  [[nodiscard]] double clearance(const Eigen::Vector3d& point_world, double time) const;

 private:
  Scene(std::vector<Solid> solids, std::vector<MipmappedTexture> textures, RoomLayout layout)
      : solids_(std::move(solids)), textures_(std::move(textures)), layout_(std::move(layout)) {}

  std::vector<Solid> solids_;
  std::vector<MipmappedTexture> textures_;
  RoomLayout layout_;
};

}  // namespace stillslam::synth
