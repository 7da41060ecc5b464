#include "stillslam/features/lbd_descriptor.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// One LSR row's accumulated gradients (section 3.2): the positive and negative parts of the
// components along d_perp and along d_L, summed over the row's pixels.
struct RowSums {
  float perp_positive = 0.0F;
  float perp_negative = 0.0F;
  float along_positive = 0.0F;
  float along_negative = 0.0F;
};

// Each dimension of the normalised descriptor is capped at this value before re-normalising,
// against non-linear illumination changes (the paper's 0.4).
constexpr float kCap = 0.4F;

struct BandPair {
  int first;
  int second;
};

// The 32 band pairs of the binary string: all 36 pairs of the 9 bands but the 4 furthest apart
// ((0, 8), (0, 7), (1, 8) and the middle one of distance 6, (1, 7)), nearest first. Bands far
// apart share no rows and see the most unrelated texture; the choice is symmetric under
// reversing the bands.
constexpr std::array<BandPair, kLbdBytes> band_pairs() {
  std::array<BandPair, kLbdBytes> pairs{};
  int count = 0;
  for (int distance = 1; distance < kLbdBands; ++distance) {
    for (int first = 0; first + distance < kLbdBands; ++first) {
      const int second = first + distance;
      const bool furthest = distance >= 7 || (first == 1 && second == 7);
      if (!furthest) {
        pairs[static_cast<std::size_t>(count++)] = {first, second};
      }
    }
  }
  return pairs;
}

constexpr std::array<BandPair, kLbdBytes> kBandPairs = band_pairs();
static_assert(kBandPairs.back().second != 0, "32 band pairs fill the 256 bits");

// Scales the four values at `first`, `first` + 1, .. of every band (the means: 0, the
// deviations: 4; or all 8 for the whole vector) to unit norm; left as they are when all zero.
void normalise(std::array<float, kLbdFloatSize>& lbd, int first, int count) {
  float squared = 0.0F;
  for (int j = 0; j < kLbdBands; ++j) {
    for (int c = first; c < first + count; ++c) {
      squared += lbd[static_cast<std::size_t>(j * kLbdBandValues + c)] *
                 lbd[static_cast<std::size_t>(j * kLbdBandValues + c)];
    }
  }
  const float norm = std::sqrt(squared);
  if (norm > 0.0F) {
    for (int j = 0; j < kLbdBands; ++j) {
      for (int c = first; c < first + count; ++c) {
        lbd[static_cast<std::size_t>(j * kLbdBandValues + c)] /= norm;
      }
    }
  }
}

// The samples s in [0, samples) of p(s) = base + s * step whose nearest pixel lies inside
// [0, size) along one axis; [first, end) is narrowed to them.
void clip_axis(float base, float step, int size, int& first, int& end) {
  const float low = -0.5F;
  const float high = static_cast<float>(size) - 0.5F;
  if (std::abs(step) < 1e-6F) {
    if (base < low || base >= high) {
      end = first;
    }
    return;
  }
  const float a = (low - base) / step;
  const float b = (high - base) / step;
  first = std::max(first, static_cast<int>(std::ceil(std::min(a, b))));
  end = std::min(end, static_cast<int>(std::floor(std::max(a, b))) + 1);
}

