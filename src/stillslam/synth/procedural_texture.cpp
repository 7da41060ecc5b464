#include "stillslam/synth/procedural_texture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "stillslam/synth/random.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam::synth {
namespace {

// Sub-pixel precision of OpenCV's drawing functions: coordinates are in 1/16 texel.
constexpr int kDrawShift = 4;
constexpr double kDrawScale = 1 << kDrawShift;

struct Octave {
  double spacing;    // m between lattice points
  double amplitude;  // relative weight
};

// Value noise: a lattice of uniform values in [-1, 1], upsampled bicubically, summed over octaves.
cv::Mat fractal_noise(cv::Size size, double texel_size, std::uint64_t key,
                      const std::vector<Octave>& octaves) {
  cv::Mat sum = cv::Mat::zeros(size, CV_32F);
  for (std::size_t index = 0; index < octaves.size(); ++index) {
    const double spacing = octaves[index].spacing / texel_size;  // texels
    if (spacing < 1.5) {
      continue;  // finer than the texture resolves
    }
    const int lattice_cols = static_cast<int>(std::ceil(size.width / spacing)) + 4;
    const int lattice_rows = static_cast<int>(std::ceil(size.height / spacing)) + 4;
    cv::Mat lattice(lattice_rows, lattice_cols, CV_32F);
    RandomStream random(derive_key(key, index));
    for (int r = 0; r < lattice_rows; ++r) {
      auto* row = lattice.ptr<float>(r);
      for (int c = 0; c < lattice_cols; ++c) {
        row[c] = static_cast<float>(random.uniform(-1.0, 1.0));
      }
    }
    cv::Mat upsampled;
    cv::resize(lattice, upsampled,
               cv::Size(static_cast<int>(std::ceil(lattice_cols * spacing)),
                        static_cast<int>(std::ceil(lattice_rows * spacing))),
               0.0, 0.0, cv::INTER_CUBIC);
    // Skip the first lattice cells, where the upsampling sees the lattice border.
    const int offset = static_cast<int>(2.0 * spacing);
    cv::scaleAdd(upsampled(cv::Rect(offset, offset, size.width, size.height)),
                 octaves[index].amplitude, sum, sum);
  }
  return sum;
}

// A colour from hue (0..1), saturation and value, as BGR 0..1.
cv::Vec3f hsv_colour(double hue, double saturation, double value) {
  const double h = std::fmod(hue, 1.0) * 6.0;
  const double c = value * saturation;
  const double x = c * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0));
  std::array<double, 3> rgb{};
  switch (static_cast<int>(h)) {
    case 0:
      rgb = {c, x, 0};
      break;
    case 1:
      rgb = {x, c, 0};
      break;
    case 2:
      rgb = {0, c, x};
      break;
    case 3:
      rgb = {0, x, c};
      break;
    case 4:
      rgb = {x, 0, c};
      break;
    default:
      rgb = {c, 0, x};
      break;
  }
  const double m = value - c;
  return {static_cast<float>(rgb[2] + m), static_cast<float>(rgb[1] + m),
          static_cast<float>(rgb[0] + m)};
}

cv::Scalar random_colour(RandomStream& random, double min_value, double max_value) {
  const cv::Vec3f bgr =
      hsv_colour(random.uniform(), random.uniform(0.0, 0.85), random.uniform(min_value, max_value));
  return {bgr[0] * 255.0, bgr[1] * 255.0, bgr[2] * 255.0};
}

// Mostly quite dark or quite light, so shapes stand out of the noise in grey as well.
cv::Scalar contrasting_colour(RandomStream& random) {
  return random.uniform() < 0.5 ? random_colour(random, 0.05, 0.35)
                                : random_colour(random, 0.65, 1.0);
}

cv::Point to_draw_point(double x_texels, double y_texels) {
  return {static_cast<int>(std::lround(x_texels * kDrawScale)),
          static_cast<int>(std::lround(y_texels * kDrawScale))};
}

