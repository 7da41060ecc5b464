#include "stillslam/io/trajectory_io.hpp"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr std::size_t kTumValuesPerLine = 8;

bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == ',' || c == '\r';
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t position = 0;
  while (position < line.size()) {
    while (position < line.size() && is_separator(line[position])) {
      ++position;
    }
    const std::size_t start = position;
    while (position < line.size() && !is_separator(line[position])) {
      ++position;
    }
    if (position > start) {
      fields.push_back(line.substr(start, position - start));
    }
  }
  return fields;
}

std::string location(const std::filesystem::path& file, std::size_t line_number) {
  return file.string() + ":" + std::to_string(line_number);
}

double parse_value(std::string_view field, const std::filesystem::path& file,
                   std::size_t line_number) {
  // Python's float() (what the TUM tools use) accepts a leading '+'; from_chars does not.
  std::string_view digits = field;
  if (digits.size() > 1 && digits.front() == '+') {
    digits.remove_prefix(1);
  }
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error != std::errc() || end != digits.data() + digits.size()) {
    throw Error(location(file, line_number) + ": '" + std::string(field) + "' is not a number");
  }
  if (!std::isfinite(value)) {
    throw Error(location(file, line_number) + ": non-finite value '" + std::string(field) + "'");
  }
  return value;
}

StampedPose parse_tum_line(std::string_view line, const std::filesystem::path& file,
                           std::size_t line_number) {
  const auto fields = split_fields(line);
  if (fields.size() != kTumValuesPerLine) {
    throw Error(location(file, line_number) +
                ": expected 8 values (timestamp tx ty tz qx qy qz qw)" + ", found " +
                std::to_string(fields.size()));
  }
  std::array<double, kTumValuesPerLine> v{};
  for (std::size_t i = 0; i < kTumValuesPerLine; ++i) {
    v[i] = parse_value(fields[i], file, line_number);
  }
  const Eigen::Quaterniond rotation(v[7], v[4], v[5], v[6]);
  if (!(rotation.norm() > 0.0)) {
    throw Error(location(file, line_number) + ": zero quaternion cannot be normalised");
  }
  StampedPose pose;
  pose.timestamp = v[0];
  pose.pose = SE3(rotation, Eigen::Vector3d(v[1], v[2], v[3]));  // SE3 normalises
  return pose;
}

bool is_blank_or_comment(std::string_view line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first == std::string_view::npos || line[first] == '#';
}

}  // namespace

Trajectory read_tum_trajectory(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw Error(file, "cannot open trajectory file");
  }
  Trajectory trajectory;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (is_blank_or_comment(line)) {
      continue;
    }
    trajectory.push_back(parse_tum_line(line, file, line_number));
  }
  if (in.bad()) {
    throw Error(file, "read error after line " + std::to_string(line_number));
  }
  return trajectory;
}

void write_tum_trajectory(const std::filesystem::path& file, const Trajectory& trajectory) {
  write_file_atomically(file, [&trajectory](std::ostream& out) {
    out << "# timestamp tx ty tz qx qy qz qw\n";
    for (const auto& [timestamp, pose] : trajectory) {
      const Eigen::Vector3d& t = pose.translation();
      const Eigen::Quaterniond& q = pose.rotation();
      out << fmt::format("{:.6f} {} {} {} {} {} {} {}\n", timestamp, t.x(), t.y(), t.z(), q.x(),
                         q.y(), q.z(), q.w());
    }
  });
}

void write_kitti_trajectory(const std::filesystem::path& file, const Trajectory& trajectory) {
  write_file_atomically(file, [&trajectory](std::ostream& out) {
    for (const auto& stamped : trajectory) {
      const Eigen::Matrix<double, 3, 4> m = stamped.pose.matrix3x4();
      out << fmt::format("{} {} {} {} {} {} {} {} {} {} {} {}\n", m(0, 0), m(0, 1), m(0, 2),
                         m(0, 3), m(1, 0), m(1, 1), m(1, 2), m(1, 3), m(2, 0), m(2, 1), m(2, 2),
                         m(2, 3));
    }
  });
}

}  // namespace stillslam
