#pragma once
// What a stereo run needs before its first frame: the rectification of its pair, taken from
// the settings or the dataset as Stereo.calibration says, and the settings' camera and bf
// replaced by the rectified ones (tracking sees only the rectified pinhole).
#include <optional>

#include "stillslam/camera/stereo_rectification.hpp"
#include "stillslam/geometry/stamped_pose.hpp"
#include "stillslam/io/euroc_dataset.hpp"
#include "stillslam/settings/settings.hpp"

namespace stillslam {

// Throws Error naming the settings file or the sensor.yaml for a calibration that is missing
// (Camera2.* without Stereo.T_c1_c2, a rectified pair without Camera.bf / Stereo.b), broken
// (see StereoRectification) or of another image size than the dataset's images.
StereoRectification setup_stereo(Settings& settings, const EurocDataset& dataset);

// The trajectory of the original left camera from that of the rectified one (they differ by
// the rectifying rotation): every pose times left_from_rectified()^-1.
Trajectory in_left_camera(Trajectory trajectory, const StereoRectification& rectification);

}  // namespace stillslam
