#pragma once
// The measurements trajectory_consistency() scores a trajectory on, taken from a sequence: frame
// pairs (i, i + gap) for i = 0, step, 2 step, ...; in each, ORB keypoints with their depth as
// tracking builds them (depth registered to colour first when the rig has a depth camera),
// matched by appearance alone (Hamming distance, ratio and rotation checks), so no trajectory
// has a say in which matches there are.
#include <cstddef>
#include <memory>
#include <vector>

#include "stillslam/eval/trajectory_consistency.hpp"
#include "stillslam/features/orb_settings.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/map/camera_rig.hpp"

namespace stillslam {

struct FramePairSampling {
  std::size_t gap = 30;   // frames between the two of a pair (1 s at 30 Hz)
  std::size_t step = 10;  // frames between the first frames of consecutive pairs
};

// Throws stillslam::Error for a zero gap or step, a gap the sequence is too short for, and (from
// the dataset) any frame that cannot be read.
std::vector<FramePairMatches> match_frame_pairs(const RgbdDataset& dataset,
                                                const RgbdImageExpectations& expect,
                                                std::shared_ptr<const CameraRig> rig,
                                                const OrbExtractorSettings& orb,
                                                const FramePairSampling& sampling = {});

}  // namespace stillslam
