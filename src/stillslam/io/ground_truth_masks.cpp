#include "stillslam/io/ground_truth_masks.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "stillslam/io/tum_file_list.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {

std::optional<GroundTruthMasks> GroundTruthMasks::find(const std::filesystem::path& root) {
  const std::filesystem::path list = root / "masks.txt";
  std::error_code ignored;
  if (!std::filesystem::is_regular_file(list, ignored)) {
    return std::nullopt;
  }
  GroundTruthMasks masks;
  for (const TumListEntry& entry : read_tum_list(list, 1)) {
    masks.timestamps_.push_back(entry.timestamp);
    masks.files_.push_back(root / entry.fields[0]);
  }
  return masks;
}

cv::Mat GroundTruthMasks::load(double timestamp) const {
  const auto it = std::lower_bound(timestamps_.begin(), timestamps_.end(), timestamp - 1e-3);
  if (it == timestamps_.end() || std::abs(*it - timestamp) > 1e-3) {
    return {};
  }
  const std::filesystem::path& file = files_[static_cast<std::size_t>(it - timestamps_.begin())];
  cv::Mat mask = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (mask.empty()) {
    throw Error(file, "ground-truth mask is missing or cannot be decoded");
  }
  if (mask.type() != CV_8UC1) {
    throw Error(file, "ground-truth mask must be 8-bit single-channel");
  }
  return mask;
}

KeypointConfusion& KeypointConfusion::operator+=(const KeypointConfusion& other) {
  true_positive += other.true_positive;
  false_positive += other.false_positive;
  false_negative += other.false_negative;
  true_negative += other.true_negative;
  return *this;
}

std::optional<double> KeypointConfusion::precision() const {
  const long called = true_positive + false_positive;
  return called > 0 ? std::optional(static_cast<double>(true_positive) / called) : std::nullopt;
}

std::optional<double> KeypointConfusion::recall() const {
  const long moving = true_positive + false_negative;
  return moving > 0 ? std::optional(static_cast<double>(true_positive) / moving) : std::nullopt;
}

KeypointConfusion score_keypoints(const cv::Mat& mask, const std::vector<cv::Point2f>& rejected,
                                  const std::vector<cv::Point2f>& kept) {
  auto on_object = [&](const cv::Point2f& p) {
    const int u = std::clamp(static_cast<int>(std::lround(p.x)), 0, mask.cols - 1);
    const int v = std::clamp(static_cast<int>(std::lround(p.y)), 0, mask.rows - 1);
    return mask.at<unsigned char>(v, u) != 0;
  };
  KeypointConfusion confusion;
  for (const cv::Point2f& p : rejected) {
    ++(on_object(p) ? confusion.true_positive : confusion.false_positive);
  }
  for (const cv::Point2f& p : kept) {
    ++(on_object(p) ? confusion.false_negative : confusion.true_negative);
  }
  return confusion;
}

}  // namespace stillslam
