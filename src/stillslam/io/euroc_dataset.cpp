#include "stillslam/io/euroc_dataset.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include <fmt/format.h>
#include <opencv2/core/persistence.hpp>

#include "stillslam/io/image_validation.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/opencv_yaml.hpp"

namespace stillslam {
namespace {

// ---- sensor.yaml -------------------------------------------------------------------------

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw Error(file, "cannot be opened for reading");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<double> read_numbers(const std::filesystem::path& file, const cv::FileNode& node,
                                 const char* key, std::size_t count) {
  if (node.empty()) {
    throw Error(file, fmt::format("key '{}' is missing", key));
  }
  if (!node.isSeq() || node.size() != count) {
    throw Error(file, fmt::format("key '{}' must be a sequence of {} numbers", key, count));
  }
  std::vector<double> numbers;
  for (const auto& element : node) {
    if (!element.isReal() && !element.isInt()) {
      throw Error(file, fmt::format("key '{}' must be a sequence of {} numbers", key, count));
    }
    numbers.push_back(static_cast<double>(element));
  }
  return numbers;
}

std::string read_word(const std::filesystem::path& file, const cv::FileNode& node,
                      const char* key) {
  if (node.empty() || !node.isString()) {
    throw Error(file, fmt::format("key '{}' is missing or not a word", key));
  }
  return static_cast<std::string>(node);
}

SE3 read_body_from_sensor(const std::filesystem::path& file, const cv::FileNode& node) {
  if (node.empty() || !node.isMap()) {
    throw Error(file, "key 'T_BS' is missing or not a mapping with rows, cols and data");
  }
  if (static_cast<int>(node["rows"]) != 4 || static_cast<int>(node["cols"]) != 4) {
    throw Error(file, "key 'T_BS' must be 4x4 (rows: 4, cols: 4)");
  }
  const auto data = read_numbers(file, node["data"], "T_BS.data", 16);
  Eigen::Matrix4d matrix;
  for (int i = 0; i < 16; ++i) {
    matrix(i / 4, i % 4) = data[static_cast<std::size_t>(i)];
  }
  const Eigen::Matrix3d rotation = matrix.topLeftCorner<3, 3>();
  const double orthogonality =
      (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!matrix.allFinite() || orthogonality > 1e-3 || rotation.determinant() < 0.0 ||
      (matrix.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    throw Error(file,
                "key 'T_BS' is not a rigid transform (rotation block not orthonormal or "
                "last row not 0 0 0 1)");
  }
  return SE3::from_matrix(matrix);
}

// ---- csv files ---------------------------------------------------------------------------

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> values;
  std::string current;
  for (const char c : line) {
    if (c == ',') {
      values.push_back(std::move(current));
      current.clear();
    } else if (c != ' ' && c != '\t' && c != '\r') {
      current.push_back(c);
    }
  }
  values.push_back(std::move(current));
  return values;
}

std::int64_t parse_nanoseconds(const std::filesystem::path& file, std::size_t line,
                               const std::string& text) {
  std::int64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || stop != end || text.empty() || value < 0) {
    throw Error(file, fmt::format("line {}: timestamp '{}' is not a whole number of "
                                  "nanoseconds",
                                  line, text));
  }
  return value;
}

double parse_number(const std::filesystem::path& file, std::size_t line, const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || stop != end || text.empty() || !std::isfinite(value)) {
    throw Error(file, fmt::format("line {}: '{}' is not a number", line, text));
  }
  return value;
}

// Nanoseconds to seconds without losing the sub-microsecond part to one big multiplication.
double to_seconds(std::int64_t nanoseconds) {
  return static_cast<double>(nanoseconds / 1'000'000'000) +
         static_cast<double>(nanoseconds % 1'000'000'000) * 1e-9;
}

struct CsvRow {
  std::size_t line;
  std::vector<std::string> values;
};

// Data lines of an ASL csv file ('#' lines are the header and comments).
std::vector<CsvRow> read_csv_rows(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw Error(file, "cannot be opened for reading");
  }
  std::vector<CsvRow> rows;
  std::string text;
  std::size_t line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (text.find_first_not_of(" \t\r") == std::string::npos || text.front() == '#') {
      continue;
    }
    rows.push_back({line, split_csv(text)});
  }
  return rows;
}

struct CameraImage {
  std::int64_t timestamp_ns;
  std::filesystem::path path;
};

