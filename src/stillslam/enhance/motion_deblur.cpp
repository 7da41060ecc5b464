#include "stillslam/enhance/motion_deblur.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "stillslam/enhance/cepstral_streak.hpp"
#include "stillslam/enhance/median_depth.hpp"
#include "stillslam/enhance/motion_blur_kernel.hpp"
#include "stillslam/enhance/streak_velocity.hpp"
#include "stillslam/enhance/wiener_deconvolution.hpp"

namespace stillslam {
namespace {

// Blending weights of a tile that reaches `margin` pixels past its core on every side inside
// the image: 1 over the core, ramps over the 2 * margin where it overlaps a neighbour, whose
// opposite ramp makes the two sum to 1. Where the tile meets the image border there is no
// neighbour, and no ramp.
cv::Mat blend_weights(const cv::Rect& area, const cv::Size& image, int margin) {
  const auto ramp = [margin](int position, int start, int end, int limit) {
    float weight = 1.0F;
    if (start > 0) {
      weight = std::min(weight, (position - start + 0.5F) / (2.0F * margin));
    }
    if (end < limit) {
      weight = std::min(weight, (end - position - 0.5F) / (2.0F * margin));
    }
    return std::clamp(weight, 1e-4F, 1.0F);
  };
  cv::Mat weights(area.size(), CV_32F);
  for (int y = 0; y < area.height; ++y) {
    const float wy = ramp(area.y + y, area.y, area.y + area.height, image.height);
    for (int x = 0; x < area.width; ++x) {
      weights.at<float>(y, x) = wy * ramp(area.x + x, area.x, area.x + area.width, image.width);
    }
  }
  return weights;
}

}  // namespace

MotionDeblurrer::MotionDeblurrer(const PinholeCamera& camera, const DeblurSettings& settings)
    : camera_(camera), settings_(settings) {}

DeblurOutcome MotionDeblurrer::enhance(const cv::Mat& image, const cv::Mat& depth_m,
                                       const std::optional<Vector6d>& velocity) {
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1) {
    throw std::invalid_argument("MotionDeblurrer: the image must be 8-bit BGR or grey");
  }
  if (!depth_m.empty() && (depth_m.type() != CV_32F || depth_m.size() != image.size())) {
    throw std::invalid_argument("MotionDeblurrer: depth must be CV_32F metres of the image's size");
  }
  DeblurOutcome outcome;
  outcome.image = image;
  outcome.blur = measure_blur(image, settings_.blur_measure);
  if (!settings_.enabled || !velocity || outcome.blur.value() < settings_.blur_threshold) {
    return outcome;
  }
  const double exposure_s = settings_.exposure_ms * 1e-3;
  const double frame_depth = median_depth(depth_m, cv::Rect(0, 0, image.cols, image.rows))
                                 .value_or(settings_.fallback_depth_m);

