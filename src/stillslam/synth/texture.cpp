#include "stillslam/synth/texture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "stillslam/util/error.hpp"

namespace stillslam::synth {
namespace {

// Mip level = log2(footprint in texels) + bias. The pyramid's Gaussian and the bilinear lookup
// already blur by about a texel, so without a negative bias the image is softer than a box
// filter over the pixel (what a camera integrates); the test against a supersampled reference
// pins this down.
constexpr double kLodBias = -1.0;

}  // namespace

MipmappedTexture::MipmappedTexture(const cv::Mat& base, double texel_size)
    : texel_size_(texel_size), inverse_texel_size_(1.0 / texel_size) {
  if (base.type() != CV_8UC3 || base.empty()) {
    throw Error("synth texture: base image must be a non-empty CV_8UC3 image");
  }
  levels_.push_back(base);
  // pyrDown keeps texel i of level L+1 centred on texel 2i of level L, which sample() relies on.
  while (levels_.back().cols >= 4 && levels_.back().rows >= 4) {
    cv::Mat down;
    cv::pyrDown(levels_.back(), down,
                cv::Size((levels_.back().cols + 1) / 2, (levels_.back().rows + 1) / 2),
                cv::BORDER_REPLICATE);
    levels_.push_back(down);
  }
}

Eigen::Vector3f MipmappedTexture::bilinear(int level, double x, double y) const {
  const cv::Mat& image = levels_[static_cast<std::size_t>(level)];
  x = std::clamp(x, 0.0, static_cast<double>(image.cols - 1));
  y = std::clamp(y, 0.0, static_cast<double>(image.rows - 1));
  const int x0 = std::min(static_cast<int>(x), std::max(image.cols - 2, 0));
  const int y0 = std::min(static_cast<int>(y), std::max(image.rows - 2, 0));
  const int dx = x0 + 1 < image.cols ? 1 : 0;
  const auto fx = static_cast<float>(x - x0);
  const auto fy = static_cast<float>(y - y0);
  const auto* top = image.ptr<std::uint8_t>(y0) + 3 * x0;
  const auto* bottom = image.ptr<std::uint8_t>(std::min(y0 + 1, image.rows - 1)) + 3 * x0;
  const float w00 = (1.0F - fx) * (1.0F - fy);
  const float w01 = fx * (1.0F - fy);
  const float w10 = (1.0F - fx) * fy;
  const float w11 = fx * fy;
  const int right = 3 * dx;
  return {w00 * top[0] + w01 * top[right] + w10 * bottom[0] + w11 * bottom[right],
          w00 * top[1] + w01 * top[right + 1] + w10 * bottom[1] + w11 * bottom[right + 1],
          w00 * top[2] + w01 * top[right + 2] + w10 * bottom[2] + w11 * bottom[right + 2]};
}

Eigen::Vector3f MipmappedTexture::sample_squared(const Eigen::Vector2d& uv,
                                                 double squared_footprint) const {
  const double x = uv.x() * inverse_texel_size_;
  const double y = uv.y() * inverse_texel_size_;
  const double squared_texels = squared_footprint * inverse_texel_size_ * inverse_texel_size_;
  // Level of detail log2(footprint in texels), from the squared footprint.
  const double lod = std::max(0.0, 0.5 * std::log2(std::max(squared_texels, 1e-12)) + kLodBias);
  const int top_level = static_cast<int>(levels_.size()) - 1;
  if (lod >= top_level) {
    const double scale = std::ldexp(1.0, -top_level);
    return bilinear(top_level, x * scale, y * scale);
  }
  const int lower = static_cast<int>(lod);
  const auto blend = static_cast<float>(lod - lower);
  const double scale = std::ldexp(1.0, -lower);
  const Eigen::Vector3f fine = bilinear(lower, x * scale, y * scale);
  if (blend <= 0.0F) {
    return fine;
  }
  const Eigen::Vector3f coarse = bilinear(lower + 1, x * scale * 0.5, y * scale * 0.5);
  return fine + blend * (coarse - fine);
}

Eigen::Vector3f MipmappedTexture::sample_anisotropic(const Eigen::Vector2d& uv,
                                                     const Eigen::Vector2d& step_x,
                                                     const Eigen::Vector2d& step_y) const {
  const double squared_x = step_x.squaredNorm();
  const double squared_y = step_y.squaredNorm();
  const Eigen::Vector2d& major = squared_x >= squared_y ? step_x : step_y;
  const double squared_major = std::max(squared_x, squared_y);
  const double squared_minor = std::min(squared_x, squared_y);
  // Samples needed so that each covers no more than the short axis (at most kMaxAnisotropy).
  const double ratio = squared_minor > 0.0 ? std::sqrt(squared_major / squared_minor) : 1e9;
  const int samples = std::clamp(static_cast<int>(std::ceil(ratio - 1e-6)), 1, kMaxAnisotropy);
  if (samples == 1) {
    return sample_squared(uv, squared_major);
  }
  const double squared_footprint = std::max(squared_major / (samples * samples), squared_minor);
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int i = 0; i < samples; ++i) {
    const double offset = (i + 0.5) / samples - 0.5;
    sum += sample_squared(uv + offset * major, squared_footprint);
  }
  return sum / static_cast<float>(samples);
}

}  // namespace stillslam::synth
