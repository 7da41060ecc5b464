// TUM-layout folders: index, association, ground truth, decoding and every broken input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fake_tum_dataset.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/util/error.hpp"
#include "support/expect_error.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

using test::kFakeHeight;
using test::kFakeWidth;
using ::testing::AllOf;
using ::testing::HasSubstr;

const RgbdImageExpectations kFakeExpect{kFakeWidth, kFakeHeight, 5000.0, true};

using test::expect_error;

TEST(RgbdDatasetOpen, ReadsAssociationsWhenPresent) {
  test::TempDir dir;
  const auto root = test::write_fake_tum(dir, test::three_fake_frames(), true);
  const auto dataset = RgbdDataset::open_tum(root);
  ASSERT_EQ(dataset.size(), 3U);
  EXPECT_DOUBLE_EQ(dataset.record(1).timestamp, 100.033);
  EXPECT_DOUBLE_EQ(dataset.record(1).depth_timestamp, 100.041);
  EXPECT_EQ(dataset.record(2).index, 2U);
  EXPECT_TRUE(dataset.record(0).colour_path.is_absolute());
  EXPECT_EQ(dataset.record(0).colour_path.filename(), "100.000000.png");
  EXPECT_EQ(dataset.record(0).depth_path, root / "depth" / "100.010000.png");
  EXPECT_FALSE(dataset.ground_truth().has_value());
}

TEST(RgbdDatasetOpen, AssociatesRgbAndDepthListsWithoutAssociationsFile) {
  test::TempDir dir;
  // The third colour frame's depth is 25 ms away: outside the default 20 ms window.
  const auto root = test::write_fake_tum(
      dir,
      {{"100.000000", "100.010000"}, {"100.033000", "100.041000"}, {"100.066000", "100.091000"}},
      false);
  const auto dataset = RgbdDataset::open_tum(root);
  ASSERT_EQ(dataset.size(), 2U);
  EXPECT_DOUBLE_EQ(dataset.record(1).depth_timestamp, 100.041);
  EXPECT_EQ(RgbdDataset::open_tum(root, 0.03).size(), 3U);  // a wider window takes it
}

TEST(RgbdDatasetOpen, ReadsGroundTruthWhenPresent) {
  test::TempDir dir;
  const auto root = test::write_fake_tum(dir, test::three_fake_frames(), true);
  test::write_file(
      root / "groundtruth.txt",
      "# timestamp tx ty tz qx qy qz qw\n100.0 1 2 3 0 0 0 1\n100.05 1.1 2 3 0 0 0 1\n");
  const auto dataset = RgbdDataset::open_tum(root);
  ASSERT_TRUE(dataset.ground_truth().has_value());
  ASSERT_EQ(dataset.ground_truth()->size(), 2U);
  EXPECT_DOUBLE_EQ(dataset.ground_truth()->at(1).pose.translation().x(), 1.1);
}

