#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"
#include "synthetic_descriptors.hpp"

namespace stillslam {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

Vocabulary small_vocabulary() {
  std::mt19937_64 random(4);
  std::vector<cv::Mat> images;
  for (int image = 0; image < 5; ++image) {
    images.push_back(test::random_descriptor_mat(400, random));
  }
  VocabularySettings settings;
  settings.branching = 5;
  settings.depth = 3;
  return Vocabulary::train(images, settings);
}

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The file's FNV-1a 64 trailer, recomputed so that a test can corrupt the structure itself.
void reseal(std::string& bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i + 8 < bytes.size(); ++i) {
    hash ^= static_cast<std::uint8_t>(bytes[i]);
    hash *= 0x100000001b3ULL;
  }
  for (int i = 0; i < 8; ++i) {
    bytes[bytes.size() - 8 + static_cast<std::size_t>(i)] =
        static_cast<char>((hash >> (8 * i)) & 0xffU);
  }
}

void put_u32(std::string& bytes, std::size_t offset, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) {
    bytes[offset + static_cast<std::size_t>(i)] = static_cast<char>((value >> (8 * i)) & 0xffU);
  }
}

std::string load_error(const std::filesystem::path& path) {
  try {
    (void)Vocabulary::load(path);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(VocabularyFile, SaveLoadRoundTripGivesIdenticalTransforms) {
  const test::TempDir dir;
  const auto original = small_vocabulary();
  const auto path = dir / "small.stlvoc";
  original.save(path);
  const auto loaded = Vocabulary::load(path);
  EXPECT_EQ(loaded.serialise(), original.serialise());
  EXPECT_EQ(read_bytes(path), original.serialise());
  EXPECT_EQ(loaded.branching(), 5);
  EXPECT_EQ(loaded.depth(), 3);
  EXPECT_EQ(loaded.word_count(), original.word_count());
  EXPECT_EQ(loaded.training_image_count(), 5U);
  std::mt19937_64 random(77);
  for (int image = 0; image < 5; ++image) {
    const cv::Mat descriptors = test::random_descriptor_mat(250, random);
    const auto a = original.transform(descriptors, 1);
    const auto b = loaded.transform(descriptors, 1);
    EXPECT_EQ(a.bow, b.bow);
    EXPECT_EQ(a.features, b.features);
  }
  // Saving over an existing file replaces it.
  small_vocabulary().save(path);
  EXPECT_EQ(read_bytes(path), original.serialise());
}

TEST(VocabularyFile, MissingFileIsAnErrorNamingIt) {
  const test::TempDir dir;
  const auto path = dir / "absent.stlvoc";
  EXPECT_THAT(load_error(path), AllOf(HasSubstr(path.string()), HasSubstr("does not exist")));
}

TEST(VocabularyFile, SavingIntoAMissingFolderIsAnErrorNamingTheFile) {
  const test::TempDir dir;
  const auto path = dir / "no" / "such" / "folder.stlvoc";
  try {
    small_vocabulary().save(path);
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr(path.string()));
  }
}

TEST(VocabularyFile, CorruptFilesAreErrorsNamingTheFile) {
  const test::TempDir dir;
  const std::string good = small_vocabulary().serialise();
  const auto path = dir / "corrupt.stlvoc";
  auto expect_error = [&](const std::string& bytes, const std::string& problem) {
    write_bytes(path, bytes);
    EXPECT_THAT(load_error(path), AllOf(HasSubstr(path.string()), HasSubstr(problem)));
  };

  expect_error("", "shorter than");
  expect_error(good.substr(0, 30), "shorter than");
  for (const std::size_t kept : {good.size() / 3, good.size() / 2, good.size() - 1}) {
    expect_error(good.substr(0, kept), "truncated");
  }
  expect_error(good + "extra", "unexpected bytes");

  std::string wrong_magic = good;
  wrong_magic[0] = 'X';
  expect_error(wrong_magic, "wrong magic");
  expect_error(std::string(good.size(), 'a'), "wrong magic");

  std::string newer = good;
  put_u32(newer, 8, 2);
  expect_error(newer, "format version 2");

  std::string wide_descriptors = good;
  put_u32(wide_descriptors, 12, 64);
  expect_error(wide_descriptors, "descriptor size");

  std::string flipped = good;
  flipped[48 + 36 * 3 + 10] ^= 0x10;  // a bit of a centre
  expect_error(flipped, "checksum");

  std::string huge_count = good;
  put_u32(huge_count, 40, 0xffffffffU);  // must not try to allocate 150 GB
  expect_error(huge_count, "truncated");

  // A well-sealed file whose tree is inconsistent: the root claims one child more.
  std::string bad_tree = good;
  put_u32(bad_tree, 48, 6);
  reseal(bad_tree);
  expect_error(bad_tree, "malformed vocabulary");

  // A negative word weight, sealed.
  std::string bad_weight = good;
  const std::size_t nodes = small_vocabulary().node_count();
  const double negative = -1.0;
  std::uint64_t bits = 0;
  std::memcpy(&bits, &negative, sizeof bits);
  for (int i = 0; i < 8; ++i) {
    bad_weight[48 + 36 * nodes + static_cast<std::size_t>(i)] =
        static_cast<char>((bits >> (8 * i)) & 0xffU);
  }
  reseal(bad_weight);
  expect_error(bad_weight, "weight");
}

}  // namespace
}  // namespace stillslam
