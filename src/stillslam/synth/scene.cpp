#include "stillslam/synth/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <tbb/parallel_for.h>

#include "stillslam/synth/procedural_texture.hpp"
#include "stillslam/synth/random.hpp"

namespace stillslam::synth {
namespace {

// Labels of the independent random streams derived from the seed.
constexpr std::uint64_t kBoxStream = 101;
constexpr std::uint64_t kMoverStream = 202;
constexpr std::uint64_t kCrossingStream = 203;
constexpr std::uint64_t kTextureStream = 303;

Eigen::Quaterniond yaw_rotation(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

// Half extents in x and y of the axis-aligned footprint of a box turned by `yaw`.
Eigen::Vector2d footprint_half_extents(const Eigen::Vector3d& half, double yaw) {
  const double c = std::abs(std::cos(yaw));
  const double s = std::abs(std::sin(yaw));
  return {c * half.x() + s * half.y(), s * half.x() + c * half.y()};
}

struct Footprint {
  Eigen::Vector2d centre;
  Eigen::Vector2d half;
  [[nodiscard]] bool overlaps(const Footprint& other, double margin) const {
    return std::abs(centre.x() - other.centre.x()) < half.x() + other.half.x() + margin &&
           std::abs(centre.y() - other.centre.y()) < half.y() + other.half.y() + margin;
  }
};

Solid make_box(std::string name, const Eigen::Vector3d& half, const Eigen::Vector3d& centre,
               double yaw) {
  Solid solid;
  solid.name = std::move(name);
  solid.kind = SolidKind::box;
  solid.box = BoxShape(half);
  solid.motion.centre = centre;
  solid.motion.yaw = yaw;
  return solid;
}

// Boxes standing against the two short walls (|y| = room half length), never reaching into the
// camera's region; the last one is stacked on top of an earlier one when there are several.
void add_static_boxes(std::vector<Solid>& solids, const SynthSettings& settings,
                      const RoomLayout& layout) {
  RandomStream random(derive_key(settings.seed, kBoxStream));
  const double room_half_x = 0.5 * layout.size.x();
  const double room_half_y = 0.5 * layout.size.y();
  const int standing =
      settings.static_boxes >= 2 ? settings.static_boxes - 1 : settings.static_boxes;
  std::vector<Footprint> placed;
  std::vector<std::size_t> placed_solids;
  for (int box = 0; box < standing; ++box) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const Eigen::Vector3d half(random.uniform(0.18, 0.5), random.uniform(0.15, 0.45),
                                 random.uniform(0.2, 0.8));
      const double yaw = random.uniform(-0.35, 0.35);
      const double side = random.sign();
      const double gap = random.uniform(0.02, 0.25);
      const Eigen::Vector2d foot = footprint_half_extents(half, yaw);
      const double centre_y = side * (room_half_y - foot.y() - gap);
      if (std::abs(centre_y) - foot.y() < layout.box_zone_min_abs_y) {
        continue;  // too deep: it would reach into the camera's region
      }
      const double x_limit = room_half_x - foot.x() - 0.02;
      const Footprint candidate{{random.uniform(-x_limit, x_limit), centre_y}, foot};
      const bool free = std::none_of(placed.begin(), placed.end(), [&](const Footprint& other) {
        return candidate.overlaps(other, 0.05);
      });
      if (!free) {
        continue;
      }
      placed.push_back(candidate);
      placed_solids.push_back(solids.size());
      solids.push_back(make_box("box " + std::to_string(box), half,
                                {candidate.centre.x(), candidate.centre.y(), half.z()}, yaw));
      break;
    }
  }
  if (settings.static_boxes >= 2 && !placed_solids.empty()) {
    const Solid& base = solids[placed_solids[static_cast<std::size_t>(
        random.uniform_int(0, static_cast<int>(placed_solids.size()) - 1))]];
    const Eigen::Vector3d& base_half = base.box.half_extents();
    const Eigen::Vector3d half(base_half.x() * random.uniform(0.45, 0.8),
                               base_half.y() * random.uniform(0.45, 0.8),
                               random.uniform(0.08, 0.2));
    const Eigen::Vector3d centre =
        base.motion.centre + Eigen::Vector3d(0.0, 0.0, base_half.z() + half.z());
    solids.push_back(
        make_box("box on top", half, centre, base.motion.yaw + random.uniform(-0.3, 0.3)));
  }
}

// A person-like cylinder walking to and fro through `centre` along `direction` over
// +-amplitude at a peak speed of 0.7..1.1 m/s, turning as it walks so its texture moves too.
Solid walking_person(RandomStream& random, std::string name, const Eigen::Vector3d& centre,
                     const Eigen::Vector3d& direction, double amplitude) {
  Solid solid;
  solid.dynamic = true;
  const double radius = random.uniform(0.17, 0.2);
  solid.name = std::move(name);
  solid.kind = SolidKind::cylinder;
  solid.cylinder = CylinderShape(radius, random.uniform(1.6, 1.85));
  solid.motion.centre = centre;
  solid.motion.amplitude = amplitude;
  solid.motion.angular_frequency = random.uniform(0.7, 1.1) / amplitude;
  solid.motion.yaw_amplitude = 0.8;
  solid.motion.direction = direction;
  return solid;
}

void randomise_phases(RandomStream& random, Solid& solid) {
  solid.motion.phase = random.uniform(0.0, 2.0 * std::numbers::pi);
  solid.motion.yaw = random.uniform(-std::numbers::pi, std::numbers::pi);
  solid.motion.yaw_angular_frequency = random.uniform(0.3, 0.6);
  solid.motion.yaw_phase = random.uniform(0.0, 2.0 * std::numbers::pi);
}

// People-like cylinders walking to and fro along the inner lanes and a cart on an outer lane;
// in the crowd scenario three more people crossing in front of the camera's region.
void add_moving_objects(std::vector<Solid>& solids, const SynthSettings& settings,
                        const RoomLayout& layout) {
  RandomStream random(derive_key(settings.seed, kMoverStream));
  const double side = random.sign();
  for (int index = 0; index < settings.moving_objects; ++index) {
    Solid solid;
    const bool cart = index == 2;
    if (cart) {
      const Eigen::Vector3d half(0.18, 0.25, random.uniform(0.3, 0.45));
      solid.dynamic = true;
      solid.name = "cart";
      solid.kind = SolidKind::box;
      solid.box = BoxShape(half);
      solid.motion.centre = {side * layout.outer_lane_abs_x, 0.0, half.z()};
      solid.motion.amplitude = layout.lane_half_length - half.y();
      solid.motion.angular_frequency = random.uniform(0.4, 0.6) / solid.motion.amplitude;
      solid.motion.yaw_amplitude = 0.15;
      solid.motion.direction = Eigen::Vector3d::UnitY();
    } else {
      const double lane_side = index == 0 ? side : -side;
      solid = walking_person(random, "person " + std::to_string(index),
                             {lane_side * layout.inner_lane_abs_x, 0.0, 0.0},
                             Eigen::Vector3d::UnitY(), layout.lane_half_length);
    }
    randomise_phases(random, solid);
    solids.push_back(solid);
  }
  if (settings.scenario != SynthScenario::crowd) {
    return;
  }
  // A stream of its own, so the crowd's first movers are the dynamic scenario's.
  RandomStream crossing(derive_key(settings.seed, kCrossingStream));
  for (int index = 0; index < 3; ++index) {
    const double lane_y = (index == 1 ? -side : side) * layout.crossing_lane_abs_y;
    Solid solid =
        walking_person(crossing, "crossing person " + std::to_string(index), {0.0, lane_y, 0.0},
                       Eigen::Vector3d::UnitX(), layout.crossing_half_length);
    randomise_phases(crossing, solid);
    solids.push_back(solid);
  }
}

}  // namespace