TEST(RgbdDatasetLoad, GivesBgrColourOrbSlamGreyAndMetricDepth) {
  test::TempDir dir;
  const auto root = test::write_fake_tum(dir, test::three_fake_frames(), true);
  const auto dataset = RgbdDataset::open_tum(root);
  const RgbdFrame frame = dataset.load(1, kFakeExpect);
  EXPECT_EQ(frame.index, 1U);
  EXPECT_DOUBLE_EQ(frame.timestamp, 100.033);
  ASSERT_EQ(frame.colour.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(frame.colour, test::fake_colour(1), cv::NORM_INF), 0.0);  // as imread gives
  ASSERT_EQ(frame.grey.type(), CV_8UC1);
  cv::Mat orbslam_grey;  // ORB-SLAM with Camera.RGB = 1 applies RGB2GRAY to imread's bytes
  cv::cvtColor(test::fake_colour(1), orbslam_grey, cv::COLOR_RGB2GRAY);
  EXPECT_EQ(cv::norm(frame.grey, orbslam_grey, cv::NORM_INF), 0.0);
  ASSERT_EQ(frame.depth.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(frame.depth.at<float>(0, 0), 0.0f);                         // the hole stays 0
  EXPECT_FLOAT_EQ(frame.depth.at<float>(5, 3), (1100.0f + 30.0f) / 5000.0f);  // raw / factor
  EXPECT_EQ(frame.colour_path, dataset.record(1).colour_path);

  RgbdImageExpectations bgr = kFakeExpect;
  bgr.colour_order_rgb = false;
  bgr.depth_map_factor = 1000.0;
  const RgbdFrame other = dataset.load(1, bgr);
  cv::Mat bgr_grey;
  cv::cvtColor(test::fake_colour(1), bgr_grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::norm(other.grey, bgr_grey, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(other.grey, orbslam_grey, cv::NORM_INF), 0.0);
  EXPECT_FLOAT_EQ(other.depth.at<float>(5, 3), 1.13f);
}

TEST(RgbdDatasetLoad, AcceptsGreyAndBgraColourFiles) {
  test::TempDir dir;
  const auto root = test::write_fake_tum(dir, test::three_fake_frames(), true);
  const auto dataset = RgbdDataset::open_tum(root);
  cv::Mat grey;
  cv::cvtColor(test::fake_colour(0), grey, cv::COLOR_BGR2GRAY);
  test::write_image(dataset.record(0).colour_path, grey);
  const RgbdFrame from_grey = dataset.load(0, kFakeExpect);
  EXPECT_EQ(from_grey.colour.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(from_grey.grey, grey, cv::NORM_INF), 0.0);

  cv::Mat bgra;
  cv::cvtColor(test::fake_colour(0), bgra, cv::COLOR_BGR2BGRA);
  test::write_image(dataset.record(0).colour_path, bgra);
  const RgbdFrame from_bgra = dataset.load(0, kFakeExpect);
  EXPECT_EQ(cv::norm(from_bgra.colour, test::fake_colour(0), cv::NORM_INF), 0.0);
}

TEST(RgbdDatasetLoad, MapsSaturatedDepthToNoReading) {
  test::TempDir dir;
  const auto root = test::write_fake_tum(dir, test::three_fake_frames(), true);
  const auto dataset = RgbdDataset::open_tum(root);
  cv::Mat depth = test::fake_depth(1000);
  depth.at<std::uint16_t>(2, 2) = 65535;  // 7-Scenes marks invalid depth this way
  test::write_image(dataset.record(0).depth_path, depth);
  EXPECT_FLOAT_EQ(dataset.load(0, kFakeExpect).depth.at<float>(2, 2), 0.0f);
}

// ---- broken folders, detected when the dataset is opened ---------------------------------

TEST(RgbdDatasetOpenErrors, MissingFolder) {
  test::TempDir dir;
  expect_error([&] { (void)RgbdDataset::open_tum(dir / "nowhere"); },
               {"nowhere", "dataset folder does not exist"});
}

TEST(RgbdDatasetOpenErrors, FileInsteadOfFolder) {
  test::TempDir dir;
  test::write_file(dir / "file.txt", "x");
  expect_error([&] { (void)RgbdDataset::open_tum(dir / "file.txt"); },
               {"file.txt", "is not a folder"});
}

TEST(RgbdDatasetOpenErrors, MissingRgbList) {
  test::TempDir dir;
  const auto root = test::write_fake_tum(dir, test::three_fake_frames(), false);
  std::filesystem::remove(root / "rgb.txt");
  expect_error([&] { (void)RgbdDataset::open_tum(root); }, {"rgb.txt", "missing"});
}

TEST(RgbdDatasetOpenErrors, MissingDepthListSaysThereIsNoDepth) {
  test::TempDir dir;
  const auto root = test::write_fake_tum(dir, test::three_fake_frames(), false);
  std::filesystem::remove(root / "depth.txt");
  expect_error([&] { (void)RgbdDataset::open_tum(root); },
               {"depth.txt", "no depth.txt", "needs RGB-D"});
}

TEST(RgbdDatasetOpenErrors, ZeroAssociatedFrames) {
  test::TempDir dir;
  const auto root = test::write_fake_tum(
      dir, {{"100.000000", "101.000000"}, {"100.033000", "101.033000"}}, false);
  expect_error([&] { (void)RgbdDataset::open_tum(root); },
               {root.string(), "zero associated frames", "0.02 s"});
}

TEST(RgbdDatasetOpenErrors, NonPositiveAssociationWindow) {
  test::TempDir dir;
  const auto root = test::write_fake_tum(dir, test::three_fake_frames(), false);
  expect_error([&] { (void)RgbdDataset::open_tum(root, 0.0); }, {"must be > 0 s"});
}

struct BrokenListCase {
  std::string name;
  std::string file;  // which list is rewritten
  std::string text;
  std::vector<std::string> words;
};

class BrokenTumFolder : public ::testing::TestWithParam<BrokenListCase> {};

TEST_P(BrokenTumFolder, OpenThrowsErrorNamingTheListAndLine) {
  test::TempDir dir;
  const bool associations = GetParam().file == "associations.txt";
  const auto root = test::write_fake_tum(dir, test::three_fake_frames(), associations);
  test::write_file(root / GetParam().file, GetParam().text);
  auto words = GetParam().words;
  words.push_back(GetParam().file);
  expect_error([&] { (void)RgbdDataset::open_tum(root); }, words);
}

INSTANTIATE_TEST_SUITE_P(
    Lists, BrokenTumFolder,
    ::testing::Values(
        BrokenListCase{"association_missing_depth_column",
                       "associations.txt",
                       "100.000000 rgb/100.000000.png 100.010000\n",
                       {"line 1: expected 4 values", "found 3"}},
        BrokenListCase{"association_bad_depth_stamp",
                       "associations.txt",
                       "100.000000 rgb/100.000000.png x depth/100.010000.png\n",
                       {"line 1: timestamp 'x' is not a number"}},
        BrokenListCase{"association_duplicate_colour",
                       "associations.txt",
                       "100.000000 rgb/100.000000.png 100.010000 depth/100.010000.png\n"
                       "100.000000 rgb/100.000000.png 100.041000 depth/100.041000.png\n",
                       {"line 2: timestamp 100.000000 is a duplicate of line 1"}},
        BrokenListCase{"association_reused_depth",
                       "associations.txt",
                       "100.000000 rgb/100.000000.png 100.010000 depth/100.010000.png\n"
                       "100.033000 rgb/100.033000.png 100.010000 depth/100.010000.png\n",
                       {"line 2: depth timestamp 100.010000 is a duplicate of line 1"}},
        BrokenListCase{"association_missing_colour_image",
                       "associations.txt",
                       "100.000000 rgb/absent.png 100.010000 depth/100.010000.png\n",
                       {"none of the 1 listed colour images exists", "rgb/absent.png"}},
        BrokenListCase{"association_missing_depth_image",
                       "associations.txt",
                       "# comment\n100.000000 rgb/100.000000.png 100.010000 depth/absent.png\n",
                       {"none of the 1 listed depth images exists", "depth/absent.png"}},
        BrokenListCase{"association_empty", "associations.txt", "# nothing\n", {"lists no frames"}},
        BrokenListCase{"rgb_unordered",
                       "rgb.txt",
                       "100.033000 rgb/100.033000.png\n100.000000 rgb/100.000000.png\n",
                       {"line 2: timestamp 100.000000 is before line 1"}},
        BrokenListCase{"rgb_missing_image",
                       "rgb.txt",
                       "100.000000 rgb/gone.png\n",
                       {"none of the 1 listed colour images exists", "rgb/gone.png"}},
        // Found by fuzz/rgbd_dataset_fuzzer: a name longer than the system allows (ENAMETOOLONG)
        // made std::filesystem throw instead of counting as a missing image.
        BrokenListCase{"rgb_name_too_long",
                       "rgb.txt",
                       "100.000000 rgb/" + std::string(300, 'g') + ".png\n",
                       {"none of the 1 listed colour images exists", "rgb/ggg"}},
        BrokenListCase{
            "depth_malformed", "depth.txt", "# depth\n100.010000\n", {"line 2: expected 2 values"}},
        BrokenListCase{"depth_empty", "depth.txt", "# depth maps\n", {"lists no images"}}),
    [](const auto& info) { return info.param.name; });

TEST(RgbdDatasetOpenErrors, MalformedGroundTruthNamesItsLine) {
  test::TempDir dir;
  const auto root = test::write_fake_tum(dir, test::three_fake_frames(), true);
  test::write_file(root / "groundtruth.txt", "100.0 1 2 3 0 0 0 1\n100.1 1 2 3 0 0 0\n");
  expect_error([&] { (void)RgbdDataset::open_tum(root); },
               {"groundtruth.txt:2", "expected 8 values"});
}

// ---- broken images, detected when a frame is loaded --------------------------------------

class BrokenImage : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = test::write_fake_tum(dir_, test::three_fake_frames(), true);
    dataset_ = RgbdDataset::open_tum(root_);
  }
  void expect_load_error(const std::vector<std::string>& words) {
    expect_error([&] { (void)dataset_.load(0, kFakeExpect); }, words);
  }
  [[nodiscard]] const std::filesystem::path& colour() const {
    return dataset_.record(0).colour_path;
  }
  [[nodiscard]] const std::filesystem::path& depth() const { return dataset_.record(0).depth_path; }

  test::TempDir dir_;
  std::filesystem::path root_;
  RgbdDataset dataset_;
};

