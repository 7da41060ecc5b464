#include "stillslam/settings/setting_value.hpp"

#include <charconv>
#include <cmath>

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