std::vector<CameraImage> read_camera_list(const std::filesystem::path& camera_folder) {
  const auto csv = camera_folder / "data.csv";
  if (!std::filesystem::exists(csv)) {
    throw Error(csv, "missing: every EuRoC camera folder has a data.csv image list");
  }
  std::vector<CameraImage> images;
  std::size_t previous_line = 0;
  for (const auto& row : read_csv_rows(csv)) {
    if (row.values.size() != 2) {
      throw Error(csv, fmt::format("line {}: expected 'timestamp [ns],filename', found {} "
                                   "values",
                                   row.line, row.values.size()));
    }
    const std::int64_t stamp = parse_nanoseconds(csv, row.line, row.values[0]);
    if (!images.empty() && stamp <= images.back().timestamp_ns) {
      throw Error(csv,
                  fmt::format("line {}: timestamp {} is {} line {}'s; timestamps must "
                              "increase",
                              row.line, stamp,
                              stamp == images.back().timestamp_ns ? "a duplicate of" : "before",
                              previous_line));
    }
    const auto path = (camera_folder / "data" / row.values[1]).lexically_normal();
    std::error_code refused;  // a name too long for the system is no image either
    if (!std::filesystem::is_regular_file(path, refused)) {
      throw Error(csv, fmt::format("line {}: image '{}' does not exist ({})", row.line,
                                   row.values[1], path.string()));
    }
    images.push_back({stamp, path});
    previous_line = row.line;
  }
  if (images.empty()) {
    throw Error(csv, "lists no images");
  }
  return images;
}

std::filesystem::path mav0_folder(const std::filesystem::path& root) {
  if (!std::filesystem::exists(root)) {
    throw Error(root, "dataset folder does not exist");
  }
  if (!std::filesystem::is_directory(root)) {
    throw Error(root, "is not a folder (expected a EuRoC sequence folder with mav0/)");
  }
  const auto absolute = std::filesystem::absolute(root).lexically_normal();
  if (std::filesystem::is_directory(absolute / "mav0")) {
    return absolute / "mav0";
  }
  if (std::filesystem::is_directory(absolute / "cam0")) {
    return absolute;  // the mav0 folder itself
  }
  throw Error(root, "not a EuRoC sequence: it has no mav0/ folder (nor cam0/)");
}

}  // namespace

