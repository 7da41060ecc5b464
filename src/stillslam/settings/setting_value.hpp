#pragma once
// One settings value as it arrived, from an OpenCV FileStorage node or from a "Key=Value"
// command-line override, before the key's own parser decides whether it is acceptable.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/persistence.hpp>

namespace stillslam {

// Thrown by value parsers with the problem only; the caller adds the file and the key.
class SettingValueProblem : public std::runtime_error {
 public:
  explicit SettingValueProblem(const std::string& problem) : std::runtime_error(problem) {}
};

struct SettingValue {
  enum class Kind { integer, real, string, sequence, mapping, empty };

  Kind kind = Kind::empty;
  std::int64_t integer = 0;
  double real = 0.0;
  std::string text;  // the string value; for an override the text as typed
  // An !!opencv-matrix mapping's rows, cols and data (row-major); empty for any other mapping.
  int rows = 0;
  int cols = 0;
  std::vector<double> numbers;
  bool from_command_line = false;

  // "the integer 5", "the number 1.5", "the string 'abc'", "a sequence", ... for messages.
  [[nodiscard]] std::string description() const;
  // Same kind and value (sequences and mappings never compare equal: they are not parsed).
  [[nodiscard]] bool same_as(const SettingValue& other) const;

  // Parsers used by the key registry; each throws SettingValueProblem naming what was wrong.
  [[nodiscard]] double as_real() const;           // an integer or a finite real
  [[nodiscard]] std::int64_t as_integer() const;  // an integer; a real is rejected as in ORB-SLAM3
  [[nodiscard]] bool as_flag() const;             // the integer 0 or 1 (Camera.RGB)
  [[nodiscard]] std::string as_string() const;    // a string (any typed text for an override)
  // A rows x cols !!opencv-matrix of finite numbers, row-major; on the command line the same
  // numbers separated by commas.
  [[nodiscard]] std::vector<double> as_matrix(int rows, int cols) const;
};

SettingValue setting_value_from_node(const cv::FileNode& node);
// Text typed on the command line: an integer, else a real number, else a string.
SettingValue setting_value_from_text(std::string_view text);

}  // namespace stillslam
