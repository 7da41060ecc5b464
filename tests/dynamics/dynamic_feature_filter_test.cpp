// What each strategy rejects on the first frame of a sequence (no epipolar evidence yet): a
// person box whose left half is the person's mask, a chair box, background elsewhere.
#include "stillslam/dynamics/dynamic_feature_filter.hpp"

#include <gtest/gtest.h>

#include "features_at.hpp"

namespace stillslam {
namespace {

using test::features_at;

SemanticRegion region(const std::string& name, cv::Rect2f box, MotionCategory category,
                      double mobility, bool left_half_mask) {
  SemanticRegion r;
  r.detection.class_name = name;
  r.detection.box = box;
  r.detection.mask_roi = pixel_rect(box, {640, 480});
  if (left_half_mask) {
    r.detection.mask = cv::Mat::zeros(r.detection.mask_roi.size(), CV_8U);
    r.detection.mask.colRange(0, r.detection.mask.cols / 2).setTo(255);
  }
  r.motion = {category, mobility};
  return r;
}

class DynamicFeatureFilterTest : public ::testing::Test {
 protected:
  // 0: person mask, 1: person box off the mask, 2: chair, 3, 4: background.
  OrbFeatures features = features_at({{110, 200}, {180, 200}, {410, 300}, {600, 50}, {30, 450}});
  std::vector<SemanticRegion> regions = {
      region("person", {100, 100, 100, 200}, MotionCategory::dynamic, 1.0, true),
      region("chair", {400, 250, 60, 100}, MotionCategory::potentially_dynamic, 0.5, false)};
  cv::Mat grey = cv::Mat(480, 640, CV_8U, cv::Scalar(128));

  std::vector<bool> classify(DynamicStrategy strategy) {
    DynamicsSettings settings;
    settings.strategy = strategy;
    settings.mobility.min_static_points = 1;
    DynamicFeatureFilter filter(settings, PinholeCamera(500, 500, 320, 240, 640, 480));
    return filter.classify(grey, features, regions).dynamic;
  }
};

TEST_F(DynamicFeatureFilterTest, NoneKeepsEverything) {
  EXPECT_EQ(classify(DynamicStrategy::none), std::vector<bool>(5, false));
}

TEST_F(DynamicFeatureFilterTest, MobilityRejectsMasksAboveTheThreshold) {
  // person (1) and chair (0.5, box mask) exceed m_th = 0.25; off-mask box points are kept.
  EXPECT_EQ(classify(DynamicStrategy::mobility),
            (std::vector<bool>{true, false, true, false, false}));
}

TEST_F(DynamicFeatureFilterTest, Yolov7RejectsUntestablePointsInDynamicBoxesOnly) {
  // No previous frame: nothing can be tested; a dynamic class's box loses its points, a
  // potentially dynamic one keeps them.
  EXPECT_EQ(classify(DynamicStrategy::yolov7_epipolar),
            (std::vector<bool>{true, true, false, false, false}));
}

TEST_F(DynamicFeatureFilterTest, CombinedRejectsThePersonMaskAndKeepsAnUnjudgedChair) {
  EXPECT_EQ(classify(DynamicStrategy::combined),
            (std::vector<bool>{true, false, false, false, false}));
}

TEST_F(DynamicFeatureFilterTest, CombinedGivesUpWhenTooFewStaticPointsWouldRemain) {
  DynamicsSettings settings;
  settings.mobility.min_static_points = 5;  // rejecting the person leaves 4
  DynamicFeatureFilter filter(settings, PinholeCamera(500, 500, 320, 240, 640, 480));
  const DynamicClassification result = filter.classify(grey, features, regions);
  EXPECT_TRUE(result.filtering_abandoned);
  EXPECT_EQ(result.dynamic_count(), 0);
}

// A corner 1 px right of the person's mask (cols 100-149) is in the mask margin; with depth it
// stays when it lies on the wall behind him, and goes when its depth is his.
class MaskMarginDepthTest : public ::testing::Test {
 protected:
  OrbFeatures features = features_at({{151, 200}, {120, 200}});
  std::vector<SemanticRegion> regions = {
      region("person", {100, 100, 100, 200}, MotionCategory::dynamic, 1.0, true)};
  cv::Mat grey = cv::Mat(480, 640, CV_8U, cv::Scalar(128));

  std::vector<bool> classify(const cv::Mat& depth) {
    DynamicsSettings settings;
    settings.mobility.min_static_points = 0;
    settings.margin_behind_sigmas = 3.0;  // off by default
    DynamicFeatureFilter filter(settings, PinholeCamera(500, 500, 320, 240, 640, 480));
    return filter.classify(grey, features, regions, depth).dynamic;
  }

  static cv::Mat person_before(float behind) {
    cv::Mat depth(480, 640, CV_32F, cv::Scalar(behind));
    depth(cv::Rect(0, 0, 150, 480)).setTo(2.0F);
    return depth;
  }
};

TEST_F(MaskMarginDepthTest, WithoutDepthTheMarginDecides) {
  EXPECT_EQ(classify({}), (std::vector<bool>{true, true}));
}

TEST_F(MaskMarginDepthTest, ACornerOnTheWallBehindIsKept) {
  EXPECT_EQ(classify(person_before(3.0F)), (std::vector<bool>{false, true}));
}

TEST_F(MaskMarginDepthTest, ACornerAtThePersonsDepthOrWithoutAReadingIsRejected) {
  // 2 mm behind: within the noise at 2 m (sigma about 6 mm).
  EXPECT_EQ(classify(person_before(2.002F)), (std::vector<bool>{true, true}));
  EXPECT_EQ(classify(person_before(0.0F)), (std::vector<bool>{true, true}));
}

}  // namespace
}  // namespace stillslam
