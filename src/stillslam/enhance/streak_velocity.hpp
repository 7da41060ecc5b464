#pragma once
// The camera's velocity during the exposure, refined from the straight streaks some tiles of
// the frame show (enhance/cepstral_streak) around the constant-velocity prediction. Deblurring
// only the tiles that show a streak leaves the frame's other tiles blurred, and two frames
// deblurred in different places match worse than two left alone (bench/deblur_oracle), so the
// streaks are used to correct the one velocity that draws every tile's kernel. A hand-held
// camera's blur is mostly its rotation (a turn of 1 degree moves the image by 9 px at 525 px
// focal length, a step of 1 cm by 2.6 px at 2 m), so the rotation is refitted and the predicted
// translation kept: each streak gives two equations, the rotation has three unknowns.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/enhance/enhance_settings.hpp"
#include "stillslam/geometry/se3.hpp"

namespace stillslam {

struct StreakObservation {
  Eigen::Vector2d pixel;   // where the streak was seen (the tile's centre)
  double depth = 0.0;      // metres, the tile's median depth
  Eigen::Vector2d extent;  // the streak's start-to-end offset, pixels; its sign is arbitrary
};

// The image motion (pixels per second) of the point seen at `pixel` with `depth` under the
// twist `velocity` (translation first; points move from the camera at mid-exposure into the
// camera t seconds later as exp(t * velocity)), and its derivative by the rotation part.
struct ImageMotion {
  Eigen::Vector2d rate;
  Eigen::Matrix<double, 2, 3> by_rotation;
};
[[nodiscard]] ImageMotion image_motion(const PinholeCamera& camera, const Eigen::Vector2d& pixel,
                                       double depth, const Vector6d& velocity);

// `predicted` with its rotation refitted to the streaks over `exposure_s` (least squares, each
// streak's sign taken as the one nearer the prediction's, outliers dropped and the fit
// repeated), or nothing when fewer than min_streaks agree.
[[nodiscard]] std::optional<Vector6d> refine_velocity_from_streaks(
    const PinholeCamera& camera, const std::vector<StreakObservation>& streaks,
    const Vector6d& predicted, double exposure_s, const StreakVelocitySettings& settings);

}  // namespace stillslam