TEST_F(BrokenImage, ColourDeletedAfterOpen) {
  std::filesystem::remove(colour());
  expect_load_error({colour().string(), "does not exist"});
}

TEST_F(BrokenImage, UndecodableColour) {
  test::write_file(colour(), "not a png at all");
  expect_load_error({colour().string(), "cannot be decoded"});
}

TEST_F(BrokenImage, TruncatedDepth) {
  std::filesystem::resize_file(depth(), 40);
  expect_load_error({depth().string(), "truncated PNG", "IEND"});
}

// libjpeg decodes a JPEG cut short without an error (the missing rows come out grey), so the
// missing end-of-image marker is what finds it.
TEST_F(BrokenImage, TruncatedJpegColour) {
  const auto jpeg = colour().parent_path() / "cut.jpg";
  cv::Mat big;
  cv::resize(test::fake_colour(0), big, cv::Size(test::kFakeWidth, test::kFakeHeight));
  ASSERT_TRUE(cv::imwrite(jpeg.string(), big));
  const auto size = std::filesystem::file_size(jpeg);
  std::filesystem::resize_file(jpeg, size * 2 / 3);
  ASSERT_FALSE(cv::imread(jpeg.string()).empty()) << "OpenCV decodes the cut file silently";
  std::filesystem::rename(jpeg, colour());
  expect_load_error({colour().string(), "truncated JPEG", "end-of-image marker"});
}

