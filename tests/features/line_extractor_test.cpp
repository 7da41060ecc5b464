// Line extraction on a drawn image: both detectors find the drawn edges with their endpoints,
// the length and count limits hold, the descriptors are one LBD row per segment, and the dynamic
// mask removes (or cuts) exactly the segments over it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "feature_test_images.hpp"
#include "stillslam/features/line_extractor.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

using test::rectangles_image;

LineExtractorSettings settings_for(LineDetectorKind detector) {
  LineExtractorSettings settings;
  settings.detector = detector;
  return settings;
}

// The segment lies (within 2 px, both endpoints) on the boundary of `rect`.
bool on_boundary(const Segment2d& segment, const cv::Rect& rect) {
  const auto near_side = [&rect](const Eigen::Vector2d& p) {
    const double left = std::abs(p.x() - rect.x);
    const double right = std::abs(p.x() - (rect.x + rect.width));
    const double top = std::abs(p.y() - rect.y);
    const double bottom = std::abs(p.y() - (rect.y + rect.height));
    return std::min({left, right, top, bottom}) < 2.5 && p.x() > rect.x - 3 &&
           p.x() < rect.x + rect.width + 3 && p.y() > rect.y - 3 &&
           p.y() < rect.y + rect.height + 3;
  };
  return near_side(segment.start) && near_side(segment.end);
}

class LineExtractorBothDetectors : public ::testing::TestWithParam<LineDetectorKind> {};

TEST_P(LineExtractorBothDetectors, FindsTheRectangleSidesWithDescriptorsWithinTheLimits) {
  const cv::Mat image = rectangles_image();
  const LineExtractorSettings settings = settings_for(GetParam());
  const LineFeatures features = LineExtractor(settings).extract(image);
  const std::vector<cv::Rect> rects = test::drawn_rectangles();
  ASSERT_EQ(features.segments.size(), features.size());
  ASSERT_EQ(features.descriptors.rows, static_cast<int>(features.size()));
  EXPECT_EQ(features.descriptors.cols, 32);
  EXPECT_EQ(features.descriptors.type(), CV_8UC1);
  // 16 sides, each at least 120 px; a detector may split one or find both polarities' twins.
  EXPECT_GE(features.size(), 16U);
  double covered_length = 0.0;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const Segment2d& segment = features.segments[i];
    EXPECT_GE(segment.length(), settings.min_length - 1e-3);
    EXPECT_EQ(features.keylines[i].class_id, static_cast<int>(i));
    const bool on_a_side = std::any_of(rects.begin(), rects.end(),
                                       [&](const cv::Rect& r) { return on_boundary(segment, r); });
    EXPECT_TRUE(on_a_side) << "segment " << i << " (" << segment.start.transpose() << ") - ("
                           << segment.end.transpose() << ") lies on no rectangle side";
    covered_length += segment.length();
  }
  // The sides total 2 * (340 + 300 + 290 + 320) = 2500 px; most of it is found.
  EXPECT_GT(covered_length, 0.8 * 2500.0);
  // Longest first.
  for (std::size_t i = 1; i < features.size(); ++i) {
    EXPECT_GE(features.segments[i - 1].length() + 1.0, features.segments[i].length());
  }
}

TEST_P(LineExtractorBothDetectors, KeepsOnlyTheLongestUpToTheCount) {
  LineExtractorSettings settings = settings_for(GetParam());
  settings.max_lines = 5;
  const LineFeatures features = LineExtractor(settings).extract(rectangles_image());
  ASSERT_EQ(features.size(), 5U);
  EXPECT_EQ(features.descriptors.rows, 5);
  // The five longest sides are the 200 px and 180 px tops/bottoms and the 170 px ones.
  for (const Segment2d& segment : features.segments) {
    EXPECT_GT(segment.length(), 150.0);
  }
}

TEST_P(LineExtractorBothDetectors, DynamicMaskDropsTheSegmentsOverIt) {
  const cv::Mat image = rectangles_image();
  const LineExtractorSettings settings = settings_for(GetParam());
  // A "person" over the whole right half of the image, 255 = moving.
  cv::Mat mask(image.size(), CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(320, 0, 320, 480)).setTo(255);
  const LineExtractor extractor(settings);
  const LineFeatures all = extractor.extract(image);
  const LineFeatures masked = extractor.extract(image, mask);
  const auto count_right = [](const LineFeatures& f) {
    return std::count_if(f.segments.begin(), f.segments.end(), [](const Segment2d& s) {
      return std::max(s.start.x(), s.end.x()) > 320.0;
    });
  };
  EXPECT_GE(count_right(all), 8);  // the two right rectangles' sides
  EXPECT_EQ(count_right(masked), 0);
  // The left half is untouched.
  EXPECT_EQ(masked.size(), all.size() - static_cast<std::size_t>(count_right(all)));
}

