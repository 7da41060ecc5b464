#pragma once
// The one table of settings keys. The file reader, apply_overrides() and describe() all go
// through it, so a key is parsed, validated and printed the same way wherever it comes from.
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stillslam/settings/setting_value.hpp"
#include "stillslam/settings/settings.hpp"

namespace stillslam {

struct SettingKey {
  std::string name;                  // primary name, as describe() prints it
  std::vector<std::string> aliases;  // other spellings, e.g. ORB-SLAM3's Camera1.fx
  std::string help;                  // one line: meaning, unit, constraint
  bool required = false;             // a settings file without it is an error
  // Parses and validates one value into `settings`; throws SettingValueProblem.
  std::function<void(Settings&, const SettingValue&)> apply;
  // The current value as text that apply() reads back to the same value.
  std::function<std::string(const Settings&)> current;

  [[nodiscard]] bool answers_to(std::string_view key) const;
};

// Every key stillslam reads, in the order a file is applied (Stereo.b after Camera.fx, since
// it is stored as bf = b * fx).
const std::vector<SettingKey>& settings_keys();
const SettingKey* find_setting_key(std::string_view name);

// Keys of ORB-SLAM2/3 files that stillslam knows and deliberately does not use.
enum class ForeignKeyKind {
  ignored,      // irrelevant to stillslam (viewer, IMU, atlas files, stereo rectification)
  unsupported,  // would change ORB-SLAM's behaviour in a way stillslam does not reproduce: warn
};
std::optional<ForeignKeyKind> classify_foreign_key(std::string_view name);

// The registered key closest to `name` (edit distance, case-insensitive), for "did you mean".
std::optional<std::string> closest_setting_key(std::string_view name);

}  // namespace stillslam