// Sums every row of the segment's LSR (rows at offsets -(R-1)/2 .. (R-1)/2 along d_perp, one
// pixel apart; samples one pixel apart along d_L), nearest pixel, leaving out pixels outside
// the image. Each row is clipped to the image first, so the inner loop has no branch: it sums
// g' and |g'|, from which the positive and negative parts follow.
void accumulate_rows(const ImageGradients& gradients, const Eigen::Vector2f& start,
                     const Eigen::Vector2f& direction, const Eigen::Vector2f& normal, int samples,
                     std::vector<RowSums>& rows) {
  const int row_count = static_cast<int>(rows.size());
  const float half = 0.5F * static_cast<float>(row_count - 1);
  const int cols = gradients.dx.cols;
  const int image_rows = gradients.dx.rows;
  const auto* dx = gradients.dx.ptr<std::int16_t>(0);
  const auto* dy = gradients.dy.ptr<std::int16_t>(0);
  const std::size_t dx_step = gradients.dx.step1();
  const std::size_t dy_step = gradients.dy.step1();
  for (int r = 0; r < row_count; ++r) {
    const Eigen::Vector2f base = start + (static_cast<float>(r) - half) * normal;
    int first = 0;
    int end = samples;
    clip_axis(base.x(), direction.x(), cols, first, end);
    clip_axis(base.y(), direction.y(), image_rows, first, end);
    float perp_sum = 0.0F;
    float perp_abs = 0.0F;
    float along_sum = 0.0F;
    float along_abs = 0.0F;
    for (int s = first; s < end; ++s) {
      const float x = base.x() + static_cast<float>(s) * direction.x();
      const float y = base.y() + static_cast<float>(s) * direction.y();
      // The clamp only guards against float rounding at the clipped ends.
      const int column = std::clamp(static_cast<int>(x + 0.5F), 0, cols - 1);
      const int row = std::clamp(static_cast<int>(y + 0.5F), 0, image_rows - 1);
      const auto gx = static_cast<float>(
          dx[static_cast<std::size_t>(row) * dx_step + static_cast<std::size_t>(column)]);
      const auto gy = static_cast<float>(
          dy[static_cast<std::size_t>(row) * dy_step + static_cast<std::size_t>(column)]);
      // g' = (g . d_perp, g . d_L) (section 3.2).
      const float perp = gx * normal.x() + gy * normal.y();
      const float along = gx * direction.x() + gy * direction.y();
      perp_sum += perp;
      perp_abs += std::abs(perp);
      along_sum += along;
      along_abs += std::abs(along);
    }
    rows[static_cast<std::size_t>(r)] = {0.5F * (perp_abs + perp_sum), 0.5F * (perp_abs - perp_sum),
                                         0.5F * (along_abs + along_sum),
                                         0.5F * (along_abs - along_sum)};
  }
}

// The same rows seen from the segment's other end: d_L and d_perp both turn by 180 degrees, so
// the rows come in reverse order and each component's positive and negative parts swap.
void reverse_direction(std::vector<RowSums>& rows) {
  std::reverse(rows.begin(), rows.end());
  for (RowSums& row : rows) {
    std::swap(row.perp_positive, row.perp_negative);
    std::swap(row.along_positive, row.along_negative);
  }
}

}  // namespace

ImageGradients ImageGradients::of(const cv::Mat& grey) {
  if (grey.empty() || grey.type() != CV_8UC1) {
    throw Error("LBD: the image must be a non-empty CV_8UC1");
  }
  ImageGradients gradients;
  cv::spatialGradient(grey, gradients.dx, gradients.dy, 3, cv::BORDER_REPLICATE);
  return gradients;
}

LbdDescriptor::LbdDescriptor(LbdSettings settings) : settings_(settings) {
  if (settings_.band_width < 1) {
    throw Error("LBD settings: the band width must be at least 1 row");
  }
  const int w = settings_.band_width;
  const int row_count = kLbdBands * w;
  // Section 3.2: f_g(i) = exp(-d_i^2 / 2 sigma_g^2) / (sqrt(2 pi) sigma_g), d_i the row's
  // distance to the LSR's centre row, sigma_g = (m w - 1) / 2; f_l(k) the same with the distance
  // to band B_j's centre row and sigma_l = w. Their constant factors cancel in the
  // normalisation, so they are left out.
  const float sigma_global = 0.5F * static_cast<float>(row_count - 1);
  const float centre = 0.5F * static_cast<float>(row_count - 1);
  global_weights_.resize(static_cast<std::size_t>(row_count));
  for (int r = 0; r < row_count; ++r) {
    const float d = static_cast<float>(r) - centre;
    global_weights_[static_cast<std::size_t>(r)] =
        std::exp(-d * d / (2.0F * sigma_global * sigma_global));
  }
  const float sigma_local = static_cast<float>(w);
  local_weights_.resize(static_cast<std::size_t>(3 * w));
  // Rows of B_{j-1}, B_j, B_{j+1}: index k - (j - 1) w, B_j's centre at w + (w - 1) / 2.
  const float band_centre = static_cast<float>(w) + 0.5F * static_cast<float>(w - 1);
  for (int k = 0; k < 3 * w; ++k) {
    const float d = static_cast<float>(k) - band_centre;
    local_weights_[static_cast<std::size_t>(k)] =
        std::exp(-d * d / (2.0F * sigma_local * sigma_local));
  }
}