INSTANTIATE_TEST_SUITE_P(Detectors, LineExtractorBothDetectors,
                         ::testing::Values(LineDetectorKind::lsd, LineDetectorKind::fld),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(LineExtractor, MaskAcrossASegmentKeepsItsLongestFreePart) {
  cv::Mat image(480, 640, CV_8UC1, cv::Scalar(30));
  cv::rectangle(image, cv::Rect(0, 200, 640, 280), cv::Scalar(210), cv::FILLED);  // edge y = 200
  cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8);
  cv::Mat mask(image.size(), CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(400, 150, 60, 100)).setTo(255);  // covers x in [400, 460) of the edge
  LineExtractorSettings settings = settings_for(LineDetectorKind::fld);
  settings.mask_margin = 0;
  const LineFeatures features = LineExtractor(settings).extract(image, mask);
  ASSERT_GE(features.size(), 1U);
  // The longest piece is the part left of the mask, from near x = 0 to x = 399.
  const Segment2d& longest = features.segments.front();
  const double left = std::min(longest.start.x(), longest.end.x());
  const double right = std::max(longest.start.x(), longest.end.x());
  EXPECT_LT(left, 20.0);
  EXPECT_NEAR(right, 399.0, 2.0);
  for (const Segment2d& segment : features.segments) {
    EXPECT_TRUE(std::max(segment.start.x(), segment.end.x()) < 400.0 ||
                std::min(segment.start.x(), segment.end.x()) >= 460.0)
        << "segment crosses the mask: " << segment.start.transpose() << " - "
        << segment.end.transpose();
  }
}

TEST(LineExtractor, LongestUnmaskedPartOfASegment) {
  cv::Mat mask(100, 200, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(50, 0, 20, 100)).setTo(255);  // x in [50, 70)
  const Segment2d segment{Eigen::Vector2d(10, 50), Eigen::Vector2d(190, 50)};
  const auto part = longest_unmasked_part(segment, mask);
  ASSERT_TRUE(part.has_value());
  EXPECT_NEAR(part->start.x(), 70.0, 1.0);
  EXPECT_NEAR(part->end.x(), 190.0, 1e-9);
  mask.setTo(255);
  EXPECT_FALSE(longest_unmasked_part(segment, mask).has_value());
}

TEST(LineExtractor, UndistortedSegmentsMapBackToTheDetectedEndpoints) {
  // TUM fr1's strong radial distortion: segments are the endpoints undistorted (by OpenCV);
  // distorting them again with the camera's own model gives back what was detected.
  const PinholeCamera camera(517.306408, 516.469215, 318.643040, 255.313989, 640, 480,
                             {0.262383, -0.953104, -0.005358, 0.002628, 1.163314});
  LineExtractorSettings settings;
  settings.detector = LineDetectorKind::fld;
  const LineFeatures features = LineExtractor(settings, camera).extract(rectangles_image());
  ASSERT_GE(features.size(), 16U);
  double largest_shift = 0.0;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const auto& keyline = features.keylines[i];
    const auto redistort = [&camera](const Eigen::Vector2d& pixel) {
      const Eigen::Vector2d normalised((pixel.x() - camera.cx()) / camera.fx(),
                                       (pixel.y() - camera.cy()) / camera.fy());
      const Eigen::Vector2d distorted = camera.distortion().distort(normalised);
      return Eigen::Vector2d(camera.fx() * distorted.x() + camera.cx(),
                             camera.fy() * distorted.y() + camera.cy());
    };
    const Eigen::Vector2d detected_start(keyline.startPointX, keyline.startPointY);
    const Eigen::Vector2d detected_end(keyline.endPointX, keyline.endPointY);
    EXPECT_LT((redistort(features.segments[i].start) - detected_start).norm(), 0.05);
    EXPECT_LT((redistort(features.segments[i].end) - detected_end).norm(), 0.05);
    largest_shift = std::max(largest_shift, (features.segments[i].start - detected_start).norm());
  }
  // Near the corners the lens moves pixels by several pixels: the undistortion did something.
  EXPECT_GT(largest_shift, 2.0);
}

TEST(LineExtractor, RejectsInvalidSettingsAndImages) {
  LineExtractorSettings settings;
  settings.lsd_octaves = 3;
  EXPECT_THROW(LineExtractor{settings}, Error);
  settings = {};
  settings.max_lines = 0;
  EXPECT_THROW(LineExtractor{settings}, Error);
  const LineExtractor extractor;
  EXPECT_THROW((void)extractor.extract(cv::Mat(10, 10, CV_8UC3)), Error);
  EXPECT_THROW(
      (void)extractor.extract(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), cv::Mat(5, 5, CV_8UC1)),
      Error);
}

TEST(LineExtractor, FlatImageGivesNoLines) {
  for (const LineDetectorKind detector : {LineDetectorKind::lsd, LineDetectorKind::fld}) {
    const LineFeatures features =
        LineExtractor(settings_for(detector)).extract(cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)));
    EXPECT_TRUE(features.empty());
    EXPECT_EQ(features.descriptors.rows, 0);
  }
}

}  // namespace
}  // namespace stillslam
