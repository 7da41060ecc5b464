#pragma once
// Building blocks of the settings table (settings_registry.cpp and the per-stage key lists):
// value rules with the words their errors use, and keys bound to one field of Settings.
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "stillslam/settings/settings_registry.hpp"

namespace stillslam {
namespace setting_keys {

// A constraint on one value, with the words the error message uses for it.
template <typename T>
struct Rule {
  bool (*accepts)(T);
  std::string_view requirement;
};

inline constexpr Rule<double> kAnyReal{[](double) { return true; }, ""};
inline constexpr Rule<double> kPositive{[](double x) { return x > 0.0; }, "must be > 0"};
inline constexpr Rule<double> kNonNegativeReal{[](double x) { return x >= 0.0; }, "must be >= 0"};
inline constexpr Rule<double> kGreaterThanOne{[](double x) { return x > 1.0; }, "must be > 1"};
inline constexpr Rule<std::int64_t> kAtLeastOne{[](std::int64_t x) { return x >= 1; },
                                                "must be >= 1"};
inline constexpr Rule<std::int64_t> kNonNegative{[](std::int64_t x) { return x >= 0; },
                                                 "must be >= 0"};
inline constexpr Rule<std::int64_t> kPercent{[](std::int64_t x) { return x >= 1 && x <= 100; },
                                             "must be in 1..100"};

template <typename T>
inline void check(const Rule<T>& rule, T value) {
  if (!rule.accepts(value)) {
    throw SettingValueProblem(fmt::format("{}, got {}", rule.requirement, value));
  }
}

inline int to_int(std::int64_t value) {
  if (value > std::numeric_limits<int>::max() || value < std::numeric_limits<int>::min()) {
    throw SettingValueProblem(fmt::format("{} is out of range", value));
  }
  return static_cast<int>(value);
}

inline std::string print_real(double value) {
  return fmt::format("{}", value);
}

// `field` is a generic lambda returning a reference into Settings (const or not).
template <typename Field>
SettingKey real_key(std::string name, std::vector<std::string> aliases, std::string help,
                    Rule<double> rule, Field field) {
  return {std::move(name),
          std::move(aliases),
          std::move(help),
          false,
          [field, rule](Settings& s, const SettingValue& v) {
            const double value = v.as_real();
            check(rule, value);
            field(s) = value;
          },
          [field](const Settings& s) { return print_real(field(s)); }};
}

template <typename Field>
SettingKey int_key(std::string name, std::string help, Rule<std::int64_t> rule, Field field) {
  return {std::move(name),
          {},
          std::move(help),
          false,
          [field, rule](Settings& s, const SettingValue& v) {
            const std::int64_t value = v.as_integer();
            check(rule, value);
            field(s) = to_int(value);
          },
          [field](const Settings& s) { return std::to_string(field(s)); }};
}

// A 0/1 key.
template <typename Field>
SettingKey flag_key(std::string name, std::string help, Field field) {
  return {std::move(name),
          {},
          std::move(help),
          false,
          [field](Settings& s, const SettingValue& v) { field(s) = v.as_flag(); },
          [field](const Settings& s) { return std::string(field(s) ? "1" : "0"); }};
}

// A key naming one of an enum's values; `parse` returns nullopt for an unknown name and
// to_string(value) gives the name back.
template <typename Field, typename Parse>
SettingKey choice_key(std::string name, std::string help, std::string choices, Field field,
                      Parse parse) {
  return {std::move(name),
          {},
          std::move(help),
          false,
          [field, parse, choices](Settings& s, const SettingValue& v) {
            const std::string text = v.as_string();
            const auto value = parse(text);
            if (!value) {
              throw SettingValueProblem(fmt::format("must be {}, got '{}'", choices, text));
            }
            field(s) = *value;
          },
          [field](const Settings& s) { return std::string(to_string(field(s))); }};
}

inline constexpr Rule<double> kUnitInterval{[](double x) { return x >= 0.0 && x <= 1.0; },
                                            "must be in [0, 1]"};
inline constexpr Rule<double> kOpenUnitInterval{[](double x) { return x > 0.0 && x < 1.0; },
                                                "must be in (0, 1)"};

}  // namespace setting_keys

// The Semantics.* and Dynamics.* keys (semantic_setting_keys.cpp).
std::vector<SettingKey> semantic_setting_keys();
// The Stereo.* and Camera2.* keys (stereo_setting_keys.cpp).
std::vector<SettingKey> stereo_setting_keys();

// The Enhance.* keys (enhance_setting_keys.cpp).
std::vector<SettingKey> enhance_setting_keys();
// The Viewer.* keys (viewer_setting_keys.cpp).
std::vector<SettingKey> viewer_setting_keys();
// The Report.* keys (report_setting_keys.cpp).
std::vector<SettingKey> report_setting_keys();

// The Initializer.* keys (monocular_setting_keys.cpp).
std::vector<SettingKey> monocular_setting_keys();

// The Lines.* keys (line_setting_keys.cpp).
std::vector<SettingKey> line_setting_keys();

// The Dense.* keys (dense_setting_keys.cpp).
std::vector<SettingKey> dense_setting_keys();

// The Semantics.portrait* keys (portrait_setting_keys.cpp).
std::vector<SettingKey> portrait_setting_keys();

}  // namespace stillslam
