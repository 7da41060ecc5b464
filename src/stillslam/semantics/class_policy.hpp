#pragma once
// What a detected class means for SLAM: its motion category (YPL-SLAM, Table 1) and its
// mobility value m in [0, 1] (the lightweight substation vSLAM, Fig. 5, judged against the
// adaptive threshold m_th of its eq. 1). Presets reproduce both papers; users edit single
// classes through settings text, so the settings registry can hook it up key by key:
//
//   Semantics.policy: ypl | lightweight
//   Semantics.class.<name>: <category>[:<mobility>] | <mobility> | unlisted
//     e.g. Semantics.class.chair: dynamic:0.8    Semantics.class.sports_ball: 0.5
//
// <name> is any spelling canonical_coco_name() accepts (underscores for spaces); names that are
// no COCO class are kept verbatim for custom models.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace stillslam {

enum class MotionCategory {
  dynamic,              // moves by itself: people, animals, vehicles (Table 1 "dynamic region")
  potentially_dynamic,  // moved by someone: chairs, keyboards, books, mice ("potential dynamic")
  static_object,        // stays put: screens, cabinets, windows ("static region")
  unlisted,             // the policy says nothing: treat as background
};

std::string_view to_string(MotionCategory category);
// Accepts to_string()'s names and "potential"/"potentially-dynamic"/"static"; throws
// stillslam::Error naming the text otherwise.
MotionCategory parse_motion_category(std::string_view text);

struct ClassMotion {
  MotionCategory category = MotionCategory::unlisted;
  double mobility = 0.0;  // 1 = almost surely moving … 0 = never moves

  friend bool operator==(const ClassMotion&, const ClassMotion&) = default;
};

// A preset plus the user's per-class overrides. Overrides survive a change of preset, so the
// settings keys may be applied in any order.
class ClassPolicy {
 public:
  // YPL-SLAM Table 1 over COCO: people, animals and self-propelled vehicles dynamic (m = 1);
  // hand-movable objects potentially dynamic (m = 0.5); screens, furniture and fixtures
  // static (m = 0). The paper gives categories only; the mobility values are ours.
  static ClassPolicy ypl();
  // The lightweight paper's 20 COCO classes (Table I) with Fig. 5's quartile mobilities
  // 1 / 0.75 / 0.5 / 0.25. The text fixes person = 1, sports ball = 0.75, keyboard = 0.25;
  // the other classes' values are our reading of Fig. 5. Category: m = 1 dynamic, 0.75 and 0.5
  // potentially dynamic, 0.25 static ("a static object with low confidence").
  static ClassPolicy lightweight();
  // "ypl" or "lightweight"; throws stillslam::Error listing the presets otherwise.
  static ClassPolicy preset(std::string_view name);

  // The preset's name.
  [[nodiscard]] const std::string& name() const { return name_; }
  // Replaces the preset, keeping the overrides.
  void use_preset(std::string_view name);
  // The class's motion; {unlisted, 0} when the policy does not list it.
  [[nodiscard]] ClassMotion lookup(std::string_view class_name) const;
  // Overrides a class; {unlisted, 0} removes it. Throws stillslam::Error when mobility is
  // outside [0, 1] or the name is empty.
  void set(std::string_view class_name, ClassMotion motion);
  void remove(std::string_view class_name) { set(class_name, {}); }
  // Every listed class (preset with overrides applied), by canonical name.
  [[nodiscard]] std::map<std::string, ClassMotion> classes() const;
  [[nodiscard]] const std::map<std::string, ClassMotion>& overrides() const { return overrides_; }

 private:
  ClassPolicy(std::string name, std::map<std::string, ClassMotion> preset)
      : name_(std::move(name)), preset_(std::move(preset)) {}
  std::string name_;
  std::map<std::string, ClassMotion> preset_;     // keyed by policy_class_key()
  std::map<std::string, ClassMotion> overrides_;  // unlisted entries hide preset classes
};

// The key under which a policy stores a class: the coco.names spelling, else the trimmed
// lower-case text.
std::string policy_class_key(std::string_view class_name);

// Parses an override value "dynamic:0.8", "potentially_dynamic", "0.5" or "unlisted". A bare
// category takes that category's usual mobility (1, 0.5, 0, 0); a bare number takes the
// category that number implies (>= 1 dynamic, > 0.25 potentially dynamic, else static).
// Throws stillslam::Error naming the text.
ClassMotion parse_class_motion(std::string_view text);
std::string format_class_motion(const ClassMotion& motion);

// Applies one settings key to the policy: "Semantics.policy" selects the preset,
// "Semantics.class.<name>" overrides one class ("unlisted" removes it). Returns false for keys
// that are not the policy's; throws stillslam::Error naming the key for bad values.
bool apply_class_policy_setting(ClassPolicy& policy, std::string_view key, std::string_view value);

// The policy as settings keys and values (for describe() and stats.json): "Semantics.policy"
// and one "Semantics.class.<name>" per override; applying them rebuilds the same policy.
std::map<std::string, std::string> describe(const ClassPolicy& policy);

}  // namespace stillslam
