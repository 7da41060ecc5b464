#include "stillslam/synth/dataset_writer.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>

#include "stillslam/synth/synthetic_sequence.hpp"
#include "stillslam/util/error.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"
#include "synth_test_support.hpp"

namespace stillslam::synth {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> data_lines(const fs::path& path) {
  std::istringstream in(read_text(path));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') {
      lines.push_back(line);
    }
  }
  return lines;
}

SynthSettings tiny(SynthScenario scenario = SynthScenario::dynamic) {
  SynthSettings settings = fixtures::small_settings(scenario, 12, 9, 160, 120);
  settings.texel_size = 0.006;  // coarser textures build faster; the layout is the same
  return settings;
}

TEST(DatasetWriter, WritesTheTumLayoutThatMatchesTheSequence) {
  const ::stillslam::test::TempDir temp;
  const fs::path out = temp / "seq";
  const SynthSettings settings = tiny();
  const SynthWriteSummary summary = write_synthetic_dataset(settings, out);
  EXPECT_EQ(summary.frames, 12U);
  EXPECT_EQ(summary.directory, fs::absolute(out).lexically_normal());

  const std::vector<std::string> rgb = data_lines(out / "rgb.txt");
  const std::vector<std::string> depth = data_lines(out / "depth.txt");
  const std::vector<std::string> masks = data_lines(out / "masks.txt");
  const std::vector<std::string> associations = data_lines(out / "associations.txt");
  const std::vector<std::string> ground_truth = data_lines(out / "groundtruth.txt");
  ASSERT_EQ(rgb.size(), 12U);
  ASSERT_EQ(depth.size(), 12U);
  ASSERT_EQ(masks.size(), 12U);
  ASSERT_EQ(associations.size(), 12U);
  ASSERT_EQ(ground_truth.size(), 12U);
  EXPECT_EQ(rgb[0], "1000.000000 rgb/1000.000000.png");
  EXPECT_EQ(rgb[1], "1000.033333 rgb/1000.033333.png");
  EXPECT_EQ(depth[1], "1000.033333 depth/1000.033333.png");
  EXPECT_EQ(associations[1], "1000.033333 rgb/1000.033333.png 1000.033333 depth/1000.033333.png");

  const SyntheticSequence sequence(settings);
  for (std::size_t frame = 0; frame < 12; ++frame) {
    const std::string stamp = format_timestamp(sequence.timestamp(frame));
    const SynthFrame expected = sequence.render(frame);
    const cv::Mat colour = cv::imread((out / "rgb" / (stamp + ".png")).string(), cv::IMREAD_COLOR);
    const cv::Mat depth_image =
        cv::imread((out / "depth" / (stamp + ".png")).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat mask =
        cv::imread((out / "masks" / (stamp + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(depth_image.type(), CV_16UC1);
    ASSERT_EQ(mask.type(), CV_8UC1);
    // imread returns the same BGR image the renderer made: the PNG holds true RGB.
    EXPECT_EQ(cv::norm(colour, expected.colour, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(depth_image, expected.depth, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(mask, expected.mask, cv::NORM_INF), 0.0);

    std::istringstream line(ground_truth[frame]);
    std::string written_stamp;
    double tx = 0, ty = 0, tz = 0, qx = 0, qy = 0, qz = 0, qw = 0;
    line >> written_stamp >> tx >> ty >> tz >> qx >> qy >> qz >> qw;
    EXPECT_EQ(written_stamp, stamp);
    const SE3 written(Eigen::Quaterniond(qw, qx, qy, qz), Eigen::Vector3d(tx, ty, tz));
    const SE3 pose = sequence.pose(frame);
    EXPECT_LT((written.translation() - pose.translation()).norm(), 1e-8);
    EXPECT_LT((written.inverse() * pose).rotation_angle(), 1e-8);
  }
}

TEST(DatasetWriter, WritesAnOrbSlamSettingsFileOpenCvCanRead) {
  const ::stillslam::test::TempDir temp;
  write_synthetic_dataset(tiny(), temp / "seq");
  cv::FileStorage file((temp / "seq" / "orbslam_settings.yaml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(file.isOpened());
  EXPECT_DOUBLE_EQ(static_cast<double>(file["Camera.fx"]), 525.0 * 160 / 640);
  EXPECT_DOUBLE_EQ(static_cast<double>(file["Camera.cx"]), 79.5);
  EXPECT_EQ(static_cast<int>(file["Camera.width"]), 160);
  EXPECT_EQ(static_cast<int>(file["Camera.height"]), 120);
  EXPECT_DOUBLE_EQ(static_cast<double>(file["DepthMapFactor"]), 5000.0);
  EXPECT_DOUBLE_EQ(static_cast<double>(file["ThDepth"]), 40.0);
  EXPECT_DOUBLE_EQ(static_cast<double>(file["Camera.bf"]), 40.0);
  EXPECT_EQ(static_cast<int>(file["Camera.RGB"]), 1);
  EXPECT_EQ(static_cast<int>(file["ORBextractor.nFeatures"]), 1000);
  EXPECT_DOUBLE_EQ(static_cast<double>(file["ORBextractor.scaleFactor"]), 1.2);
  EXPECT_EQ(static_cast<int>(file["ORBextractor.nLevels"]), 8);
  EXPECT_EQ(static_cast<int>(file["ORBextractor.iniThFAST"]), 20);
  EXPECT_EQ(static_cast<int>(file["ORBextractor.minThFAST"]), 7);
}

TEST(DatasetWriter, IsDeterministicAndReplacesOnlyItsOwnOutput) {
  const ::stillslam::test::TempDir temp;
  const fs::path out = temp / "seq";
  write_synthetic_dataset(tiny(), out);
  const std::string first_png = read_text(out / "rgb" / "1000.200000.png");
  const std::string first_gt = read_text(out / "groundtruth.txt");
  // Replacing an earlier output gives byte-identical files and leaves no temporaries.
  write_synthetic_dataset(tiny(), out);
  EXPECT_EQ(read_text(out / "rgb" / "1000.200000.png"), first_png);
  EXPECT_EQ(read_text(out / "groundtruth.txt"), first_gt);
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(temp.path())) {
    ++entries;
  }
  EXPECT_EQ(entries, 1);

  const fs::path foreign = temp / "foreign";
  fs::create_directories(foreign);
  { std::ofstream(foreign / "notes.txt") << "keep me"; }
  EXPECT_THROW(write_synthetic_dataset(tiny(), foreign), Error);
  EXPECT_EQ(read_text(foreign / "notes.txt"), "keep me");
}

TEST(DatasetWriter, RejectsInvalidSettingsBeforeWritingAnything) {
  const ::stillslam::test::TempDir temp;
  SynthSettings settings = tiny();
  settings.frames = 0;
  EXPECT_THROW(write_synthetic_dataset(settings, temp / "seq"), Error);
  EXPECT_FALSE(fs::exists(temp / "seq"));
}

TEST(SynthCommand, WritesASequenceAndReportsIt) {
  const ::stillslam::test::TempDir temp;
  const fs::path out = temp / "cli seq";
  const std::string command = "\"" + ::stillslam::test::cli_path().string() + "\" synth --out \"" +
                              out.string() +
                              "\" --scenario loop --frames 4 --seed 3 --width 80 --height 60"
                              " --quiet > \"" +
                              (temp / "stdout.txt").string() + "\"";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(data_lines(out / "associations.txt").size(), 4U);
  EXPECT_NE(read_text(temp / "stdout.txt").find("wrote 4 frames"), std::string::npos);
  const std::string bad = "\"" + ::stillslam::test::cli_path().string() + "\" synth --out \"" +
                          (temp / "x").string() + "\" --scenario sideways > /dev/null 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

}  // namespace
}  // namespace stillslam::synth