EurocCamera read_euroc_camera(const std::filesystem::path& sensor_yaml) {
  if (!std::filesystem::exists(sensor_yaml)) {
    throw Error(sensor_yaml, "missing: the camera calibration sensor.yaml does not exist");
  }
  std::string text = read_text(sensor_yaml);
  check_yaml_for_opencv(sensor_yaml, text);
  if (!text.starts_with("%YAML")) {
    text = "%YAML:1.0\n" + text;  // ASL files omit the header OpenCV insists on
  }
  cv::FileStorage storage;
  try {
    storage.open(text,
                 cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const std::exception& e) {
    // Not only cv::Exception: OpenCV's YAML parser lets std::length_error out on some malformed
    // input (found by fuzz/euroc_camera_fuzzer).
    throw Error(sensor_yaml, "cannot be parsed as YAML: " + std::string(e.what()));
  }
  if (!storage.isOpened() || !storage.root().isMap()) {
    throw Error(sensor_yaml, "cannot be parsed as YAML");
  }
  const cv::FileNode root = storage.root();
  const std::string model = read_word(sensor_yaml, root["camera_model"], "camera_model");
  if (model != "pinhole") {
    throw Error(sensor_yaml, "key 'camera_model' is '" + model + "'; only pinhole is supported");
  }
  const std::string distortion_model =
      read_word(sensor_yaml, root["distortion_model"], "distortion_model");
  if (distortion_model != "radial-tangential") {
    throw Error(sensor_yaml, "key 'distortion_model' is '" + distortion_model +
                                 "'; only radial-tangential is supported");
  }
  const auto intrinsics = read_numbers(sensor_yaml, root["intrinsics"], "intrinsics", 4);
  const auto resolution = read_numbers(sensor_yaml, root["resolution"], "resolution", 2);
  const cv::FileNode coefficients_node = root["distortion_coefficients"];
  const auto coefficients =
      read_numbers(sensor_yaml, coefficients_node, "distortion_coefficients",
                   coefficients_node.isSeq() && coefficients_node.size() == 5 ? 5 : 4);
  if (!(intrinsics[0] > 0.0 && intrinsics[1] > 0.0)) {
    throw Error(sensor_yaml, "key 'intrinsics': focal lengths fu, fv must be > 0");
  }
  if (!(resolution[0] >= 1.0 && resolution[1] >= 1.0) ||
      resolution[0] != std::floor(resolution[0]) || resolution[1] != std::floor(resolution[1])) {
    throw Error(sensor_yaml, "key 'resolution' must be two positive integers [width, height]");
  }
  const int width = static_cast<int>(resolution[0]);
  const int height = static_cast<int>(resolution[1]);
  if (!(intrinsics[2] >= 0.0 && intrinsics[2] < width && intrinsics[3] >= 0.0 &&
        intrinsics[3] < height)) {
    throw Error(sensor_yaml, "key 'intrinsics': principal point (cu, cv) is outside the image");
  }
  EurocCamera camera;
  camera.camera = PinholeCamera(
      intrinsics[0], intrinsics[1], intrinsics[2], intrinsics[3], width, height,
      RadialTangentialDistortion{coefficients[0], coefficients[1], coefficients[2], coefficients[3],
                                 coefficients.size() == 5 ? coefficients[4] : 0.0});
  camera.body_from_camera = read_body_from_sensor(sensor_yaml, root["T_BS"]);
  const cv::FileNode rate = root["rate_hz"];
  camera.rate_hz = rate.isInt() || rate.isReal() ? static_cast<double>(rate) : 0.0;
  return camera;
}

Trajectory read_euroc_ground_truth(const std::filesystem::path& csv, const SE3& body_from_camera) {
  Trajectory trajectory;
  std::int64_t previous = -1;
  for (const auto& row : read_csv_rows(csv)) {
    if (row.values.size() < 8) {
      throw Error(csv, fmt::format("line {}: expected at least 8 values (timestamp [ns], "
                                   "p_RS_R xyz, q_RS wxyz), found {}",
                                   row.line, row.values.size()));
    }
    const std::int64_t stamp = parse_nanoseconds(csv, row.line, row.values[0]);
    if (stamp <= previous) {
      throw Error(csv, fmt::format("line {}: timestamp {} does not increase", row.line, stamp));
    }
    previous = stamp;
    std::array<double, 7> v{};
    for (std::size_t i = 0; i < 7; ++i) {
      v[i] = parse_number(csv, row.line, row.values[i + 1]);
    }
    const Eigen::Quaterniond q_world_body(v[3], v[4], v[5], v[6]);  // EuRoC order: w x y z
    if (q_world_body.norm() < 1e-6) {
      throw Error(csv, fmt::format("line {}: the quaternion q_RS is zero", row.line));
    }
    const SE3 world_from_body(q_world_body, Eigen::Vector3d(v[0], v[1], v[2]));
    trajectory.push_back({to_seconds(stamp), world_from_body * body_from_camera});
  }
  if (trajectory.empty()) {
    throw Error(csv, "lists no poses");
  }
  return trajectory;
}

EurocDataset EurocDataset::open(const std::filesystem::path& root) {
  EurocDataset dataset;
  dataset.root_ = mav0_folder(root);
  const auto cam0 = dataset.root_ / "cam0";
  const auto cam1 = dataset.root_ / "cam1";
  for (const auto& folder : {cam0, cam1}) {
    if (!std::filesystem::is_directory(folder)) {
      throw Error(folder, "missing: a EuRoC stereo sequence has mav0/cam0 and mav0/cam1");
    }
  }
  dataset.left_ = read_euroc_camera(cam0 / "sensor.yaml");
  dataset.right_ = read_euroc_camera(cam1 / "sensor.yaml");
  const auto left = read_camera_list(cam0);
  const auto right = read_camera_list(cam1);

  // Both lists increase strictly, so equal stamps pair in one merge pass.
  std::size_t l = 0;
  std::size_t r = 0;
  while (l < left.size() && r < right.size()) {
    if (left[l].timestamp_ns < right[r].timestamp_ns) {
      ++dataset.unpaired_left_;
      ++l;
    } else if (right[r].timestamp_ns < left[l].timestamp_ns) {
      ++dataset.unpaired_right_;
      ++r;
    } else {
      StereoFrameRecord record;
      record.index = dataset.records_.size();
      record.timestamp_ns = left[l].timestamp_ns;
      record.timestamp = to_seconds(left[l].timestamp_ns);
      record.left_path = left[l].path;
      record.right_path = right[r].path;
      dataset.records_.push_back(std::move(record));
      ++l;
      ++r;
    }
  }
  dataset.unpaired_left_ += left.size() - l;
  dataset.unpaired_right_ += right.size() - r;
  if (dataset.records_.empty()) {
    throw Error(dataset.root_,
                "no cam0 image has a cam1 image with the same timestamp (zero "
                "stereo pairs)");
  }
  const auto ground_truth = dataset.root_ / "state_groundtruth_estimate0" / "data.csv";
  if (std::filesystem::exists(ground_truth)) {
    dataset.ground_truth_ = read_euroc_ground_truth(ground_truth, dataset.left_.body_from_camera);
  }
  return dataset;
}

StereoFrame EurocDataset::load(std::size_t index) const {
  if (index >= records_.size()) {
    throw Error(root_, fmt::format("frame {} does not exist (the dataset has {} stereo pairs)",
                                   index, records_.size()));
  }
  const StereoFrameRecord& record = records_[index];
  StereoFrame frame;
  frame.index = record.index;
  frame.timestamp = record.timestamp;
  frame.left_path = record.left_path;
  frame.right_path = record.right_path;
  frame.left = read_grey_image(record.left_path, left_.camera.width(), left_.camera.height());
  frame.right = read_grey_image(record.right_path, right_.camera.width(), right_.camera.height());
  return frame;
}

}  // namespace stillslam