TEST_F(BrokenImage, JpegPaddedWithZerosAfterItsEndIsComplete) {
  const auto jpeg = colour().parent_path() / "padded.jpg";
  ASSERT_TRUE(cv::imwrite(jpeg.string(), test::fake_colour(0)));
  {
    std::ofstream out(jpeg, std::ios::binary | std::ios::app);
    out << std::string(7, '\0');
  }
  std::filesystem::rename(jpeg, colour());
  EXPECT_EQ(dataset_.load(0, kFakeExpect).colour.type(), CV_8UC3);
}

TEST_F(BrokenImage, EmptyFile) {
  std::filesystem::resize_file(colour(), 0);
  expect_load_error({colour().string(), "empty (0 bytes)"});
}

// One missing image among good ones is that frame's problem, found when it is loaded; under
// BadFramePolicy::skip it becomes a BadFrame naming the file.
TEST_F(BrokenImage, MissingDepthIsTheBadFrameOfItsIndex) {
  std::filesystem::remove(dataset_.record(1).depth_path);
  const auto reopened = RgbdDataset::open_tum(root_);
  EXPECT_EQ(reopened.size(), 3U);
  expect_error([&] { (void)reopened.load(1, kFakeExpect, BadFramePolicy::fail); },
               {reopened.record(1).depth_path.string(), "does not exist"});
  const LoadedFrame skipped = reopened.load(1, kFakeExpect, BadFramePolicy::skip);
  ASSERT_TRUE(std::holds_alternative<BadFrame>(skipped));
  EXPECT_EQ(std::get<BadFrame>(skipped).file, reopened.record(1).depth_path);
  EXPECT_EQ(std::get<BadFrame>(skipped).problem, "image file does not exist");
  EXPECT_TRUE(
      std::holds_alternative<RgbdFrame>(reopened.load(2, kFakeExpect, BadFramePolicy::skip)));
}

