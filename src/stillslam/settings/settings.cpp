#include "stillslam/settings/settings.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <iterator>
#include <optional>
#include <utility>

#include <fmt/format.h>
#include <opencv2/core/persistence.hpp>

#include "stillslam/settings/setting_value.hpp"
#include "stillslam/settings/settings_registry.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/opencv_yaml.hpp"

namespace stillslam {
namespace {

struct FileEntry {
  std::string key;
  SettingValue value;
};

// ORB-SLAM's files are OpenCV FileStorage YAML, which OpenCV refuses without its header line;
// say so plainly instead of passing on OpenCV's "Input file is invalid". The lines OpenCV's
// parser would hang on are refused too.
void require_filestorage_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  check_yaml_for_opencv(file, text);
  if (!text.starts_with("%YAML")) {
    throw Error(file,
                "not an OpenCV FileStorage YAML file: the first line must be %YAML:1.0, "
                "as in ORB-SLAM's settings files");
  }
}

std::vector<FileEntry> read_entries(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) {
    throw Error(file, "settings file does not exist");
  }
  if (std::filesystem::is_directory(file)) {
    throw Error(file, "is a folder, not a settings file");
  }
  require_filestorage_text(file);
  cv::FileStorage storage;
  try {
    storage.open(file.string(), cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
  } catch (const std::exception& e) {
    // Not only cv::Exception: OpenCV's YAML parser lets std::length_error out on some malformed
    // input (found by fuzz/settings_fuzzer).
    throw Error(file, "cannot be parsed as OpenCV FileStorage YAML: " + std::string(e.what()));
  }
  if (!storage.isOpened()) {
    throw Error(file, "cannot be opened as OpenCV FileStorage YAML");
  }
  const cv::FileNode root = storage.root();
  if (!root.isMap() || root.empty()) {
    throw Error(file, "contains no settings (expected 'Key: value' lines)");
  }
  std::vector<FileEntry> entries;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const cv::FileNode node = *it;
    entries.push_back({node.name(), setting_value_from_node(node)});
  }
  return entries;
}

// The value the file gives for a registered key under any of its names. A key repeated with
// the same value is accepted (ORB-SLAM2's TUM1-3.yaml repeat Camera.width/height); differing
// values, also between Camera.fx and Camera1.fx, are ambiguous.
std::optional<SettingValue> value_for(const SettingKey& key, const std::vector<FileEntry>& entries,
                                      const std::filesystem::path& file) {
  const FileEntry* found = nullptr;
  for (const auto& entry : entries) {
    if (!key.answers_to(entry.key)) {
      continue;
    }
    if (found != nullptr && !found->value.same_as(entry.value)) {
      throw Error(file, fmt::format("key '{}' is {} but '{}' is {}: the file must give one value",
                                    found->key, found->value.description(), entry.key,
                                    entry.value.description()));
    }
    found = &entry;
  }
  if (found == nullptr) {
    return std::nullopt;
  }
  return found->value;
}

void apply_one(Settings& settings, const SettingKey& key, std::string_view spelled,
               const SettingValue& value, const std::string& where) {
  try {
    key.apply(settings, value);
  } catch (const SettingValueProblem& problem) {
    throw Error(fmt::format("{}: key '{}' {}", where, spelled, problem.what()));
  }
  settings.keys_given.insert(key.name);
}

std::string unknown_key_message(const std::string& key) {
  std::string message = fmt::format("unknown key '{}'", key);
  if (const auto suggestion = closest_setting_key(key)) {
    message += fmt::format(" (did you mean '{}'?)", *suggestion);
  }
  return message;
}

// Checks that involve more than one key; run after a file and after overrides.
void validate_together(const Settings& s, const std::string& where) {
  const auto& camera = s.camera.camera;
  if (!(camera.cx() >= 0.0 && camera.cx() < camera.width())) {
    throw Error(
        fmt::format("{}: key 'Camera.cx' = {} puts the principal point outside the "
                    "image (Camera.width = {})",
                    where, camera.cx(), camera.width()));
  }
  if (!(camera.cy() >= 0.0 && camera.cy() < camera.height())) {
    throw Error(
        fmt::format("{}: key 'Camera.cy' = {} puts the principal point outside the "
                    "image (Camera.height = {})",
                    where, camera.cy(), camera.height()));
  }
  if (s.orb.min_th_fast > s.orb.ini_th_fast) {
    throw Error(
        fmt::format("{}: key 'ORBextractor.minThFAST' = {} is above "
                    "'ORBextractor.iniThFAST' = {}",
                    where, s.orb.min_th_fast, s.orb.ini_th_fast));
  }
  if (s.depth.depth_camera.enabled() && !(s.depth.depth_camera.fy > 0.0)) {
    throw Error(
        fmt::format("{}: key 'DepthCamera.fy' must be > 0 when 'DepthCamera.fx' = {} "
                    "asks for depth-to-colour registration",
                    where, s.depth.depth_camera.fx));
  }
  if (s.stereo.matcher.max_depth > 0.0 &&
      s.stereo.matcher.max_depth <= s.stereo.matcher.min_depth) {
    throw Error(fmt::format("{}: key 'Stereo.maxDepth' = {} must be above 'Stereo.minDepth' = {}",
                            where, s.stereo.matcher.max_depth, s.stereo.matcher.min_depth));
  }
  if (s.rgbd_odometry.max_depth <= s.rgbd_odometry.min_depth) {
    throw Error(
        fmt::format("{}: key 'RgbdOdometry.maxDepth' = {} must be above "
                    "'RgbdOdometry.minDepth' = {}",
                    where, s.rgbd_odometry.max_depth, s.rgbd_odometry.min_depth));
  }
}

}  // namespace

