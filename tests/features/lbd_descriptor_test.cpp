// The LBD descriptor (features/lbd_descriptor): the float vector is non-negative with unit norm;
// the descriptor does not depend on the endpoints' order; on a real frame (7-Scenes kitchen,
// its FLD segments) the same segment in a brightness/contrast-changed copy and in rotated copies
// keeps a close descriptor whose nearest neighbour among the copy's segments is itself, while
// different segments lie far apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "feature_test_images.hpp"
#include "stillslam/features/lbd_descriptor.hpp"
#include "stillslam/features/line_extractor.hpp"
#include "stillslam/features/orb_matcher.hpp"
#include "stillslam/util/error.hpp"
#include "support/shared_data.hpp"

namespace stillslam {
namespace {

using Descriptor = std::array<std::uint8_t, kLbdBytes>;

Descriptor binary_of(const LbdDescriptor& lbd, const ImageGradients& gradients,
                     const Eigen::Vector2f& start, const Eigen::Vector2f& end) {
  Descriptor out{};
  lbd.describe(gradients, start, end, out.data());
  return out;
}

int distance(const Descriptor& a, const Descriptor& b) {
  return hamming_distance(a.data(), b.data());
}

double median(std::vector<int> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}

TEST(LbdDescriptor, FloatVectorIsNonNegativeWithUnitNorm) {
  const cv::Mat image = test::rectangles_image();
  const ImageGradients gradients = ImageGradients::of(image);
  const LbdDescriptor lbd;
  const auto values =
      lbd.describe_float(gradients, Eigen::Vector2f(60.0F, 60.0F), Eigen::Vector2f(260.0F, 60.0F));
  double squared = 0.0;
  for (const float value : values) {
    EXPECT_GE(value, 0.0F);
    squared += static_cast<double>(value) * value;
  }
  EXPECT_NEAR(squared, 1.0, 1e-5);
}

TEST(LbdDescriptor, FlatRegionAndRegionOutsideTheImageGiveZeros) {
  const ImageGradients flat = ImageGradients::of(cv::Mat(100, 100, CV_8UC1, cv::Scalar(90)));
  const LbdDescriptor lbd;
  for (const float value :
       lbd.describe_float(flat, Eigen::Vector2f(10.0F, 50.0F), Eigen::Vector2f(90.0F, 50.0F))) {
    EXPECT_EQ(value, 0.0F);
  }
  const ImageGradients image = ImageGradients::of(test::rectangles_image());
  for (const float value : lbd.describe_float(image, Eigen::Vector2f(-500.0F, -500.0F),
                                              Eigen::Vector2f(-300.0F, -500.0F))) {
    EXPECT_EQ(value, 0.0F);
  }
}

// A segment of whole-pixel length samples the same pixels from either end; the direction comes
// from the gradient, so both orders give the same descriptor.
TEST(LbdDescriptor, EndpointOrderDoesNotMatter) {
  const ImageGradients gradients = ImageGradients::of(test::rectangles_image());
  const LbdDescriptor lbd;
  const Eigen::Vector2f a(380.0F, 80.0F);
  const Eigen::Vector2f b(380.0F, 200.0F);
  EXPECT_EQ(lbd.describe_float(gradients, a, b), lbd.describe_float(gradients, b, a));
  const Eigen::Vector2f c(100.0F, 290.0F);
  const Eigen::Vector2f d(260.0F, 290.0F);
  EXPECT_EQ(binary_of(lbd, gradients, c, d), binary_of(lbd, gradients, d, c));
}

TEST(LbdDescriptor, RejectsAnEmptyBandWidth) {
  LbdSettings settings;
  settings.band_width = 0;
  EXPECT_THROW(LbdDescriptor{settings}, Error);
  EXPECT_THROW((void)ImageGradients::of(cv::Mat()), Error);
}

struct RealSegments {
  cv::Mat grey;
  std::vector<Segment2d> segments;
};

// FLD's segments of 7-Scenes kitchen frame 0 (no distortion there), in image pixels.
RealSegments kitchen_segments(const std::filesystem::path& frame) {
  RealSegments real;
  real.grey = test::read_grey(frame);
  LineExtractorSettings settings;
  settings.detector = LineDetectorKind::fld;
  real.segments = LineExtractor(settings).detect_segments(real.grey).segments;
  return real;
}

struct CopyTally {
  std::vector<int> same;       // distance of each segment to itself in the copy
  std::vector<int> different;  // distances between different segments of the original
  int nearest_is_self = 0;
  int judged = 0;
};

// Describes every segment in `original` and (moved by `move`) in `copy`; a segment is judged
// when its moved copy lies wholly inside the copy's image.
template <typename Move>
CopyTally compare_copy(const RealSegments& real, const cv::Mat& copy, Move move) {
  const LbdDescriptor lbd;
  const ImageGradients original_gradients = ImageGradients::of(real.grey);
  const ImageGradients copy_gradients = ImageGradients::of(copy);
  const auto inside = [&copy](const Eigen::Vector2f& p) {
    return p.x() >= 0.0F && p.y() >= 0.0F && p.x() < static_cast<float>(copy.cols) &&
           p.y() < static_cast<float>(copy.rows);
  };
  std::vector<Descriptor> original;
  std::vector<Descriptor> moved;
  std::vector<bool> judged;
  for (const Segment2d& segment : real.segments) {
    const Eigen::Vector2f start = segment.start.cast<float>();
    const Eigen::Vector2f end = segment.end.cast<float>();
    original.push_back(binary_of(lbd, original_gradients, start, end));
    judged.push_back(inside(move(start)) && inside(move(end)));
    moved.push_back(judged.back() ? binary_of(lbd, copy_gradients, move(start), move(end))
                                  : Descriptor{});
  }
  CopyTally tally;
  for (std::size_t i = 0; i < original.size(); ++i) {
    for (std::size_t j = i + 1; j < original.size(); ++j) {
      tally.different.push_back(distance(original[i], original[j]));
    }
    if (!judged[i]) {
      continue;
    }
    ++tally.judged;
    const int self = distance(original[i], moved[i]);
    tally.same.push_back(self);
    bool nearest = true;
    for (std::size_t j = 0; j < moved.size(); ++j) {
      if (j != i && judged[j] && distance(original[i], moved[j]) < self) {
        nearest = false;
      }
    }
    tally.nearest_is_self += nearest ? 1 : 0;
  }
  std::cout << "[ lbd ] " << tally.judged << " segments judged, same-segment distance median "
            << median(tally.same) << " bits, different segments median " << median(tally.different)
            << " bits, nearest neighbour is itself for " << tally.nearest_is_self << "\n";
  return tally;
}

class LbdOnARealFrame : public ::testing::Test {
 protected:
  void SetUp() override {
    STILLSLAM_REQUIRE_SHARED(frame, test::kKitchenFrame0);
    real_ = kitchen_segments(frame);
    ASSERT_GE(real_.segments.size(), 30U);
  }
  RealSegments real_;
};

TEST_F(LbdOnARealFrame, BrightnessAndContrastChangeKeepsTheDescriptors) {
  cv::Mat changed;
  real_.grey.convertTo(changed, CV_8UC1, 0.7, 30.0);
  const CopyTally tally = compare_copy(real_, changed, [](const Eigen::Vector2f& p) { return p; });
  ASSERT_EQ(tally.judged, static_cast<int>(real_.segments.size()));
  // A gain scales every gradient alike (the normalisation removes it) and an offset none;
  // only 8-bit rounding and the few saturated pixels change the bits.
  EXPECT_LE(median(tally.same), 8.0);
  EXPECT_GE(median(tally.different), 60.0);
  EXPECT_GE(tally.nearest_is_self, 0.95 * tally.judged);
}

// A quarter turn moves every pixel onto a pixel and turns Sobel's gradients exactly: the
// descriptors are the same up to float rounding.
TEST_F(LbdOnARealFrame, QuarterTurnKeepsTheDescriptors) {
  cv::Mat turned;
  cv::rotate(real_.grey, turned, cv::ROTATE_90_CLOCKWISE);
  const float last_row = static_cast<float>(real_.grey.rows - 1);
  const CopyTally tally = compare_copy(real_, turned, [last_row](const Eigen::Vector2f& p) {
    return Eigen::Vector2f(last_row - p.y(), p.x());
  });
  ASSERT_EQ(tally.judged, static_cast<int>(real_.segments.size()));
  EXPECT_LE(median(tally.same), 2.0);
  EXPECT_GE(tally.nearest_is_self, 0.95 * tally.judged);
}

// A 20 degree turn resamples the image (bilinear) and moves the sampling grid against the
// segments: the bits change more, but each segment stays nearest to itself.
TEST_F(LbdOnARealFrame, TwentyDegreeTurnKeepsSegmentsNearestToThemselves) {
  const cv::Point2f centre(0.5F * static_cast<float>(real_.grey.cols - 1),
                           0.5F * static_cast<float>(real_.grey.rows - 1));
  const cv::Mat rotation = cv::getRotationMatrix2D(centre, 20.0, 1.0);
  cv::Mat turned;
  cv::warpAffine(real_.grey, turned, rotation, real_.grey.size(), cv::INTER_LINEAR,
                 cv::BORDER_REPLICATE);
  const auto move = [&rotation](const Eigen::Vector2f& p) {
    return Eigen::Vector2f(
        static_cast<float>(rotation.at<double>(0, 0) * p.x() + rotation.at<double>(0, 1) * p.y() +
                           rotation.at<double>(0, 2)),
        static_cast<float>(rotation.at<double>(1, 0) * p.x() + rotation.at<double>(1, 1) * p.y() +
                           rotation.at<double>(1, 2)));
  };
  const CopyTally tally = compare_copy(real_, turned, move);
  ASSERT_GE(tally.judged, 20);
  EXPECT_LT(median(tally.same), 0.5 * median(tally.different));
  EXPECT_GE(tally.nearest_is_self, 0.8 * tally.judged);
}

}  // namespace
}  // namespace stillslam
