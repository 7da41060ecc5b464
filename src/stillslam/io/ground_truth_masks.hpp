#pragma once
// Ground-truth dynamic masks of a sequence (dynaug's masks.txt + masks/<ts>.png: uint8,
// 0 = static, k > 0 = moving object k), for scoring which keypoints a run called dynamic.
#include <filesystem>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace stillslam {

class GroundTruthMasks {
 public:
  // The masks listed in `root`/masks.txt, or nullopt when the sequence has none. Throws Error
  // naming the file for a malformed list.
  static std::optional<GroundTruthMasks> find(const std::filesystem::path& root);

  // The mask of the frame at `timestamp` (within 1 ms), or an empty Mat when none is listed.
  // Throws Error naming the file when it cannot be read or is not 8-bit single-channel.
  [[nodiscard]] cv::Mat load(double timestamp) const;
  [[nodiscard]] std::size_t size() const { return timestamps_.size(); }
  // The listed masks: timestamps (ascending) and their files, beside each other.
  [[nodiscard]] const std::vector<double>& timestamps() const { return timestamps_; }
  [[nodiscard]] const std::vector<std::filesystem::path>& files() const { return files_; }

 private:
  std::vector<double> timestamps_;
  std::vector<std::filesystem::path> files_;
};

// Keypoint classification against a mask: positives are keypoints on a moving object.
struct KeypointConfusion {
  long true_positive = 0;   // rejected, on a moving object
  long false_positive = 0;  // rejected, static
  long false_negative = 0;  // kept, on a moving object
  long true_negative = 0;   // kept, static

  KeypointConfusion& operator+=(const KeypointConfusion& other);
  [[nodiscard]] std::optional<double> precision() const;
  [[nodiscard]] std::optional<double> recall() const;
};

[[nodiscard]] KeypointConfusion score_keypoints(const cv::Mat& mask,
                                                const std::vector<cv::Point2f>& rejected,
                                                const std::vector<cv::Point2f>& kept);

}  // namespace stillslam