SettingsLoadResult load_settings(const std::filesystem::path& file) {
  const std::vector<FileEntry> entries = read_entries(file);
  const std::string where = file.string();
  SettingsLoadResult result;
  Settings& settings = result.settings;
  settings.source_file = file;

  // Registry order, not file order: Stereo.b needs Camera.fx, whatever the file's order.
  for (const auto& key : settings_keys()) {
    if (const auto value = value_for(key, entries, file)) {
      const auto spelled = std::find_if(entries.begin(), entries.end(),
                                        [&](const auto& e) { return key.answers_to(e.key); });
      apply_one(settings, key, spelled->key, *value, where);
    } else if (key.required) {
      std::string names = "'" + key.name + "'";
      for (const auto& alias : key.aliases) {
        names += " or '" + alias + "'";
      }
      throw Error(file, "required key " + names + " is missing");
    }
  }

  // ORB-SLAM2 gives Camera.bf, ORB-SLAM3 Stereo.b; a file with both must agree.
  const auto file_bf = value_for(*find_setting_key("Camera.bf"), entries, file);
  const auto file_baseline = value_for(*find_setting_key("Stereo.b"), entries, file);
  if (file_bf && file_baseline) {
    const double bf = file_bf->as_real();
    if (std::abs(settings.camera.bf - bf) > 1e-6 * std::abs(bf)) {
      throw Error(file, fmt::format("key 'Stereo.b' {} m gives bf = {} but Camera.bf is {}; give "
                                    "only one of them",
                                    file_baseline->as_real(), settings.camera.bf, bf));
    }
  }

  std::set<std::string> reported;
  for (const auto& entry : entries) {
    if (find_setting_key(entry.key) != nullptr || !reported.insert(entry.key).second) {
      continue;
    }
    const auto kind = classify_foreign_key(entry.key);
    if (!kind) {
      result.warnings.push_back(
          fmt::format("{}: {}; it is ignored", where, unknown_key_message(entry.key)));
    } else if (*kind == ForeignKeyKind::unsupported) {
      result.warnings.push_back(fmt::format(
          "{}: key '{}' (ORB-SLAM3 image resizing) is not supported; the images and the camera "
          "are used at their original size",
          where, entry.key));
    }
  }

  if (settings.camera.model == CameraModel::rectified &&
      !settings.camera.camera.distortion().is_zero()) {
    // ORB-SLAM3 treats Rectified images as ideal pinhole images and never reads the k's.
    const auto& c = settings.camera.camera;
    settings.camera.camera = PinholeCamera(c.fx(), c.fy(), c.cx(), c.cy(), c.width(), c.height());
    result.warnings.push_back(fmt::format(
        "{}: Camera.type is \"Rectified\", so the distortion coefficients are ignored (as "
        "ORB-SLAM3 does)",
        where));
  }
  validate_together(settings, where);
  return result;
}

void apply_overrides(Settings& settings, const std::vector<std::string>& key_values) {
  if (key_values.empty()) {
    return;
  }
  for (const auto& key_value : key_values) {
    const auto equals = key_value.find('=');
    const std::string where = fmt::format("override '{}'", key_value);
    if (equals == std::string::npos || equals == 0) {
      throw Error(where + ": expected Key=Value, e.g. ORBextractor.nFeatures=1500");
    }
    const std::string key = key_value.substr(0, equals);
    const SettingValue value = setting_value_from_text(key_value.substr(equals + 1));
    if (const SettingKey* entry = find_setting_key(key)) {
      apply_one(settings, *entry, key, value, where);
    } else if (classify_foreign_key(key).has_value()) {
      // An ORB-SLAM key stillslam ignores in files is ignored here too.
    } else {
      throw Error(where + ": " + unknown_key_message(key));
    }
  }
  validate_together(settings, "command-line overrides");
}

std::map<std::string, std::string> describe(const Settings& settings) {
  std::map<std::string, std::string> values;
  for (const auto& key : settings_keys()) {
    values[key.name] = key.current(settings);
  }
  return values;
}

std::map<std::string, std::string> describe_keys() {
  std::map<std::string, std::string> help;
  for (const auto& key : settings_keys()) {
    std::string line = key.help;
    if (!key.aliases.empty()) {
      line += " (ORB-SLAM3: " + key.aliases.front() + ")";
    }
    if (key.required) {
      line += " [required]";
    }
    help[key.name] = line;
  }
  return help;
}

void require_keys(const Settings& settings, std::initializer_list<std::string_view> keys) {
  for (std::string_view name : keys) {
    const SettingKey* key = find_setting_key(name);
    if (key == nullptr) {
      throw Error(fmt::format("require_keys: '{}' is not a settings key", name));
    }
    if (!settings.keys_given.contains(key->name)) {
      const std::string where =
          settings.source_file.empty() ? std::string("settings") : settings.source_file.string();
      throw Error(fmt::format("{}: key '{}' is required here but missing", where, key->name));
    }
  }
}

}  // namespace stillslam
