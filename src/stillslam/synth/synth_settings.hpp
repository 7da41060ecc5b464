#pragma once
// Settings of the synthetic RGB-D sequence generator (`stillslam synth`). Everything that shapes
// the output is here, so a (settings, seed) pair names one sequence byte for byte.
#include <cstdint>
#include <string>
#include <string_view>

#include "stillslam/camera/depth_noise.hpp"
#include "stillslam/camera/pinhole_camera.hpp"

namespace stillslam::synth {

// What happens in the room.
enum class SynthScenario {
  static_scene,  // "static": nothing moves but the camera
  dynamic,       // "dynamic": people-like cylinders and a cart walk across the view
  loop,          // "loop": static room, the camera circles it once and revisits its start
  // "weak_texture": the dynamic scenario's movers in a room whose every static surface (walls,
  // floor, ceiling and boxes) is plain with a few bold straight bands (generate_plain_texture):
  // few corners, strong lines; the walls, floor and ceiling carry a few small textured posters,
  // the only clusters of corners. (Earlier the boxes kept their rich texture, and points tracked
  // as well as lines.)
  weak_texture,
  // "crowd": the dynamic scenario's movers and three more people crossing the room on lanes
  // between the camera's region and the boxes, 0.3..2 m in front of it: movers fill a large
  // share of the view, as when people walk past a robot (the demo's sequence).
  crowd,
};

// "static", "dynamic", "loop", "weak_texture" or "crowd".
std::string_view to_string(SynthScenario scenario);
// Inverse of to_string; throws stillslam::Error naming the value for anything else.
SynthScenario parse_scenario(std::string_view name);

// Kinect-like depth errors, off by default (exact depth). The axial noise model is
// sigma(z) = base + quadratic * (z - 0.4)^2 metres (camera/depth_noise.hpp);
// quantisation is that of a structured-light sensor, uniform in disparity d = bf / z.
struct DepthNoiseSettings {
  bool enabled = false;
  double sigma_base = kKinectSigmaBase;            // m
  double sigma_quadratic = kKinectSigmaQuadratic;  // m per m^2
  double disparity_bf = 0.075 * 580.0;             // Kinect v1 baseline (m) times focal (px)
  double disparity_step = 1.0 / 8.0;               // px: the Kinect reports 1/8-pixel disparities
  double min_depth = 0.45;                         // m: closer surfaces read as 0
  double grazing_cosine = 0.1;                     // |cos(view, normal)| below this reads as 0
};

// Motion blur in the colour images: each is the average of `samples` renders at instants spread
// across an exposure centred on the frame's time, the camera and the movers each where they are
// at that instant (a physically exact box shutter for a rigid scene, people's own motion
// included). Off (0 s) by default. The depth image and the ground truth stay those of the
// mid-exposure instant: a depth camera is a sensor of its own, and TUM's ground truth is the
// frame's time.
struct ExposureSettings {
  double exposure_s = 0.0;
  int samples = 8;  // renders averaged per frame; 8 keep a 20 px streak within 3 px steps
};

// How the sequence is written: TUM RGB-D (colour, depth) or EuRoC stereo (grey cam0/cam1).
enum class SynthLayout { tum, euroc };

// "tum" / "euroc"; parse_layout throws stillslam::Error naming the value for anything else.
std::string_view to_string(SynthLayout layout);
SynthLayout parse_layout(std::string_view name);

struct SynthSettings {
  SynthLayout layout = SynthLayout::tum;
  SynthScenario scenario = SynthScenario::dynamic;
  int frames = 900;
  double fps = 30.0;
  std::uint64_t seed = 1;
  int width = 640;
  int height = 480;
  // TUM fr1-like intrinsics without distortion; pixel centres at integer coordinates.
  double fx = 525.0;
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;
  double depth_factor = 5000.0;     // stored uint16 = round(z * depth_factor), as in TUM
  double max_depth = 7.0;           // m: farther hits are stored as 0 (the room fits inside)
  double start_timestamp = 1000.0;  // s: timestamp of frame 0; frame k is at start + k / fps
  int static_boxes = 6;             // boxes standing along the short walls (some may not fit)
  int moving_objects = 3;           // used by the dynamic, weak_texture and crowd scenarios, 0..3
  // Loop scenario only: the fraction of a revolution the camera goes on after it is back at
  // its start, retracing the first part of the path (0..1). A revisit that long spans several
  // keyframes, as a loop detector that wants consecutive consistent candidates needs; 0 ends
  // the sequence where it began.
  double loop_revisit = 0.0;
  double texel_size = 0.003;       // m: texture resolution on every surface
  bool edge_supersampling = true;  // 2x2 samples for colour where the visible surface changes
  // Mip-mapped, anisotropic texture lookups (anti-aliased); false reads the finest level at the
  // hit point only, which aliases, and exists to measure what the filtering buys.
  bool texture_filtering = true;
  DepthNoiseSettings depth_noise;
  ExposureSettings exposure;
  // EuRoC layout: the right camera sits this far (m) along the left camera's x axis, with the
  // same intrinsics and orientation (a rectified pair).
  double stereo_baseline = 0.1;

  // Throws stillslam::Error naming the field and the problem.
  void validate() const;
  [[nodiscard]] PinholeCamera camera() const;
  // The same field of view at another resolution (intrinsics scaled), for fast tests.
  [[nodiscard]] SynthSettings with_image_size(int new_width, int new_height) const;
  // Duration covered by the frames, frames / fps seconds.
  [[nodiscard]] double duration() const { return frames / fps; }
  // Whether the scenario has people and a cart moving (dynamic, weak_texture, crowd).
  [[nodiscard]] bool has_movers() const {
    return scenario == SynthScenario::crowd ||
           ((scenario == SynthScenario::dynamic || scenario == SynthScenario::weak_texture) &&
            moving_objects > 0);
  }
};

}  // namespace stillslam::synth