void draw_rotated_rectangle(cv::Mat& image, double x, double y, double half_long, double half_short,
                            double angle, const cv::Scalar& colour) {
  const double ca = std::cos(angle);
  const double sa = std::sin(angle);
  const std::array<cv::Point, 4> corners{
      to_draw_point(x + ca * half_long - sa * half_short, y + sa * half_long + ca * half_short),
      to_draw_point(x - ca * half_long - sa * half_short, y - sa * half_long + ca * half_short),
      to_draw_point(x - ca * half_long + sa * half_short, y - sa * half_long - ca * half_short),
      to_draw_point(x + ca * half_long + sa * half_short, y + sa * half_long - ca * half_short)};
  cv::fillConvexPoly(image, corners.data(), 4, colour, cv::LINE_AA, kDrawShift);
}

void draw_triangle(cv::Mat& image, double x, double y, double size, RandomStream& random,
                   const cv::Scalar& colour) {
  std::array<cv::Point, 3> corners;
  const double start = random.uniform(0.0, 2.0 * std::numbers::pi);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const double angle =
        start + static_cast<double>(i) * 2.0 * std::numbers::pi / 3.0 + random.uniform(-0.4, 0.4);
    const double radius = size * random.uniform(0.7, 1.3);
    corners[i] = to_draw_point(x + radius * std::cos(angle), y + radius * std::sin(angle));
  }
  cv::fillConvexPoly(image, corners.data(), 3, colour, cv::LINE_AA, kDrawShift);
}

// Random bars, triangles, blobs, lines and a few checker patches. Sizes follow a scale-invariant
// ("dead leaves") law: each halving of the size brings four times as many shapes, so every
// viewing distance from 0.5 m to 4 m finds corners of a few pixels to a few tens of pixels
// with similar density and contrast, which spreads FAST/ORB responses over the whole image.
void draw_shapes(cv::Mat& image, double texel_size, std::uint64_t key) {
  RandomStream random(key);
  const double area = image.cols * image.rows * texel_size * texel_size;
  const auto count = [&](double per_square_metre) {
    return static_cast<int>(std::lround(per_square_metre * area));
  };
  const double metre = 1.0 / texel_size;  // texels per metre

  const int checker_patches = count(1.0);
  for (int i = 0; i < checker_patches; ++i) {
    const double x = random.uniform(0.0, image.cols);
    const double y = random.uniform(0.0, image.rows);
    const int cells = random.uniform_int(3, 5);
    const double cell = random.uniform(0.02, 0.05) * metre;
    const cv::Scalar light = random_colour(random, 0.55, 0.85);
    const cv::Scalar dark = random_colour(random, 0.15, 0.4);
    for (int r = 0; r < cells; ++r) {
      for (int c = 0; c < cells; ++c) {
        cv::rectangle(image, to_draw_point(x + c * cell, y + r * cell),
                      to_draw_point(x + (c + 1) * cell - 1, y + (r + 1) * cell - 1),
                      ((r + c) % 2 == 0) ? light : dark, cv::FILLED, cv::LINE_AA, kDrawShift);
      }
    }
  }

  // Octaves of shape size from 8 cm down to 1 cm (half extents), densest at the smallest; each
  // octave covers roughly a fifth of the surface.
  for (double size = 0.08; size >= 0.0099; size *= 0.5) {
    const int shapes = count(0.15 / (size * size));
    const double size_texels = size * metre;
    for (int i = 0; i < shapes; ++i) {
      const double x = random.uniform(0.0, image.cols);
      const double y = random.uniform(0.0, image.rows);
      const double scale = size_texels * random.uniform(0.5, 1.0);
      const cv::Scalar colour = contrasting_colour(random);
      const double kind = random.uniform();
      if (kind < 0.45) {
        draw_rotated_rectangle(image, x, y, scale, scale * random.uniform(0.25, 0.9),
                               random.uniform(0.0, std::numbers::pi), colour);
      } else if (kind < 0.7) {
        draw_triangle(image, x, y, scale, random, colour);
      } else if (kind < 0.92) {
        const cv::Size axes(static_cast<int>(scale * kDrawScale),
                            static_cast<int>(scale * random.uniform(0.4, 1.0) * kDrawScale));
        cv::ellipse(image, to_draw_point(x, y), axes, random.uniform(0.0, 180.0), 0.0, 360.0,
                    colour, cv::FILLED, cv::LINE_AA, kDrawShift);
      } else {
        const double angle = random.uniform(0.0, 2.0 * std::numbers::pi);
        const double length = 3.0 * scale;
        const int thickness = std::max(1, static_cast<int>(0.2 * scale));
        cv::line(image, to_draw_point(x, y),
                 to_draw_point(x + length * std::cos(angle), y + length * std::sin(angle)), colour,
                 thickness, cv::LINE_AA, kDrawShift);
      }
    }
  }
}

