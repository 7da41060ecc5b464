#include "stillslam/semantics/class_policy.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <utility>

#include "stillslam/semantics/coco_classes.hpp"
#include "stillslam/semantics/depth_segments.hpp"
#include "stillslam/semantics/instance_masks.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr std::string_view kPolicyKey = "Semantics.policy";
constexpr std::string_view kClassKeyPrefix = "Semantics.class.";

constexpr std::array<std::pair<MotionCategory, std::string_view>, 4> kCategoryNames = {{
    {MotionCategory::dynamic, "dynamic"},
    {MotionCategory::potentially_dynamic, "potentially_dynamic"},
    {MotionCategory::static_object, "static"},
    {MotionCategory::unlisted, "unlisted"},
}};

std::string normalised(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) {
    return {};
  }
  const auto last = text.find_last_not_of(" \t\r\n");
  std::string result(text.substr(first, last - first + 1));
  std::transform(result.begin(), result.end(), result.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return result;
}

double default_mobility(MotionCategory category) {
  switch (category) {
    case MotionCategory::dynamic:
      return 1.0;
    case MotionCategory::potentially_dynamic:
      return 0.5;
    case MotionCategory::static_object:
    case MotionCategory::unlisted:
      return 0.0;
  }
  return 0.0;
}

MotionCategory category_for_mobility(double mobility) {
  if (mobility >= 1.0) {
    return MotionCategory::dynamic;
  }
  // Fig. 5 / eq. 1: m_th starts at 0.25, so m <= 0.25 is static from the first pass on.
  return mobility > 0.25 ? MotionCategory::potentially_dynamic : MotionCategory::static_object;
}

std::optional<double> parse_number(std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

using ClassTable = std::map<std::string, ClassMotion>;

void add_all(ClassTable& table, std::initializer_list<std::string_view> names, ClassMotion motion) {
  for (const std::string_view name : names) {
    table[policy_class_key(name)] = motion;
  }
}

}  // namespace

std::string_view to_string(MotionCategory category) {
  for (const auto& [candidate, name] : kCategoryNames) {
    if (candidate == category) {
      return name;
    }
  }
  return "unlisted";
}

MotionCategory parse_motion_category(std::string_view text) {
  std::string key = normalised(text);
  std::replace(key.begin(), key.end(), '-', '_');
  std::replace(key.begin(), key.end(), ' ', '_');
  if (key == "potential" || key == "potential_dynamic" || key == "uncertain") {
    return MotionCategory::potentially_dynamic;
  }
  if (key == "static_object") {
    return MotionCategory::static_object;
  }
  for (const auto& [category, name] : kCategoryNames) {
    if (name == key) {
      return category;
    }
  }
  throw Error("unknown motion category '" + std::string(text) +
              "' (use dynamic, potentially_dynamic, static or unlisted)");
}

ClassPolicy ClassPolicy::ypl() {
  ClassTable policy;
  const ClassMotion dynamic{MotionCategory::dynamic, 1.0};
  const ClassMotion potential{MotionCategory::potentially_dynamic, 0.5};
  const ClassMotion still{MotionCategory::static_object, 0.0};
  // "people, animals, mobile robots, etc.": COCO has no robot; vehicles move by themselves too.
  add_all(policy,
          {"person", "bird", "cat", "dog", "horse", "sheep", "cow", "elephant", "bear", "zebra",
           "giraffe", "bicycle", "car", "motorbike", "aeroplane", "bus", "train", "truck", "boat"},
          dynamic);
  // "keyboards, chairs, books, mice, etc.": whatever a person picks up or pushes around.
  add_all(policy, {"keyboard",       "chair",      "book",        "mouse",         "backpack",
                   "umbrella",       "handbag",    "tie",         "suitcase",      "frisbee",
                   "skis",           "snowboard",  "sports ball", "kite",          "baseball bat",
                   "baseball glove", "skateboard", "surfboard",   "tennis racket", "bottle",
                   "wine glass",     "cup",        "fork",        "knife",         "spoon",
                   "bowl",           "banana",     "apple",       "sandwich",      "orange",
                   "broccoli",       "carrot",     "hot dog",     "pizza",         "donut",
                   "cake",           "laptop",     "remote",      "cell phone",    "toaster",
                   "clock",          "vase",       "scissors",    "teddy bear",    "hair drier",
                   "toothbrush"},
          potential);
  // Not COCO: an object-sized surface cut from the depth (Semantics.model=depth_segments). It
  // may be anything, so like a chair its region's epipolar test (eq. 4) decides.
  add_all(policy, {kDepthSegmentClass}, potential);
  // Not COCO either: a layer behind a person in his box (instance_masks.hpp), a second person
  // or furniture; its region's epipolar test decides.
  add_all(policy, {kHiddenLayerClass}, potential);
  // "computer screens, cabinets, windows, etc.": COCO has screens and fixed furniture.
  add_all(policy,
          {"tvmonitor", "bench", "sofa", "pottedplant", "bed", "diningtable", "toilet", "microwave",
           "oven", "sink", "refrigerator", "traffic light", "fire hydrant", "stop sign",
           "parking meter"},
          still);
  return {"ypl", std::move(policy)};
}

