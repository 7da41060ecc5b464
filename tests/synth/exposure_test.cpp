// Motion blur in the synthetic renderer (SynthSettings::exposure): the blurred colour is what
// the camera's motion across the exposure paints, as the enhancement stage's kernel model
// (enhance/motion_blur_kernel) predicts it from the ground-truth motion, and the movers' masks
// cover every pixel they swept.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "stillslam/enhance/blur_measure.hpp"
#include "stillslam/enhance/motion_blur_kernel.hpp"
#include "stillslam/synth/synthetic_sequence.hpp"
#include "stillslam/util/error.hpp"
#include "synth_test_support.hpp"

namespace stillslam::synth {
namespace {

double psnr_in(const cv::Mat& a, const cv::Mat& b, const cv::Rect& area) {
  return cv::PSNR(a(area), b(area));
}

// The twist per second that the kernel model takes: T_cam(t)_cam(0) = exp(t * velocity),
// from the ground truth around `time` (a central difference over 1 ms).
Vector6d ground_truth_velocity(const SyntheticSequence& sequence, double time) {
  constexpr double kStep = 1e-3;
  const SE3 before = sequence.path().pose_at(time - kStep);
  const SE3 after = sequence.path().pose_at(time + kStep);
  return (after.inverse() * before).log() / (2.0 * kStep);
}

SynthSettings blurred_static_room(double exposure_s) {
  // 10 frames a second so that an exposure of up to 100 ms is possible: long enough streaks
  // for the comparison to tell kernels apart.
  SynthSettings settings = fixtures::small_settings(SynthScenario::static_scene, 40, 3);
  settings.fps = 10.0;
  // 6-mm texels build several times faster than the default 3 mm and blur alike: at 320x240 a
  // pixel covers 4-15 mm of wall at 1-4 m, and the blur measure reads 0.189 / 0.241 / 0.366 at
  // the three exposures below (0.181 / 0.245 / 0.374 with 3-mm texels).
  settings.texel_size = 0.006;
  settings.exposure.exposure_s = exposure_s;
  settings.exposure.samples = 16;
  return settings;
}

TEST(SynthExposure, LongerExposuresBlurMore) {
  // The enhancement stage's no-reference blur measure on one frame at three exposures.
  double previous = -1.0;
  for (const double exposure_s : {0.0, 0.04, 0.09}) {
    const SyntheticSequence sequence(blurred_static_room(exposure_s));
    const double blur = measure_blur(sequence.render(25).colour).value();
    EXPECT_GT(blur, previous + 0.02) << exposure_s << " s";
    previous = blur;
  }
}

TEST(SynthExposure, BlurIsTheCameraMotionKernelOfTheGroundTruth) {
  const SyntheticSequence sharp(blurred_static_room(0.0));
  const SyntheticSequence blurred(blurred_static_room(0.09));
  const PinholeCamera camera = sharp.camera();
  // The frame whose centre streaks the longest, so the test does not hinge on one path.
  std::size_t frame = 0;
  MotionBlurKernel kernel;
  const Eigen::Vector2d centre(camera.cx(), camera.cy());
  for (std::size_t k = 1; k < sharp.size() - 1; k += 3) {
    const SynthFrame view = sharp.render(k);
    const double depth =
        view.depth.at<std::uint16_t>(static_cast<int>(camera.cy()), static_cast<int>(camera.cx())) /
        sharp.settings().depth_factor;
    MotionBlurKernel candidate = motion_blur_kernel(
        camera, centre, depth, ground_truth_velocity(sharp, sharp.time_of(k)), 0.09, 32, 1000.0);
    if (candidate.length_px > kernel.length_px) {
      kernel = std::move(candidate);
      frame = k;
    }
  }
  ASSERT_GT(kernel.length_px, 5.0) << "the path should streak the centre by several pixels";

  const SynthFrame sharp_view = sharp.render(frame);
  const SynthFrame blurred_view = blurred.render(frame);
  // Depth and the other channels of the frame are the mid-exposure ones.
  EXPECT_EQ(cv::norm(sharp_view.depth, blurred_view.depth, cv::NORM_INF), 0.0);

  // Near the centre, where the centre's kernel holds: the sharp frame blurred by the predicted
  // kernel is far closer to the rendered blur than the sharp frame is, and than the same
  // streak turned a quarter turn.
  cv::Mat sharp_grey;
  cv::Mat blurred_grey;
  cv::cvtColor(sharp_view.colour, sharp_grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(blurred_view.colour, blurred_grey, cv::COLOR_BGR2GRAY);
  const int half = 24;
  const cv::Rect area(static_cast<int>(camera.cx()) - half, static_cast<int>(camera.cy()) - half,
                      2 * half, 2 * half);
  cv::Mat turned;
  cv::rotate(kernel.psf, turned, cv::ROTATE_90_CLOCKWISE);
  const double predicted = psnr_in(apply_psf(sharp_grey, kernel.psf), blurred_grey, area);
  const double unblurred = psnr_in(sharp_grey, blurred_grey, area);
  const double wrong_direction = psnr_in(apply_psf(sharp_grey, turned), blurred_grey, area);
  EXPECT_GT(predicted, unblurred + 10.0) << "frame " << frame << ", " << kernel.length_px << " px";
  EXPECT_GT(predicted, wrong_direction + 10.0);
}

TEST(SynthExposure, MoverMasksCoverTheWholeSweep) {
  SynthSettings settings = fixtures::small_settings(SynthScenario::dynamic, 120, 1, 160, 120);
  settings.texel_size = 0.05;  // masks only: the solids do not depend on the textures
  const SyntheticSequence sharp(settings);
  settings.exposure.exposure_s = 1.0 / 30.0;
  const SyntheticSequence blurred(settings);
  int frames_with_movers = 0;
  for (std::size_t frame = 0; frame < sharp.size(); frame += 20) {
    const SynthFrame mid = sharp.render(frame);
    const SynthFrame swept = blurred.render(frame);
    cv::Mat outside;
    cv::bitwise_and(mid.mask, ~swept.mask, outside);
    EXPECT_EQ(cv::countNonZero(outside), 0) << "the mid-exposure mask lies in the swept one";
    if (cv::countNonZero(mid.mask) > 0) {
      ++frames_with_movers;
      EXPECT_GE(cv::countNonZero(swept.mask), cv::countNonZero(mid.mask));
    }
  }
  EXPECT_GT(frames_with_movers, 0);
}

TEST(SynthExposure, ExposureLongerThanAFrameIsRefused) {
  SynthSettings settings = fixtures::small_settings(SynthScenario::static_scene, 10);
  settings.exposure.exposure_s = 0.05;  // 30 fps: 33 ms between frames
  EXPECT_THROW(settings.validate(), Error);
  settings.exposure.exposure_s = 0.02;
  settings.exposure.samples = 1;
  EXPECT_THROW(settings.validate(), Error);
}

}  // namespace
}  // namespace stillslam::synth
