#pragma once
// Writes small TUM-layout folders (rgb/, depth/, lists) into a TempDir for the io tests.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/temp_dir.hpp"

namespace stillslam::test {

constexpr int kFakeWidth = 32;
constexpr int kFakeHeight = 24;

// A colour image whose three channels differ, so channel order and grey conversion show.
inline cv::Mat fake_colour(int seed) {
  cv::Mat image(kFakeHeight, kFakeWidth, CV_8UC3);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      image.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<std::uint8_t>((x * 7 + seed) % 256),
                                            static_cast<std::uint8_t>((y * 11 + seed) % 256),
                                            static_cast<std::uint8_t>((x * y + seed) % 256));
    }
  }
  return image;
}

// Depth rising left to right from `raw_start`, with a hole (0) in the top-left pixel.
inline cv::Mat fake_depth(std::uint16_t raw_start) {
  cv::Mat depth(kFakeHeight, kFakeWidth, CV_16UC1);
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      depth.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(raw_start + x * 10);
    }
  }
  depth.at<std::uint16_t>(0, 0) = 0;
  return depth;
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

inline void write_image(const std::filesystem::path& path, const cv::Mat& image) {
  std::filesystem::create_directories(path.parent_path());
  cv::imwrite(path.string(), image);
}

struct FakeTumFrame {
  std::string rgb_stamp;
  std::string depth_stamp;
};

// A TUM folder whose frame i has colour fake_colour(i) and depth fake_depth(1000 + 100 i).
// Writes rgb.txt and depth.txt; associations.txt too when `with_associations`.
inline std::filesystem::path write_fake_tum(const TempDir& dir,
                                            const std::vector<FakeTumFrame>& frames,
                                            bool with_associations) {
  const auto root = dir / "sequence";
  std::string rgb = "# color images\n# timestamp filename\n";
  std::string depth = "# depth maps\n# timestamp filename\n";
  std::string associations;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string rgb_name = "rgb/" + frames[i].rgb_stamp + ".png";
    const std::string depth_name = "depth/" + frames[i].depth_stamp + ".png";
    write_image(root / rgb_name, fake_colour(static_cast<int>(i)));
    write_image(root / depth_name, fake_depth(static_cast<std::uint16_t>(1000 + 100 * i)));
    rgb += frames[i].rgb_stamp + " " + rgb_name + "\n";
    depth += frames[i].depth_stamp + " " + depth_name + "\n";
    associations += fmt::format("{} {} {} {}\n", frames[i].rgb_stamp, rgb_name,
                                frames[i].depth_stamp, depth_name);
  }
  write_file(root / "rgb.txt", rgb);
  write_file(root / "depth.txt", depth);
  if (with_associations) {
    write_file(root / "associations.txt", associations);
  }
  return root;
}

inline std::vector<FakeTumFrame> three_fake_frames() {
  return {{"100.000000", "100.010000"}, {"100.033000", "100.041000"}, {"100.066000", "100.072000"}};
}

}  // namespace stillslam::test