ClassPolicy ClassPolicy::lightweight() {
  ClassTable policy;
  const auto with = [&](std::initializer_list<std::string_view> names, double mobility) {
    add_all(policy, names, {category_for_mobility(mobility), mobility});
  };
  // Table I's 20 classes. person (1), sports ball (0.75) and keyboard (0.25) are the paper's.
  with({"person", "bird", "cat", "dog"}, 1.0);
  with({"bicycle", "car", "motorbike", "sports ball", "backpack", "handbag", "umbrella",
        "cell phone"},
       0.75);
  with({"suitcase", "bottle", "chair", "laptop", "mouse"}, 0.5);
  with({"keyboard", "tvmonitor", "refrigerator"}, 0.25);
  return {"lightweight", std::move(policy)};
}

ClassPolicy ClassPolicy::preset(std::string_view name) {
  const std::string key = normalised(name);
  if (key == "ypl" || key == "ypl-slam" || key == "ypl_slam") {
    return ypl();
  }
  if (key == "lightweight") {
    return lightweight();
  }
  throw Error("unknown class policy preset '" + std::string(name) + "' (use ypl or lightweight)");
}

void ClassPolicy::use_preset(std::string_view name) {
  ClassPolicy chosen = preset(name);
  name_ = std::move(chosen.name_);
  preset_ = std::move(chosen.preset_);
}

ClassMotion ClassPolicy::lookup(std::string_view class_name) const {
  const std::string key = policy_class_key(class_name);
  if (const auto found = overrides_.find(key); found != overrides_.end()) {
    return found->second;
  }
  const auto found = preset_.find(key);
  return found == preset_.end() ? ClassMotion{} : found->second;
}

void ClassPolicy::set(std::string_view class_name, ClassMotion motion) {
  if (!(motion.mobility >= 0.0 && motion.mobility <= 1.0)) {
    throw Error("class policy: mobility of '" + std::string(class_name) +
                "' must be in [0, 1], got " + std::to_string(motion.mobility));
  }
  const std::string key = policy_class_key(class_name);
  if (key.empty()) {
    throw Error("class policy: empty class name");
  }
  overrides_[key] = motion;
}

std::map<std::string, ClassMotion> ClassPolicy::classes() const {
  std::map<std::string, ClassMotion> merged = preset_;
  for (const auto& [key, motion] : overrides_) {
    if (motion.category == MotionCategory::unlisted) {
      merged.erase(key);
    } else {
      merged[key] = motion;
    }
  }
  return merged;
}

std::string policy_class_key(std::string_view class_name) {
  if (auto canonical = canonical_coco_name(class_name)) {
    return *canonical;
  }
  return normalised(class_name);
}

ClassMotion parse_class_motion(std::string_view text) {
  const std::string value = normalised(text);
  const auto colon = value.find(':');
  const auto bad = [&](const std::string& why) {
    return Error("class motion '" + std::string(text) + "': " + why +
                 " (write category[:mobility], e.g. dynamic:0.8, or a mobility in [0, 1])");
  };
  ClassMotion motion;
  if (colon != std::string::npos) {
    motion.category = parse_motion_category(value.substr(0, colon));
    const auto mobility = parse_number(value.substr(colon + 1));
    if (!mobility) {
      throw bad("the mobility is not a number");
    }
    motion.mobility = *mobility;
  } else if (const auto mobility = parse_number(value)) {
    motion.mobility = *mobility;
    motion.category = category_for_mobility(*mobility);
  } else {
    motion.category = parse_motion_category(value);
    motion.mobility = default_mobility(motion.category);
  }
  if (!(motion.mobility >= 0.0 && motion.mobility <= 1.0)) {
    throw bad("the mobility must be in [0, 1]");
  }
  return motion;
}

std::string format_class_motion(const ClassMotion& motion) {
  std::array<char, 32> buffer{};
  const auto [end, error] =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), motion.mobility);
  const std::string mobility = error == std::errc() ? std::string(buffer.data(), end) : "0";
  return std::string(to_string(motion.category)) + ":" + mobility;
}

bool apply_class_policy_setting(ClassPolicy& policy, std::string_view key, std::string_view value) {
  try {
    if (key == kPolicyKey) {
      policy.use_preset(value);
      return true;
    }
    if (key.starts_with(kClassKeyPrefix)) {
      policy.set(key.substr(kClassKeyPrefix.size()), parse_class_motion(value));
      return true;
    }
  } catch (const Error& error) {
    throw Error(std::string(key) + ": " + error.what());
  }
  return false;
}

std::map<std::string, std::string> describe(const ClassPolicy& policy) {
  std::map<std::string, std::string> keys;
  keys[std::string(kPolicyKey)] = policy.name();
  for (const auto& [name, motion] : policy.overrides()) {
    std::string key_name = name;
    std::replace(key_name.begin(), key_name.end(), ' ', '_');
    keys[std::string(kClassKeyPrefix) + key_name] = format_class_motion(motion);
  }
  return keys;
}

}  // namespace stillslam
