#pragma once
// The text files of a synthetic sequence written in EuRoC's ASL layout (dataset_writer writes
// the images): what EurocDataset, its sensor.yaml reader and ORB-SLAM's stereo examples read.
//   mav0/cam0/data/<ns>.png, mav0/cam1/data/<ns>.png   8-bit grey, the rectified pair
//   mav0/cam0/data.csv, mav0/cam1/data.csv             "#timestamp [ns],filename"
//   mav0/cam0/sensor.yaml, mav0/cam1/sensor.yaml       pinhole, zero radial-tangential
//                                                      distortion, T_BS (body = cam0)
//   mav0/state_groundtruth_estimate0/data.csv          cam0's pose (p_RS_R, q_RS w x y z, and
//                                                      zero velocities and biases)
//   orbslam_settings.yaml                              ORB-SLAM2 stereo settings (Camera.bf)
#include <cstdint>
#include <string>
#include <vector>

#include "stillslam/geometry/se3.hpp"
#include "stillslam/synth/synthetic_sequence.hpp"

namespace stillslam::synth {

// Nanoseconds of a frame's timestamp, as the file names and data.csv give it.
std::int64_t euroc_nanoseconds(double timestamp);

std::string euroc_image_list(const std::vector<std::int64_t>& nanoseconds);
// `body_from_camera`: T_BS of the camera (identity for cam0).
std::string euroc_sensor_yaml(const SynthSettings& settings, const SE3& body_from_camera,
                              const std::string& comment);
std::string euroc_ground_truth(const SyntheticSequence& sequence,
                               const std::vector<std::int64_t>& nanoseconds);
// ORB-SLAM2 stereo settings of the pair: Camera.* and Camera.bf = fx * baseline, ThDepth.
std::string stereo_orbslam_settings_yaml(const SynthSettings& settings);

}  // namespace stillslam::synth
