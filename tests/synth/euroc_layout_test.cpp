// The synthetic sequence in EuRoC's layout, read back by the EuRoC reader: the same frames,
// timestamps and ground truth, a rectified pair whose right camera sits stereo_baseline along x.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "stillslam/io/euroc_dataset.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/synth/dataset_writer.hpp"
#include "stillslam/synth/synthetic_sequence.hpp"
#include "support/temp_dir.hpp"
#include "synth_test_support.hpp"

namespace stillslam::synth {
namespace {

TEST(EurocLayout, ReadsBackAsTheSequenceItWasWrittenFrom) {
  test::TempDir dir;
  SynthSettings settings = fixtures::small_settings(SynthScenario::dynamic, 4, 5, 160, 120);
  settings.texel_size = 0.006;  // coarser textures build faster; the layout is the same
  settings.layout = SynthLayout::euroc;
  settings.stereo_baseline = 0.12;
  const auto summary = write_synthetic_dataset(settings, dir / "euroc");
  EXPECT_EQ(summary.frames, 4U);

  const EurocDataset dataset = EurocDataset::open(dir / "euroc");
  const SyntheticSequence sequence(settings);
  ASSERT_EQ(dataset.size(), 4U);
  EXPECT_EQ(dataset.unpaired_left() + dataset.unpaired_right(), 0U);
  EXPECT_TRUE(dataset.left_camera().camera.distortion().is_zero());
  EXPECT_DOUBLE_EQ(dataset.left_camera().camera.fx(), settings.fx);
  EXPECT_TRUE(dataset.left_from_right().translation().isApprox(Eigen::Vector3d(0.12, 0, 0)));
  ASSERT_TRUE(dataset.ground_truth().has_value());
  ASSERT_EQ(dataset.ground_truth()->size(), 4U);
  for (std::size_t k = 0; k < dataset.size(); ++k) {
    EXPECT_NEAR(dataset.record(k).timestamp, sequence.timestamp(k), 1e-9);
    const SE3& truth = (*dataset.ground_truth())[k].pose;
    EXPECT_LT((truth.translation() - sequence.pose(k).translation()).norm(), 1e-8);
    EXPECT_LT(truth.rotation().angularDistance(sequence.pose(k).rotation()), 1e-8);
    const StereoFrame pair = dataset.load(k);
    cv::Mat left, right;
    cv::cvtColor(sequence.render(k).colour, left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(sequence.render_right(k).colour, right, cv::COLOR_BGR2GRAY);
    EXPECT_EQ(cv::norm(pair.left, left, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(pair.right, right, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(pair.left, pair.right, cv::NORM_L1), 0.0);  // two views, not one
  }

  // The ORB-SLAM2 stereo settings beside it: the same camera, bf = fx * baseline, no depth.
  const Settings read = load_settings(dir / "euroc" / "orbslam_settings.yaml").settings;
  EXPECT_DOUBLE_EQ(read.camera.bf, settings.fx * 0.12);
  EXPECT_DOUBLE_EQ(read.camera.camera.cx(), settings.cx);
  EXPECT_FALSE(read.keys_given.contains("DepthMapFactor"));
}

}  // namespace
}  // namespace stillslam::synth
