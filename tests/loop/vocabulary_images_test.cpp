#include "stillslam/loop/vocabulary_images.hpp"

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

using ::testing::HasSubstr;

cv::Mat textured(int type) {
  cv::Mat image(240, 320, type);
  cv::randu(image, 0, type == CV_16UC1 ? 60000 : 256);
  return image;
}

void write_image(const std::filesystem::path& path, const cv::Mat& image) {
  std::filesystem::create_directories(path.parent_path());
  ASSERT_TRUE(cv::imwrite(path.string(), image)) << path;
}

TEST(VocabularyImages, FindsColourImagesAndSkipsDepthAndMasks) {
  const test::TempDir dir;
  const auto root = std::filesystem::canonical(dir.path());
  write_image(root / "seq" / "rgb" / "b.png", textured(CV_8UC3));
  write_image(root / "seq" / "rgb" / "a.jpg", textured(CV_8UC3));
  write_image(root / "other" / "C.JPEG", textured(CV_8UC1));
  write_image(root / "seq" / "depth" / "d.png", textured(CV_16UC1));
  write_image(root / "seq" / "Masks" / "m.png", textured(CV_8UC1));
  write_image(root / "seq" / "mask" / "m.png", textured(CV_8UC1));
  write_image(root / "seq" / "rgb" / "person_mask.png", textured(CV_8UC1));
  write_image(root / "7scenes" / "frame-000000.depth.png", textured(CV_16UC1));
  write_image(root / "seq" / "raw16.png", textured(CV_16UC1));  // depth outside a depth folder
  std::ofstream(root / "seq" / "rgb.txt") << "not an image\n";

  const auto images = find_vocabulary_training_images({root / "seq", root / "other", root});
  const std::vector<std::filesystem::path> expected = {
      root / "other" / "C.JPEG", root / "seq" / "raw16.png", root / "seq" / "rgb" / "a.jpg",
      root / "seq" / "rgb" / "b.png"};
  EXPECT_EQ(images, expected);  // sorted, each once although `root` covers the other two

  const auto extracted = extract_training_descriptors(images);
  EXPECT_EQ(extracted.skipped_16bit,
            std::vector<std::filesystem::path>{root / "seq" / "raw16.png"});
  ASSERT_EQ(extracted.used.size(), 3U);
  ASSERT_EQ(extracted.per_image.size(), 3U);
  std::size_t total = 0;
  for (const auto& descriptors : extracted.per_image) {
    EXPECT_EQ(descriptors.type(), CV_8UC1);
    EXPECT_EQ(descriptors.cols, 32);
    EXPECT_GT(descriptors.rows, 100);  // random texture is full of corners
    total += static_cast<std::size_t>(descriptors.rows);
  }
  EXPECT_EQ(extracted.descriptor_count, total);
}

TEST(VocabularyImages, OrbSettingsLimitTheFeatureCount) {
  OrbExtractorSettings settings;
  settings.n_features = 50;
  const auto descriptors = extract_descriptors_for_vocabulary(textured(CV_8UC1), settings);
  EXPECT_GT(descriptors.rows, 0);
  EXPECT_LE(descriptors.rows, 50);
}

TEST(VocabularyImages, PickEvenlySpreadsOverTheList) {
  std::vector<std::filesystem::path> images;
  for (int i = 0; i < 10; ++i) {
    images.emplace_back(std::to_string(i));
  }
  EXPECT_EQ(pick_evenly(images, 0), images);
  EXPECT_EQ(pick_evenly(images, 20), images);
  EXPECT_EQ(pick_evenly(images, 5), (std::vector<std::filesystem::path>{"0", "2", "4", "6", "8"}));
  EXPECT_EQ(pick_evenly(images, 3), (std::vector<std::filesystem::path>{"0", "3", "6"}));
}

TEST(VocabularyImages, MissingFoldersAndBrokenImagesAreErrorsNamingThem) {
  const test::TempDir dir;
  const auto missing = dir / "nowhere";
  try {
    (void)find_vocabulary_training_images({missing});
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr(missing.string()));
  }
  const auto broken = dir / "broken.png";
  std::ofstream(broken) << "definitely not a PNG";
  try {
    (void)read_training_grey(broken);
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr(broken.string()));
  }
}

}  // namespace
}  // namespace stillslam