  // The luminance is split off only once some tile needs it: a blurred frame whose predicted
  // kernels are all too short returns before (with the predicted kernels alone).
  cv::Mat luminance;
  cv::Mat colour_planes[3];
  const auto split_luminance = [&] {
    if (!luminance.empty()) {
      return;
    }
    if (image.channels() == 3) {
      cv::Mat ycrcb;
      cv::cvtColor(image, ycrcb, cv::COLOR_BGR2YCrCb);
      cv::split(ycrcb, colour_planes);
      colour_planes[0].convertTo(luminance, CV_32F);
    } else {
      image.convertTo(luminance, CV_32F);
    }
  };
  // Each tile reaches kBlendMargin pixels into its neighbours, where the two blend: enough to
  // hide the step between two neighbouring kernels, small enough to cost little.
  constexpr int kBlendMargin = 8;
  const int tile_w = (image.cols + settings_.tiles_x - 1) / settings_.tiles_x;
  const int tile_h = (image.rows + settings_.tiles_y - 1) / settings_.tiles_y;
  const int margin = std::min({kBlendMargin, tile_w / 2, tile_h / 2});
  struct TileKernel {
    cv::Rect area;           // the core and its blending margin, inside the image
    Eigen::Vector2d centre;  // the core's centre, where the kernel is drawn
    double depth;            // the core's median depth
    MotionBlurKernel kernel;
  };
  std::vector<TileKernel> tiles;
  for (int ty = 0; ty < settings_.tiles_y; ++ty) {
    for (int tx = 0; tx < settings_.tiles_x; ++tx) {
      const cv::Rect core(tx * tile_w, ty * tile_h, tile_w, tile_h);
      const cv::Rect area =
          cv::Rect(core.x - margin, core.y - margin, tile_w + 2 * margin, tile_h + 2 * margin) &
          cv::Rect(0, 0, image.cols, image.rows);
      const cv::Rect inside = core & cv::Rect(0, 0, image.cols, image.rows);
      tiles.push_back({area,
                       {inside.x + inside.width / 2.0, inside.y + inside.height / 2.0},
                       median_depth(depth_m, inside).value_or(frame_depth),
                       {}});
    }
  }
  const auto draw_kernels = [&](const Vector6d& tile_velocity) {
    outcome.longest_kernel_px = 0.0;
    for (TileKernel& tile : tiles) {
      tile.kernel = motion_blur_kernel(camera_, tile.centre, tile.depth, tile_velocity, exposure_s,
                                       settings_.kernel_samples, settings_.max_kernel_px);
      outcome.longest_kernel_px = std::max(outcome.longest_kernel_px, tile.kernel.length_px);
    }
  };
  draw_kernels(*velocity);
  if (settings_.refine_kernel && outcome.longest_kernel_px >= settings_.min_kernel_px) {
    split_luminance();
    std::vector<StreakObservation> streaks;
    for (const TileKernel& tile : tiles) {
      if (tile.kernel.length_px < settings_.min_kernel_px) {
        continue;
      }
      if (const auto streak = find_cepstral_streak(luminance(tile.area), kernel_extent(tile.kernel),
                                                   settings_.streak)) {
        streaks.push_back({tile.centre, tile.depth, streak->extent});
      }
    }
    const auto refined = refine_velocity_from_streaks(camera_, streaks, *velocity, exposure_s,
                                                      settings_.streak_velocity);
    if (!refined) {
      outcome.longest_kernel_px = 0.0;
      return outcome;
    }
    draw_kernels(*refined);
  }
  if (outcome.longest_kernel_px < settings_.min_kernel_px) {
    return outcome;
  }

  split_luminance();
  // The luminance mirrored at the image's borders by the longest kernel's reach, so that every
  // tile is deconvolved with real pixels (or their mirror image at the border) around it.
  int reach = 0;
  for (const auto& tile : tiles) {
    reach = std::max({reach, tile.kernel.psf.cols, tile.kernel.psf.rows});
  }
  cv::Mat padded;
  cv::copyMakeBorder(luminance, padded, reach, reach, reach, reach, cv::BORDER_REFLECT);
  cv::Mat sum = cv::Mat::zeros(image.size(), CV_32F);
  cv::Mat weight_sum = cv::Mat::zeros(image.size(), CV_32F);
  for (const auto& tile : tiles) {
    cv::Mat restored = luminance(tile.area);
    if (tile.kernel.length_px >= settings_.min_kernel_px) {
      const cv::Rect context(tile.area.x, tile.area.y, tile.area.width + 2 * reach,
                             tile.area.height + 2 * reach);  // in `padded`
      const cv::Mat deconvolved =
          wiener_deconvolve(padded(context), tile.kernel.psf, settings_.noise_to_signal, false);
      restored = deconvolved(cv::Rect(reach, reach, tile.area.width, tile.area.height));
    }
    const cv::Mat weights = blend_weights(tile.area, image.size(), margin);
    cv::Mat weighted;
    cv::multiply(restored, weights, weighted);
    sum(tile.area) += weighted;
    weight_sum(tile.area) += weights;
  }
  cv::Mat restored;
  cv::divide(sum, weight_sum, restored);
  cv::Mat restored_8u;
  restored.convertTo(restored_8u, CV_8U);  // saturates: ringing beyond 0..255 is clipped
  if (image.channels() == 3) {
    colour_planes[0] = restored_8u;
    cv::Mat ycrcb;
    cv::merge(colour_planes, 3, ycrcb);
    cv::Mat enhanced;  // a new buffer: outcome.image still shares the caller's pixels
    cv::cvtColor(ycrcb, enhanced, cv::COLOR_YCrCb2BGR);
    outcome.image = enhanced;
  } else {
    outcome.image = restored_8u;
  }
  outcome.enhanced = true;
  return outcome;
}

}  // namespace stillslam
