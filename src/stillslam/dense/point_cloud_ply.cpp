#include "stillslam/dense/point_cloud_ply.hpp"

#include <array>
#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr std::string_view kProperties =
    "property float x\nproperty float y\nproperty float z\n"
    "property float nx\nproperty float ny\nproperty float nz\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\n";
constexpr std::size_t kRecordBytes = 6 * sizeof(float) + 3;

}  // namespace

void write_ply(const std::filesystem::path& file, const SurfaceCloud& cloud) {
  static_assert(std::endian::native == std::endian::little, "PLY is written little-endian");
  write_file_atomically(file, [&cloud](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment stillslam dense map\n"
        << "element vertex " << cloud.size() << '\n'
        << kProperties << "end_header\n";
    std::array<char, kRecordBytes> record{};
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const std::array<float, 6> values{cloud.points[i].x,  cloud.points[i].y,  cloud.points[i].z,
                                        cloud.normals[i].x, cloud.normals[i].y, cloud.normals[i].z};
      std::memcpy(record.data(), values.data(), sizeof(values));
      const cv::Vec3b bgr = cloud.colours.empty() ? cv::Vec3b(128, 128, 128) : cloud.colours[i];
      record[24] = static_cast<char>(bgr[2]);
      record[25] = static_cast<char>(bgr[1]);
      record[26] = static_cast<char>(bgr[0]);
      out.write(record.data(), record.size());
    }
  });
}

SurfaceCloud read_ply(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw Error(file, "cannot be opened");
  }
  std::string header;
  std::string line;
  while (std::getline(in, line) && line != "end_header") {
    header += line + '\n';
    if (header.size() > 4096) {
      break;
    }
  }
  std::size_t count = 0;
  const std::string expected_start = "ply\nformat binary_little_endian 1.0\n";
  const auto vertex = header.find("element vertex ");
  if (line != "end_header" || header.rfind(expected_start, 0) != 0 || vertex == std::string::npos ||
      header.find(std::string(kProperties)) == std::string::npos) {
    throw Error(file, "is not a stillslam dense map PLY (binary x y z nx ny nz red green blue)");
  }
  std::istringstream(header.substr(vertex + 15)) >> count;
  SurfaceCloud cloud;
  cloud.points.resize(count);
  cloud.normals.resize(count);
  cloud.colours.resize(count);
  std::array<char, kRecordBytes> record{};
  for (std::size_t i = 0; i < count; ++i) {
    if (!in.read(record.data(), record.size())) {
      throw Error(file, fmt::format("is truncated: {} of {} vertices", i, count));
    }
    std::array<float, 6> values{};
    std::memcpy(values.data(), record.data(), sizeof(values));
    cloud.points[i] = {values[0], values[1], values[2]};
    cloud.normals[i] = {values[3], values[4], values[5]};
    cloud.colours[i] = cv::Vec3b(static_cast<uchar>(record[26]), static_cast<uchar>(record[25]),
                                 static_cast<uchar>(record[24]));
  }
  return cloud;
}

}  // namespace stillslam
