// Ground-truth dynamic masks (dynaug layout) and the keypoint confusion they give.
#include "stillslam/io/ground_truth_masks.hpp"

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

TEST(GroundTruthMasks, AbsentWithoutAList) {
  const test::TempDir dir;
  EXPECT_FALSE(GroundTruthMasks::find(dir.path()).has_value());
}

TEST(GroundTruthMasks, LoadsTheMaskOfAListedTimestampAndScoresKeypoints) {
  const test::TempDir dir;
  std::filesystem::create_directories(dir.path() / "masks");
  cv::Mat mask(480, 640, CV_8U, cv::Scalar(0));
  mask(cv::Rect(100, 100, 50, 50)).setTo(2);  // actor 2
  ASSERT_TRUE(cv::imwrite((dir.path() / "masks" / "1.500000.png").string(), mask));
  std::ofstream(dir.path() / "masks.txt") << "# timestamp filename\n1.500000 masks/1.500000.png\n";

  const auto masks = GroundTruthMasks::find(dir.path());
  ASSERT_TRUE(masks.has_value());
  EXPECT_TRUE(masks->load(2.0).empty());
  const cv::Mat loaded = masks->load(1.5);
  ASSERT_FALSE(loaded.empty());

  const KeypointConfusion confusion =
      score_keypoints(loaded, {{120, 120}, {300, 300}}, {{110, 140}, {10, 10}, {500, 400}});
  EXPECT_EQ(confusion.true_positive, 1);
  EXPECT_EQ(confusion.false_positive, 1);
  EXPECT_EQ(confusion.false_negative, 1);
  EXPECT_EQ(confusion.true_negative, 2);
  EXPECT_DOUBLE_EQ(*confusion.precision(), 0.5);
  EXPECT_DOUBLE_EQ(*confusion.recall(), 0.5);
}

TEST(GroundTruthMasks, AnUnreadableMaskIsAnErrorNamingTheFile) {
  const test::TempDir dir;
  std::ofstream(dir.path() / "masks.txt") << "1.0 masks/missing.png\n";
  const auto masks = GroundTruthMasks::find(dir.path());
  ASSERT_TRUE(masks.has_value());
  try {
    (void)masks->load(1.0);
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("missing.png"), std::string::npos);
  }
}

TEST(KeypointConfusion, HasNoPrecisionWithoutRejectionsAndNoRecallWithoutMovingPoints) {
  const KeypointConfusion empty;
  EXPECT_FALSE(empty.precision().has_value());
  EXPECT_FALSE(empty.recall().has_value());
}

}  // namespace
}  // namespace stillslam