TEST_F(BrokenImage, ColourOfWrongSize) {
  cv::Mat small;
  cv::resize(test::fake_colour(0), small, cv::Size(16, 12));
  test::write_image(colour(), small);
  expect_load_error({colour().string(), "image is 16x12, expected 32x24"});
}

TEST_F(BrokenImage, SixteenBitColour) {
  cv::Mat deep;
  test::fake_colour(0).convertTo(deep, CV_16UC3, 256.0);
  test::write_image(colour(), deep);
  expect_load_error(
      {colour().string(), "colour image must be 8-bit, got 16-bit unsigned 3-channel"});
}

TEST_F(BrokenImage, EightBitDepth) {
  cv::Mat shallow;
  test::fake_depth(100).convertTo(shallow, CV_8U, 0.1);
  test::write_image(depth(), shallow);
  expect_load_error(
      {depth().string(), "depth image must be 16-bit single-channel", "8-bit unsigned 1-channel"});
}

TEST_F(BrokenImage, ColourImageGivenAsDepth) {
  test::write_image(depth(), test::fake_colour(0));
  expect_load_error(
      {depth().string(), "depth image must be 16-bit single-channel", "8-bit unsigned 3-channel"});
}

TEST_F(BrokenImage, EmptyDepth) {
  test::write_image(depth(), cv::Mat::zeros(kFakeHeight, kFakeWidth, CV_16UC1));
  expect_load_error({depth().string(), "empty depth"});
}

TEST_F(BrokenImage, DepthOfWrongSize) {
  test::write_image(depth(), cv::Mat(kFakeHeight + 1, kFakeWidth, CV_16UC1, cv::Scalar(900)));
  expect_load_error({depth().string(), "image is 32x25, expected 32x24"});
}

TEST_F(BrokenImage, IndexOutOfRangeAndBadFactor) {
  expect_error([&] { (void)dataset_.load(3, kFakeExpect); },
               {root_.string(), "frame 3 does not exist (the dataset has 3 frames)"});
  RgbdImageExpectations zero_factor = kFakeExpect;
  zero_factor.depth_map_factor = 0.0;
  expect_error([&] { (void)dataset_.load(0, zero_factor); }, {"depth map factor must be > 0"});
}

// ---- the real sequences in ../shared -----------------------------------------------------

std::size_t count_association_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::size_t lines = 0;
  std::string text;
  while (std::getline(in, text)) {
    lines += (!text.empty() && text.front() != '#') ? 1 : 0;
  }
  return lines;
}

// Median of the valid depth, in metres.
double median_depth(const cv::Mat& depth) {
  std::vector<float> valid;
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      if (depth.at<float>(y, x) > 0.0f) {
        valid.push_back(depth.at<float>(y, x));
      }
    }
  }
  std::nth_element(valid.begin(), valid.begin() + static_cast<long>(valid.size() / 2), valid.end());
  return valid[valid.size() / 2];
}

struct RealSequence {
  std::string folder;
  double depth_map_factor;
  double first_timestamp;
  double last_timestamp;
};

class RealTumSequence : public ::testing::TestWithParam<RealSequence> {};

