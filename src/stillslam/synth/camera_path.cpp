#include "stillslam/synth/camera_path.hpp"

#include <cmath>
#include <numbers>

#include "stillslam/synth/random.hpp"

namespace stillslam::synth {
namespace {

constexpr std::uint64_t kPathStream = 404;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

double CameraPath::Channel::at(double time) const {
  double value = offset + rate * time;
  for (const Sinusoid& term : terms) {
    value += term.amplitude * std::sin(kTwoPi * term.frequency * time + term.phase);
  }
  return value;
}

CameraPath::CameraPath(const SynthSettings& settings, const RoomLayout& layout) {
  RandomStream random(derive_key(settings.seed, kPathStream));
  const auto term = [&random](double amplitude, double min_hz, double max_hz) {
    return Sinusoid{amplitude, random.uniform(min_hz, max_hz), random.uniform(0.0, kTwoPi)};
  };
  const bool movers = settings.has_movers();
  const double half_x = movers ? layout.camera_half_x_dynamic : layout.camera_half_x_static;
  const double half_y = layout.camera_half_y;

  if (settings.scenario != SynthScenario::loop) {
    // Wandering: a slow sweep, a medium sway and tremor per axis; amplitudes sum to 0.98 of
    // the free region. The heading turns steadily (7..10 deg/s) plus slow and fast swings.
    for (auto [channel, half] : {std::pair{&x_, half_x}, std::pair{&y_, half_y}}) {
      channel->terms = {term(0.62 * half, 0.025, 0.045), term(0.28 * half, 0.09, 0.16),
                        term(0.08 * half, 0.3, 0.5), term(0.004, 1.1, 1.6)};
    }
    z_.offset = layout.camera_height;
    z_.terms = {term(0.12, 0.03, 0.06), term(0.05, 0.12, 0.2), term(0.003, 1.2, 1.8)};
    yaw_.offset = random.uniform(0.0, kTwoPi);
    yaw_.rate = random.sign() * random.uniform(0.15, 0.2);
    yaw_.terms = {term(random.uniform(0.35, 0.5), 0.04, 0.07), term(0.06, 0.2, 0.35),
                  term(0.004, 1.3, 2.0)};
    pitch_.offset = -0.12;
    pitch_.terms = {term(0.14, 0.03, 0.06), term(0.04, 0.15, 0.3), term(0.003, 1.5, 2.2)};
    roll_.terms = {term(0.05, 0.04, 0.08), term(0.02, 0.2, 0.4), term(0.002, 1.4, 2.1)};
    return;
  }

  // Loop: one revolution over the sequence, plus the revisit. Every sway term makes a whole
  // number of cycles per revolution, so only the tremor and a deliberate drift keep the path
  // from closing exactly, and the revisit retraces the start up to that drift.
  orbit_ = true;
  orbit_period_ = settings.duration() / (1.0 + settings.loop_revisit);
  orbit_radii_ = {half_x - 0.12, half_y - 0.12};
  orbit_start_ = random.uniform(0.0, kTwoPi);
  const double cycle = 1.0 / orbit_period_;  // Hz of one revolution
  const auto periodic = [&](double amplitude, int min_cycles, int max_cycles) {
    return Sinusoid{amplitude, cycle * random.uniform_int(min_cycles, max_cycles),
                    random.uniform(0.0, kTwoPi)};
  };
  const double drift_angle = random.uniform(0.0, kTwoPi);
  for (Channel* channel : {&x_, &y_}) {
    channel->terms = {periodic(0.06, 3, 5), periodic(0.03, 7, 10), term(0.002, 1.1, 1.6)};
  }
  // 0.1 m of drift per revolution, in a random horizontal direction.
  x_.rate = 0.1 * std::cos(drift_angle) * cycle;
  y_.rate = 0.1 * std::sin(drift_angle) * cycle;
  z_.offset = layout.camera_height;
  z_.terms = {periodic(0.08, 2, 4), periodic(0.03, 6, 9), term(0.002, 1.2, 1.8)};
  // Looking outwards and a little ahead of the motion; 0.1 rad (6 deg) of heading drift per
  // revolution.
  yaw_.offset = 0.25;
  yaw_.rate = random.sign() * 0.1 * cycle;
  yaw_.terms = {periodic(0.12, 2, 4), periodic(0.04, 8, 12), term(0.003, 1.3, 2.0)};
  pitch_.offset = -0.1;
  pitch_.terms = {periodic(0.1, 2, 5), periodic(0.03, 7, 11), term(0.002, 1.5, 2.2)};
  roll_.terms = {periodic(0.04, 2, 4), periodic(0.015, 6, 9), term(0.002, 1.4, 2.1)};
}

SE3 CameraPath::pose_at(double time) const {
  Eigen::Vector3d position(x_.at(time), y_.at(time), z_.at(time));
  double yaw = yaw_.at(time);
  if (orbit_) {
    // The revolution slows to 0.4x its mean rate around the start (and so the end), like a
    // person lingering where they began; the progress and its rate match at both ends.
    const double progress = time / orbit_period_;
    const double angle = orbit_start_ + kTwoPi * progress - 0.6 * std::sin(kTwoPi * progress);
    position.x() += orbit_radii_.x() * std::cos(angle);
    position.y() += orbit_radii_.y() * std::sin(angle);
    yaw += angle;
  }
  const double pitch = pitch_.at(time);
  // Optical axis from heading (about world z, up) and elevation; image x to the right
  // (forward x up) and image y down complete a right-handed camera frame.
  const Eigen::Vector3d forward(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                                std::sin(pitch));
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d rotation;
  rotation << right, down, forward;
  rotation = rotation * Eigen::AngleAxisd(roll_.at(time), Eigen::Vector3d::UnitZ()).matrix();
  return {rotation, position};
}

}  // namespace stillslam::synth