SE3 SolidMotion::pose_at(double time) const {
  const Eigen::Vector3d position =
      centre + direction * (amplitude * std::sin(angular_frequency * time + phase));
  const double heading = yaw + yaw_amplitude * std::sin(yaw_angular_frequency * time + yaw_phase);
  return {yaw_rotation(heading), position};
}

double Solid::local_signed_distance(const Eigen::Vector3d& point) const {
  switch (kind) {
    case SolidKind::room:
      return -box.signed_distance(point);
    case SolidKind::box:
      return box.signed_distance(point);
    case SolidKind::cylinder:
      return cylinder.signed_distance(point);
  }
  return std::numeric_limits<double>::infinity();
}

Scene Scene::build(const SynthSettings& settings, const RoomLayout& layout) {
  settings.validate();
  std::vector<Solid> solids;
  Solid room;
  room.name = "room";
  room.kind = SolidKind::room;
  room.box = BoxShape(0.5 * layout.size);
  room.motion.centre = {0.0, 0.0, 0.5 * layout.size.z()};
  solids.push_back(room);
  add_static_boxes(solids, settings, layout);
  if (settings.has_movers()) {
    add_moving_objects(solids, settings, layout);
  }

  // One texture per face. Keys depend on the solid's index and face only, so adding movers
  // leaves the static room's appearance unchanged.
  struct FaceJob {
    Eigen::Vector2d size;
    std::uint64_t key;
    bool plain;
  };
  const bool plain_room = settings.scenario == SynthScenario::weak_texture;
  std::vector<FaceJob> jobs;
  for (std::size_t index = 0; index < solids.size(); ++index) {
    solids[index].first_texture = static_cast<int>(jobs.size());
    for (int face = 0; face < solids[index].face_count(); ++face) {
      jobs.push_back({solids[index].face_size(face),
                      derive_key(derive_key(settings.seed, kTextureStream), index * 16 + face),
                      plain_room && !solids[index].dynamic});
    }
  }
  std::vector<MipmappedTexture> textures(jobs.size());
  tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t job) {
    const ProceduralTextureSpec spec{jobs[job].size.x(), jobs[job].size.y(), settings.texel_size,
                                     jobs[job].key};
    textures[job] = MipmappedTexture(
        jobs[job].plain ? generate_plain_texture(spec) : generate_procedural_texture(spec),
        settings.texel_size);
  });
  return {std::move(solids), std::move(textures), layout};
}

bool Scene::has_dynamic_solids() const {
  return std::any_of(solids_.begin(), solids_.end(),
                     [](const Solid& solid) { return solid.dynamic; });
}

double Scene::distance_to_surface(const Eigen::Vector3d& point_world, double time,
                                  SurfaceFilter filter) const {
  double nearest = std::numeric_limits<double>::infinity();
  for (const Solid& solid : solids_) {
    if ((filter == SurfaceFilter::static_only && solid.dynamic) ||
        (filter == SurfaceFilter::dynamic_only && !solid.dynamic)) {
      continue;
    }
    const Eigen::Vector3d local = solid.motion.pose_at(time).inverse() * point_world;
    nearest = std::min(nearest, std::abs(solid.local_signed_distance(local)));
  }
  return nearest;
}

double Scene::clearance(const Eigen::Vector3d& point_world, double time) const {
  double nearest = std::numeric_limits<double>::infinity();
  for (const Solid& solid : solids_) {
    const Eigen::Vector3d local = solid.motion.pose_at(time).inverse() * point_world;
    nearest = std::min(nearest, solid.local_signed_distance(local));
  }
  return nearest;
}

}  // namespace stillslam::synth
