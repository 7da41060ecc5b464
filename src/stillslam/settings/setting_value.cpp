#include "stillslam/settings/setting_value.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace stillslam {
namespace {

template <typename Number>
bool parse_whole(std::string_view text, Number& value) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') {
    ++begin;  // from_chars does not take a leading '+', people type it
  }
  const auto [stop, error] = std::from_chars(begin, end, value);
  return error == std::errc() && stop == end && begin != end;
}

}  // namespace

std::string SettingValue::description() const {
  switch (kind) {
    case Kind::integer:
      return fmt::format("the integer {}", integer);
    case Kind::real:
      return fmt::format("the number {}", real);
    case Kind::string:
      return fmt::format("the string '{}'", text);
    case Kind::sequence:
      return "a sequence";
    case Kind::mapping:
      return "a mapping (e.g. an !!opencv-matrix)";
    case Kind::empty:
      break;
  }
  return "an empty value";
}

bool SettingValue::same_as(const SettingValue& other) const {
  if (kind != other.kind) {
    return false;
  }
  switch (kind) {
    case Kind::integer:
      return integer == other.integer;
    case Kind::real:
      return real == other.real;
    case Kind::string:
      return text == other.text;
    case Kind::empty:
      return true;
    case Kind::sequence:
    case Kind::mapping:
      break;
  }
  return false;
}

double SettingValue::as_real() const {
  if (kind == Kind::integer) {
    return static_cast<double>(integer);
  }
  if (kind == Kind::real) {
    if (!std::isfinite(real)) {
      throw SettingValueProblem(fmt::format("must be a finite number, got {}", real));
    }
    return real;
  }
  throw SettingValueProblem("must be a number, got " + description());
}

std::int64_t SettingValue::as_integer() const {
  if (kind == Kind::integer) {
    return integer;
  }
  throw SettingValueProblem("must be an integer, got " + description());
}

bool SettingValue::as_flag() const {
  if (kind == Kind::integer && (integer == 0 || integer == 1)) {
    return integer == 1;
  }
  throw SettingValueProblem("must be 0 or 1, got " + description());
}

std::string SettingValue::as_string() const {
  if (kind == Kind::string || from_command_line) {  // "Key=" on the command line is ""
    return text;
  }
  throw SettingValueProblem("must be a string, got " + description());
}

std::vector<double> SettingValue::as_matrix(int wanted_rows, int wanted_cols) const {
  const auto count = static_cast<std::size_t>(wanted_rows * wanted_cols);
  std::vector<double> values;
  if (from_command_line) {
    std::string_view rest = text;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      double number = 0.0;
      if (!parse_whole(rest.substr(0, comma), number)) {
        throw SettingValueProblem(
            fmt::format("must be {} comma-separated numbers, got '{}'", count, text));
      }
      values.push_back(number);
      rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    }
  } else if (kind == Kind::mapping && rows == wanted_rows && cols == wanted_cols) {
    values = numbers;
  } else {
    throw SettingValueProblem(
        fmt::format("must be a {} x {} !!opencv-matrix, got {}", wanted_rows, wanted_cols,
                    kind == Kind::mapping && rows > 0 ? fmt::format("a {} x {} matrix", rows, cols)
                                                      : description()));
  }
  if (values.size() != count) {
    throw SettingValueProblem(fmt::format("must hold {} numbers, got {}", count, values.size()));
  }
  for (const double value : values) {
    if (!std::isfinite(value)) {
      throw SettingValueProblem(fmt::format("must hold finite numbers, got {}", value));
    }
  }
  return values;
}

SettingValue setting_value_from_node(const cv::FileNode& node) {
  SettingValue value;
  if (node.isInt()) {
    value.kind = SettingValue::Kind::integer;
    value.integer = static_cast<int>(node);
  } else if (node.isReal()) {
    value.kind = SettingValue::Kind::real;
    value.real = static_cast<double>(node);
  } else if (node.isString()) {
    value.kind = SettingValue::Kind::string;
    value.text = static_cast<std::string>(node);
  } else if (node.isSeq()) {
    value.kind = SettingValue::Kind::sequence;
  } else if (node.isMap()) {
    value.kind = SettingValue::Kind::mapping;
    const cv::FileNode data = node["data"];
    if (node["rows"].isInt() && node["cols"].isInt() && data.isSeq()) {
      value.rows = static_cast<int>(node["rows"]);
      value.cols = static_cast<int>(node["cols"]);
      for (const auto& element : data) {
        value.numbers.push_back(element.isReal() || element.isInt()
                                    ? static_cast<double>(element)
                                    : std::numeric_limits<double>::quiet_NaN());
      }
    }
  }
  return value;
}

SettingValue setting_value_from_text(std::string_view text) {
  SettingValue value;
  value.from_command_line = true;
  value.text = std::string(text);
  if (text.empty()) {
    return value;  // Kind::empty
  }
  if (parse_whole(text, value.integer)) {
    value.kind = SettingValue::Kind::integer;
  } else if (parse_whole(text, value.real)) {
    value.kind = SettingValue::Kind::real;
  } else {
    value.kind = SettingValue::Kind::string;
  }
  return value;
}

}  // namespace stillslam