TEST_P(RealTumSequence, IndexMatchesAssociationsAndFramesDecode) {
  const RealSequence& sequence = GetParam();
  STILLSLAM_REQUIRE_SHARED(root, "data/" + sequence.folder);
  const auto dataset = RgbdDataset::open_tum(root);
  EXPECT_EQ(dataset.size(), count_association_lines(root / "associations.txt"));
  EXPECT_DOUBLE_EQ(dataset.records().front().timestamp, sequence.first_timestamp);
  EXPECT_DOUBLE_EQ(dataset.records().back().timestamp, sequence.last_timestamp);
  ASSERT_TRUE(dataset.ground_truth().has_value());
  EXPECT_GT(dataset.ground_truth()->size(), dataset.size() / 2);

  const RgbdImageExpectations expect{640, 480, sequence.depth_map_factor, true};
  for (const std::size_t index : {std::size_t{0}, dataset.size() - 1}) {
    const RgbdFrame frame = dataset.load(index, expect);
    EXPECT_EQ(frame.colour.type(), CV_8UC3);
    EXPECT_EQ(frame.grey.size(), cv::Size(640, 480));
    double most = 0.0;
    cv::minMaxLoc(frame.depth, nullptr, &most);
    // Hand-held indoor sequences: a median depth of a metre or two, nothing beyond 15 m.
    const double median = median_depth(frame.depth);
    EXPECT_GT(median, 0.4) << sequence.folder << " frame " << index;
    EXPECT_LT(median, 5.0) << sequence.folder << " frame " << index;
    EXPECT_LT(most, 15.0) << sequence.folder << " frame " << index;
  }
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, RealTumSequence,
    ::testing::Values(RealSequence{"bonn_crowd_f000-399", 5000.0, 1548339819.87426,
                                   1548339833.24811},
                      RealSequence{"7scenes_redkitchen_f000-599", 1000.0, 0.0, 19.966667},
                      RealSequence{"tum/rgbd_dataset_freiburg1_desk_9frames", 5000.0,
                                   1305031453.359684, 1305031453.627706},
                      RealSequence{"tum/rgbd_dataset_freiburg3_walking_xyz_1frame", 5000.0,
                                   1341846313.592026, 1341846313.592026}),
    [](const auto& info) {
      std::string name = info.param.folder.substr(info.param.folder.rfind('/') + 1);
      std::replace_if(
          name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
      return name;
    });

TEST(RealTumSequences, AssociatingTheListsReproducesTheShippedAssociations) {
  STILLSLAM_REQUIRE_SHARED(bonn, "data/bonn_crowd_f000-399");
  // Same folder without associations.txt: the lists and images, linked into a temp folder.
  test::TempDir dir;
  const auto root = dir / "bonn";
  std::filesystem::create_directories(root);
  for (const char* name : {"rgb.txt", "depth.txt"}) {
    std::filesystem::copy_file(bonn / name, root / name);
  }
  std::filesystem::create_directory_symlink(bonn / "rgb", root / "rgb");
  std::filesystem::create_directory_symlink(bonn / "depth", root / "depth");
  const auto shipped = RgbdDataset::open_tum(bonn);
  const auto associated = RgbdDataset::open_tum(root);
  ASSERT_EQ(associated.size(), shipped.size());
  for (std::size_t i = 0; i < shipped.size(); ++i) {
    EXPECT_EQ(associated.record(i).timestamp, shipped.record(i).timestamp) << i;
    EXPECT_EQ(associated.record(i).depth_timestamp, shipped.record(i).depth_timestamp) << i;
    EXPECT_EQ(associated.record(i).depth_path.filename(), shipped.record(i).depth_path.filename());
  }
}

TEST(RealTumSequences, RgbOnlyFolderSaysItHasNoDepth) {
  STILLSLAM_REQUIRE_SHARED(root, "data/tum/rgbd_dataset_freiburg3_walking_halfsphere_10rgb_only");
  expect_error(
      [&] { (void)RgbdDataset::open_tum(root); },
      {"rgbd_dataset_freiburg3_walking_halfsphere_10rgb_only", "depth.txt", "no depth.txt"});
}

}  // namespace
}  // namespace stillslam
