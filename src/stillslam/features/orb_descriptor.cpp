#include "stillslam/features/orb_descriptor.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace stillslam {

namespace {

// Uniform in (0, 1) straight from the 32-bit engine output: std::uniform_real_distribution and
// std::normal_distribution are implementation-defined, mt19937 itself is not.
double open_unit(std::mt19937& engine) {
  return (static_cast<double>(engine()) + 0.5) / 4294967296.0;
}

cv::Point sample_point(std::mt19937& engine, double sigma) {
  while (true) {
    const double radius = std::sqrt(-2.0 * std::log(open_unit(engine)));
    const double theta = 2.0 * std::numbers::pi * open_unit(engine);
    const cv::Point p(static_cast<int>(std::lround(sigma * radius * std::cos(theta))),
                      static_cast<int>(std::lround(sigma * radius * std::sin(theta))));
    if (p.x * p.x + p.y * p.y <= kBriefTestRadius * kBriefTestRadius) {
      return p;
    }
  }
}

}  // namespace

std::vector<BriefTest> make_brief_pattern(std::uint32_t seed) {
  constexpr int kTests = kOrbDescriptorBytes * 8;
  const double sigma = kOrbPatchSize / 5.0;  // sigma² = S²/25 (BRIEF G II)
  std::mt19937 engine(seed);
  std::vector<BriefTest> pattern;
  pattern.reserve(kTests);
  while (static_cast<int>(pattern.size()) < kTests) {
    BriefTest test{sample_point(engine, sigma), sample_point(engine, sigma)};
    if (test.a != test.b) {  // a test of a pixel against itself carries no information
      pattern.push_back(test);
    }
  }
  return pattern;
}

IntensityCentroid::IntensityCentroid() : umax_(kOrbHalfPatch + 1) {
  // The lattice disc u² + v² <= r²: symmetric under swapping u and v, so the patch is the same
  // set of pixels however the image is rotated by multiples of 90°.
  for (int v = 0; v <= kOrbHalfPatch; ++v) {
    int u = 0;
    while ((u + 1) * (u + 1) + v * v <= kOrbHalfPatch * kOrbHalfPatch) {
      ++u;
    }
    umax_[v] = u;
  }
}

float IntensityCentroid::angle_degrees(const cv::Mat& image, cv::Point centre) const {
  const std::uint8_t* middle = image.ptr<std::uint8_t>(centre.y) + centre.x;
  const auto step = static_cast<std::ptrdiff_t>(image.step1());
  int m10 = 0;
  for (int u = -kOrbHalfPatch; u <= kOrbHalfPatch; ++u) {
    m10 += u * middle[u];
  }
  int m01 = 0;
  // Rows +v and -v together: their m10 contributions add, their m01 ones subtract.
  for (int v = 1; v <= kOrbHalfPatch; ++v) {
    int row_difference = 0;
    const int half_width = umax_[v];
    for (int u = -half_width; u <= half_width; ++u) {
      const int below = middle[u + v * step];
      const int above = middle[u - v * step];
      row_difference += below - above;
      m10 += u * (below + above);
    }
    m01 += v * row_difference;
  }
  return cv::fastAtan2(static_cast<float>(m01), static_cast<float>(m10));
}

void describe_orb(const cv::Mat& blurred, cv::Point centre, float angle_degrees,
                  std::span<const BriefTest> pattern, std::span<std::uint8_t> out) {
  constexpr int kTests = kOrbDescriptorBytes * 8;
  CV_Assert(out.size() >= static_cast<std::size_t>(kOrbDescriptorBytes));
  CV_Assert(pattern.size() >= static_cast<std::size_t>(kTests));
  const float angle = angle_degrees * std::numbers::pi_v<float> / 180.0F;
  const float cos_a = std::cos(angle);
  const float sin_a = std::sin(angle);
  const std::uint8_t* middle = blurred.ptr<std::uint8_t>(centre.y) + centre.x;
  const auto step = static_cast<int>(blurred.step1());
  // Patch coordinates p map to image coordinates centre + R(angle) p. All 512 offsets first, in a
  // branch-free loop the compiler vectorises (rounding half away from zero), then the lookups.
  const auto round_to_int = [](float v) {
    return static_cast<int>(v + (v >= 0.0F ? 0.5F : -0.5F));
  };
  std::array<int, 2 * kTests> offsets{};
  for (int i = 0; i < kTests; ++i) {
    const auto ax = static_cast<float>(pattern[i].a.x);
    const auto ay = static_cast<float>(pattern[i].a.y);
    const auto bx = static_cast<float>(pattern[i].b.x);
    const auto by = static_cast<float>(pattern[i].b.y);
    offsets[2 * i] =
        round_to_int(ax * sin_a + ay * cos_a) * step + round_to_int(ax * cos_a - ay * sin_a);
    offsets[2 * i + 1] =
        round_to_int(bx * sin_a + by * cos_a) * step + round_to_int(bx * cos_a - by * sin_a);
  }
  for (int byte = 0; byte < kOrbDescriptorBytes; ++byte) {
    unsigned bits = 0;
    for (int bit = 0; bit < 8; ++bit) {
      const int test = byte * 8 + bit;
      bits |= static_cast<unsigned>(middle[offsets[2 * test]] < middle[offsets[2 * test + 1]])
              << bit;
    }
    out[byte] = static_cast<std::uint8_t>(bits);
  }
}

}  // namespace stillslam