std::array<float, kLbdFloatSize> LbdDescriptor::describe_float(const ImageGradients& gradients,
                                                               const Eigen::Vector2f& start,
                                                               const Eigen::Vector2f& end) const {
  std::array<float, kLbdFloatSize> lbd{};
  const Eigen::Vector2f offset = end - start;
  const float length = offset.norm();
  if (!(length > 0.0F) || gradients.dx.empty()) {
    return lbd;
  }
  const Eigen::Vector2f direction = offset / length;
  const Eigen::Vector2f normal(-direction.y(), direction.x());
  const int w = settings_.band_width;
  const int row_count = kLbdBands * w;
  std::vector<RowSums> rows(static_cast<std::size_t>(row_count));
  accumulate_rows(gradients, start, direction, normal, static_cast<int>(length) + 1, rows);

  // The line's direction by its gradient (rotation invariance): the weighted gradient across
  // the line points along d_perp, whichever endpoint the detector put first.
  float across = 0.0F;
  for (int r = 0; r < row_count; ++r) {
    const RowSums& row = rows[static_cast<std::size_t>(r)];
    across +=
        global_weights_[static_cast<std::size_t>(r)] * (row.perp_positive - row.perp_negative);
  }
  if (across < 0.0F) {
    reverse_direction(rows);
  }

  // Band descriptor BD_j (section 3.2): the columns v_j^k = f_g(k) f_l(k) (row k's four sums)
  // over the rows of B_j and its neighbours inside the LSR (n = 2w for B_1, B_m, else 3w); BD_j
  // = (mean of the columns, their standard deviation).
  for (int j = 0; j < kLbdBands; ++j) {
    const int first_row = std::max(0, (j - 1) * w);
    const int end_row = std::min(row_count, (j + 2) * w);
    std::array<float, 4> sum{};
    std::array<float, 4> sum_squares{};
    for (int k = first_row; k < end_row; ++k) {
      const RowSums& row = rows[static_cast<std::size_t>(k)];
      const float weight = global_weights_[static_cast<std::size_t>(k)] *
                           local_weights_[static_cast<std::size_t>(k - (j - 1) * w)];
      const std::array<float, 4> column = {weight * row.perp_positive, weight * row.perp_negative,
                                           weight * row.along_positive,
                                           weight * row.along_negative};
      for (std::size_t c = 0; c < 4; ++c) {
        sum[c] += column[c];
        sum_squares[c] += column[c] * column[c];
      }
    }
    const float n = static_cast<float>(end_row - first_row);
    float* band = lbd.data() + j * kLbdBandValues;
    for (std::size_t c = 0; c < 4; ++c) {
      const float mean = sum[c] / n;
      band[c] = mean;
      band[4 + c] = std::sqrt(std::max(0.0F, sum_squares[c] / n - mean * mean));
    }
  }

  // The mean part and the deviation part have different magnitudes: each is normalised on its
  // own, every dimension capped, then the whole vector re-normalised.
  normalise(lbd, 0, 4);
  normalise(lbd, 4, 4);
  for (float& value : lbd) {
    value = std::min(value, kCap);
  }
  normalise(lbd, 0, kLbdBandValues);
  return lbd;
}

void LbdDescriptor::binarise(const std::array<float, kLbdFloatSize>& lbd, std::uint8_t* out) {
  for (std::size_t p = 0; p < kBandPairs.size(); ++p) {
    const float* first = lbd.data() + kBandPairs[p].first * kLbdBandValues;
    const float* second = lbd.data() + kBandPairs[p].second * kLbdBandValues;
    std::uint8_t byte = 0;
    for (int k = 0; k < kLbdBandValues; ++k) {
      if (first[k] > second[k]) {
        byte = static_cast<std::uint8_t>(byte | (1U << k));
      }
    }
    out[p] = byte;
  }
}

void LbdDescriptor::describe(const ImageGradients& gradients, const Eigen::Vector2f& start,
                             const Eigen::Vector2f& end, std::uint8_t* out) const {
  binarise(describe_float(gradients, start, end), out);
}

}  // namespace stillslam