cv::Size texture_size(const ProceduralTextureSpec& spec) {
  if (!(spec.width > 0.0 && spec.height > 0.0 && spec.texel_size > 0.0)) {
    throw Error("synth texture: width, height and texel_size must be positive");
  }
  return {static_cast<int>(std::ceil(spec.width / spec.texel_size)) + 1,
          static_cast<int>(std::ceil(spec.height / spec.texel_size)) + 1};
}

}  // namespace

cv::Mat generate_plain_texture(const ProceduralTextureSpec& spec) {
  const cv::Size size = texture_size(spec);
  RandomStream random(derive_key(spec.key, 0));
  const cv::Vec3f colour =
      hsv_colour(random.uniform(), random.uniform(0.1, 0.4), random.uniform(0.6, 0.85));
  // +-2 % shading over metres: a few grey levels, no corners.
  const cv::Mat shading =
      fractal_noise(size, spec.texel_size, derive_key(spec.key, 1), {{1.5, 1.0}, {0.7, 0.5}});
  cv::Mat image(size, CV_8UC3);
  for (int r = 0; r < size.height; ++r) {
    const auto* shade_row = shading.ptr<float>(r);
    auto* out = image.ptr<cv::Vec3b>(r);
    for (int c = 0; c < size.width; ++c) {
      const float light = 1.0F + 0.02F * shade_row[c];
      for (int k = 0; k < 3; ++k) {
        out[c][k] = cv::saturate_cast<std::uint8_t>(colour[k] * light * 255.0F);
      }
    }
  }
  // Bands 3..8 cm wide, a fifth to four fifths across: two or three along u, one or two along v.
  const double metre = 1.0 / spec.texel_size;
  const auto band = [&](bool along_u) {
    const double extent = along_u ? size.height : size.width;
    const double centre = random.uniform(0.2, 0.8) * extent;
    const double half_width = 0.5 * random.uniform(0.03, 0.08) * metre;
    const cv::Scalar dark = random_colour(random, 0.08, 0.3);
    const cv::Point from = along_u ? to_draw_point(-1.0, centre - half_width)
                                   : to_draw_point(centre - half_width, -1.0);
    const cv::Point to = along_u ? to_draw_point(size.width + 1.0, centre + half_width)
                                 : to_draw_point(centre + half_width, size.height + 1.0);
    cv::rectangle(image, from, to, dark, cv::FILLED, cv::LINE_AA, kDrawShift);
  };
  const int along_u = random.uniform_int(2, 3);
  const int along_v = random.uniform_int(1, 2);
  for (int i = 0; i < along_u; ++i) {
    band(true);
  }
  for (int i = 0; i < along_v; ++i) {
    band(false);
  }
  // A few small richly textured patches (posters, notices): one per 3 m^2 of surface, none on
  // faces under 3 m^2 (boxes). They hold the only clusters of corners, so points see a few
  // dozen keypoints in a view where the bands and edges give lines.
  const int posters = static_cast<int>(spec.width * spec.height / 3.0);
  for (int i = 0; i < posters; ++i) {
    const ProceduralTextureSpec poster{random.uniform(0.25, 0.4), random.uniform(0.2, 0.3),
                                       spec.texel_size, derive_key(spec.key, 2 + i)};
    const cv::Mat patch = generate_procedural_texture(poster);
    if (patch.cols >= size.width || patch.rows >= size.height) {
      continue;
    }
    const int x = random.uniform_int(0, size.width - patch.cols - 1);
    const int y = random.uniform_int(0, size.height - patch.rows - 1);
    patch.copyTo(image(cv::Rect(x, y, patch.cols, patch.rows)));
  }
  return image;
}

