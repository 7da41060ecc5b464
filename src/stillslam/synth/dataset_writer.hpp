#pragma once
// Writes a synthetic sequence in the TUM RGB-D layout, so that every reader of TUM folders
// (stillslam's RgbdDataset, TUM's associate.py and evaluate_ate.py, ORB-SLAM2's rgbd_tum) reads
// it unchanged:
//   rgb/<t>.png      8-bit colour; cv::imread returns BGR, the PNG itself stores true RGB
//   depth/<t>.png    16-bit depth, round(z * depth_factor), 0 = no reading
//   masks/<t>.png    8-bit, 255 = pixel of a moving object, 0 = static
//   rgb.txt, depth.txt, masks.txt    "timestamp path" lists with TUM's comment headers
//   associations.txt                 "t rgb/t.png t depth/t.png", as associate.py writes it
//   groundtruth.txt                  "timestamp tx ty tz qx qy qz qw", camera-to-world
//   orbslam_settings.yaml            ORB-SLAM2 settings (Camera.RGB: 1, as in TUM's files:
//                                    ORB-SLAM then greys the imread (BGR) image with RGB
//                                    weights; only the grey weights differ, and consistently)
//   synth.json                       the settings and solids that produced the folder
// Timestamps are start_timestamp + k / fps with 6 decimals. Everything is written into a
// hidden sibling folder first and renamed into place at the end, so the output folder is never
// seen half-written.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

#include "stillslam/synth/synth_settings.hpp"

namespace stillslam::synth {

struct SynthWriteSummary {
  std::filesystem::path directory;
  std::size_t frames = 0;
  std::size_t frames_with_moving_pixels = 0;
  double scene_seconds = 0.0;   // laying out the room and generating its textures
  double frames_seconds = 0.0;  // rendering, encoding and writing every frame
  double total_seconds = 0.0;
};

// Called after each frame with (frames done, total); calls are serialised, from worker threads.
using SynthProgress = std::function<void(std::size_t, std::size_t)>;

// Generates and writes the sequence to `directory`. An existing `directory` is replaced only
// when it is empty or an earlier synth output (it has synth.json); otherwise, and on any I/O
// failure, throws stillslam::Error naming the path. Frames are rendered in parallel (TBB).
SynthWriteSummary write_synthetic_dataset(const SynthSettings& settings,
                                          const std::filesystem::path& directory,
                                          const SynthProgress& progress = {});

// The ORB-SLAM2 settings file for the sequence's camera (OpenCV FileStorage YAML).
std::string orbslam_settings_yaml(const SynthSettings& settings);

// "1000.033333": the timestamp of a frame as written in the lists and file names.
std::string format_timestamp(double timestamp);

}  // namespace stillslam::synth
