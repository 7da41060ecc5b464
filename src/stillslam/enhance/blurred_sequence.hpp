#pragma once
// A blurred copy of a real RGB-D sequence (issue 12, item 5): every colour frame re-rendered as
// if the shutter had stayed open for `exposure_s` while the camera moved along its ground truth
// (exposure_blur), centred on the frame's timestamp; depth, ground truth and settings are the
// original's. The copy is a TUM-layout folder `stillslam run` reads: rgb/*.png, an
// associations.txt naming the blurred colour and the original depth files, groundtruth.txt,
// orbslam_settings.yaml, and blur.json saying how it was made.
#include <cstddef>
#include <filesystem>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/io/rgbd_dataset.hpp"

namespace stillslam {

struct BlurredSequenceSettings {
  double exposure_s = 0.02;  // the shutter time rendered
  int samples = 16;          // camera poses averaged across it
};

struct BlurredSequenceReport {
  std::size_t frames = 0;
  std::size_t blurred = 0;  // the rest lie outside the ground truth's time span: left sharp
  std::size_t masks = 0;    // ground-truth masks listed in the copy's masks.txt
};

// `settings_file` is copied beside the images as orbslam_settings.yaml. Errors name the
// dataset (no ground truth) or the file that cannot be written.
BlurredSequenceReport write_blurred_sequence(const RgbdDataset& dataset,
                                             const RgbdImageExpectations& expect,
                                             const PinholeCamera& camera,
                                             const std::filesystem::path& settings_file,
                                             const BlurredSequenceSettings& settings,
                                             const std::filesystem::path& out);

}  // namespace stillslam