cv::Mat generate_procedural_texture(const ProceduralTextureSpec& spec) {
  const cv::Size size = texture_size(spec);
  RandomStream random(derive_key(spec.key, 0));

  // Luminance detail: roughly equal energy per octave down to 1.25 cm, then tapering, so
  // corners exist at every scale a 640x480 camera resolves between 0.5 m and 4 m.
  const cv::Mat luminance = fractal_noise(size, spec.texel_size, derive_key(spec.key, 1),
                                          {{0.4, 0.5},
                                           {0.2, 0.55},
                                           {0.1, 0.6},
                                           {0.05, 0.6},
                                           {0.025, 0.55},
                                           {0.0125, 0.45},
                                           {0.00625, 0.3}});
  // Slow palette mixing and a crisp second-colour layer (thresholded, so it has sharp edges).
  const cv::Mat mixing =
      fractal_noise(size, spec.texel_size, derive_key(spec.key, 2), {{0.8, 1.0}, {0.4, 0.5}});
  const cv::Mat patches = fractal_noise(size, spec.texel_size, derive_key(spec.key, 3),
                                        {{0.15, 1.0}, {0.07, 0.5}, {0.035, 0.25}});

  const double base_hue = random.uniform();
  const cv::Vec3f colour_a =
      hsv_colour(base_hue, random.uniform(0.2, 0.7), random.uniform(0.6, 0.95));
  const cv::Vec3f colour_b = hsv_colour(base_hue + random.uniform(0.15, 0.5),
                                        random.uniform(0.2, 0.8), random.uniform(0.35, 0.8));
  const cv::Vec3f colour_c =
      hsv_colour(random.uniform(), random.uniform(0.3, 0.9), random.uniform(0.1, 0.95));
  const double patch_threshold = random.uniform(0.2, 0.45);
  const auto luminance_gain = static_cast<float>(random.uniform(1.2, 1.6));

  cv::Mat image(size, CV_8UC3);
  for (int r = 0; r < size.height; ++r) {
    const auto* lum_row = luminance.ptr<float>(r);
    const auto* mix_row = mixing.ptr<float>(r);
    const auto* patch_row = patches.ptr<float>(r);
    auto* out = image.ptr<cv::Vec3b>(r);
    for (int c = 0; c < size.width; ++c) {
      const float mix = std::clamp(0.5F + 0.8F * mix_row[c], 0.0F, 1.0F);
      cv::Vec3f colour = colour_a * (1.0F - mix) + colour_b * mix;
      // A narrow smooth step keeps the patch edges sharp yet anti-aliased.
      const float patch =
          std::clamp((patch_row[c] - static_cast<float>(patch_threshold)) * 12.0F, 0.0F, 1.0F);
      colour = colour * (1.0F - patch) + colour_c * patch;
      const float light = std::clamp(0.55F + luminance_gain * 0.5F * lum_row[c], 0.08F, 1.35F);
      for (int k = 0; k < 3; ++k) {
        out[c][k] = cv::saturate_cast<std::uint8_t>(colour[k] * light * 255.0F);
      }
    }
  }
  draw_shapes(image, spec.texel_size, derive_key(spec.key, 4));
  return image;
}

}  // namespace stillslam::synth
