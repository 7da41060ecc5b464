#pragma once
// A smooth hand-held camera path through the room's free centre, built from sums of sinusoids
// with random frequencies and phases (slow sweeps, medium sway, small tremor), so it is smooth
// to every order and deterministic from the seed. Speeds are those of a hand-held Kinect:
// about 0.1..0.35 m/s and 10..30 deg/s.
//  - static / dynamic: the camera wanders and turns around the room, looking at the walls,
//    boxes and movers, without ever closing a loop on purpose.
//  - loop: the camera circles the room's centre once, looking outwards, so its path is
//    periodic over the sequence up to a small drift (about 0.1 m and 6 deg); it turns slowest
//    around the start, so the first and last seconds see the same place from similar poses,
//    which a loop closer must detect. With SynthSettings::loop_revisit > 0 the revolution is
//    that much shorter than the sequence and the camera goes on round, seeing its start again.
// The amplitudes sum to at most the free region of RoomLayout, so the camera is never inside or
// next to a box, and every view sees textured surfaces between about 0.5 m and 4.5 m.
#include <vector>

#include <Eigen/Core>

#include "stillslam/geometry/se3.hpp"
#include "stillslam/synth/scene.hpp"
#include "stillslam/synth/synth_settings.hpp"

namespace stillslam::synth {

class CameraPath {
 public:
  CameraPath(const SynthSettings& settings, const RoomLayout& layout);

  // T_world_camera at `time` seconds after the first frame. The camera frame is the usual
  // one: x right, y down, z forward (optical axis).
  [[nodiscard]] SE3 pose_at(double time) const;

 private:
  struct Sinusoid {
    double amplitude = 0.0;
    double frequency = 0.0;  // Hz
    double phase = 0.0;      // rad
  };
  // offset + rate * t + sum of sinusoids.
  struct Channel {
    double offset = 0.0;
    double rate = 0.0;
    std::vector<Sinusoid> terms;
    [[nodiscard]] double at(double time) const;
  };

  bool orbit_ = false;           // loop: the position circles an ellipse once per sequence
  Eigen::Vector2d orbit_radii_;  // m
  double orbit_period_ = 1.0;    // s
  double orbit_start_ = 0.0;     // rad
  Channel x_, y_, z_, yaw_, pitch_, roll_;
};

}  // namespace stillslam::synth
