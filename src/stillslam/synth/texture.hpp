#pragma once
// A surface texture with its mip pyramid, sampled trilinearly with the pixel's footprint so that
// high-frequency texture never aliases (Williams 1983, "Pyramidal parametrics"): the level is
// log2 of the footprint in texels, and each level is a Gaussian pyrDown of the one below.
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace stillslam::synth {

class MipmappedTexture {
 public:
  MipmappedTexture() = default;
  // `base` is CV_8UC3 (BGR); `texel_size` is the metres one texel covers.
  MipmappedTexture(const cv::Mat& base, double texel_size);

  // Colour (BGR, 0..255) at surface coordinates `uv` (metres from the texture's corner),
  // low-passed to a footprint of `footprint` metres (the larger side of the pixel on the surface).
  // Coordinates outside the texture clamp to its border.
  [[nodiscard]] Eigen::Vector3f sample(const Eigen::Vector2d& uv, double footprint) const {
    return sample_squared(uv, footprint * footprint);
  }
  // The pixel's footprint as the surface steps (metres) of one pixel along image x and y.
  // Elongated footprints (surfaces seen at grazing angles) are covered by up to
  // kMaxAnisotropy samples along the long axis, each filtered to the short one, so the floor
  // stays sharp across the view instead of being blurred to its longest extent.
  [[nodiscard]] Eigen::Vector3f sample_anisotropic(const Eigen::Vector2d& uv,
                                                   const Eigen::Vector2d& step_x,
                                                   const Eigen::Vector2d& step_y) const;
  static constexpr int kMaxAnisotropy = 4;

  // The same with the footprint given squared (saves the renderer a square root).
  [[nodiscard]] Eigen::Vector3f sample_squared(const Eigen::Vector2d& uv,
                                               double squared_footprint) const;

  [[nodiscard]] double texel_size() const { return texel_size_; }
  [[nodiscard]] int levels() const { return static_cast<int>(levels_.size()); }
  [[nodiscard]] const cv::Mat& level(int index) const { return levels_.at(index); }

 private:
  [[nodiscard]] Eigen::Vector3f bilinear(int level, double x, double y) const;

  std::vector<cv::Mat> levels_;
  double texel_size_ = 1.0;
  double inverse_texel_size_ = 1.0;
};

}  // namespace stillslam::synth
