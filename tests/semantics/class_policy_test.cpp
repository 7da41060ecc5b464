#include <gtest/gtest.h>

#include "stillslam/semantics/class_policy.hpp"
#include "stillslam/semantics/coco_classes.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

TEST(ClassPolicy, YplPresetFollowsTable1) {
  const ClassPolicy policy = ClassPolicy::ypl();
  EXPECT_EQ(policy.name(), "ypl");
  // Dynamic: people, animals. Potentially dynamic: keyboards, chairs, books, mice.
  // Static: computer screens.
  for (const char* name : {"person", "dog", "cat", "horse", "bird"}) {
    EXPECT_EQ(policy.lookup(name).category, MotionCategory::dynamic) << name;
  }
  for (const char* name : {"keyboard", "chair", "book", "mouse"}) {
    EXPECT_EQ(policy.lookup(name).category, MotionCategory::potentially_dynamic) << name;
  }
  EXPECT_EQ(policy.lookup("tvmonitor").category, MotionCategory::static_object);
  EXPECT_DOUBLE_EQ(policy.lookup("person").mobility, 1.0);
  EXPECT_DOUBLE_EQ(policy.lookup("tvmonitor").mobility, 0.0);
  // Every COCO class has a place in the YPL preset.
  for (const std::string_view name : coco_class_names()) {
    EXPECT_NE(policy.lookup(name).category, MotionCategory::unlisted) << name;
  }
}

TEST(ClassPolicy, LightweightPresetHasTableIsTwentyClassesWithFig5Mobilities) {
  const ClassPolicy policy = ClassPolicy::lightweight();
  ASSERT_EQ(policy.classes().size(), 20u);
  for (const char* name :
       {"person",   "bicycle",  "car",     "motorcycle", "bird",        "cat",         "dog",
        "backpack", "umbrella", "handbag", "suitcase",   "sports ball", "bottle",      "chair",
        "tv",       "laptop",   "mouse",   "keyboard",   "cell phone",  "refrigerator"}) {
    const ClassMotion motion = policy.lookup(name);
    EXPECT_NE(motion.category, MotionCategory::unlisted) << name;
    // Fig. 5's quartiles only.
    EXPECT_TRUE(motion.mobility == 1.0 || motion.mobility == 0.75 || motion.mobility == 0.5 ||
                motion.mobility == 0.25)
        << name << " " << motion.mobility;
  }
  // The values the text states.
  EXPECT_EQ(policy.lookup("person"), (ClassMotion{MotionCategory::dynamic, 1.0}));
  EXPECT_EQ(policy.lookup("sports ball"), (ClassMotion{MotionCategory::potentially_dynamic, 0.75}));
  EXPECT_EQ(policy.lookup("keyboard"), (ClassMotion{MotionCategory::static_object, 0.25}));
  // Not among the 20.
  EXPECT_EQ(policy.lookup("book").category, MotionCategory::unlisted);
  EXPECT_EQ(policy.lookup("horse").category, MotionCategory::unlisted);
}

TEST(ClassPolicy, LookupAcceptsEverySpellingOfAClass) {
  const ClassPolicy policy = ClassPolicy::lightweight();
  EXPECT_EQ(policy.lookup("TV"), policy.lookup("tvmonitor"));
  EXPECT_EQ(policy.lookup("sports_ball"), policy.lookup("sports ball"));
  EXPECT_EQ(policy.lookup("Motorcycle"), policy.lookup("motorbike"));
  EXPECT_EQ(canonical_coco_name("Dining Table"), "diningtable");
  EXPECT_EQ(coco_class_id("person"), 0);
  EXPECT_EQ(coco_class_id("tv"), 62);
  EXPECT_FALSE(coco_class_id("robot").has_value());
}

TEST(ClassPolicy, SettingsKeysSelectPresetsAndOverrideClasses) {
  ClassPolicy policy = ClassPolicy::ypl();
  EXPECT_TRUE(apply_class_policy_setting(policy, "Semantics.policy", "lightweight"));
  EXPECT_EQ(policy.name(), "lightweight");
  EXPECT_TRUE(apply_class_policy_setting(policy, "Semantics.class.chair", "dynamic:0.8"));
  EXPECT_EQ(policy.lookup("chair"), (ClassMotion{MotionCategory::dynamic, 0.8}));
  EXPECT_TRUE(apply_class_policy_setting(policy, "Semantics.class.book", "0.5"));
  EXPECT_EQ(policy.lookup("book"), (ClassMotion{MotionCategory::potentially_dynamic, 0.5}));
  EXPECT_TRUE(apply_class_policy_setting(policy, "Semantics.class.tv", "static"));
  EXPECT_EQ(policy.lookup("tvmonitor"), (ClassMotion{MotionCategory::static_object, 0.0}));
  EXPECT_TRUE(apply_class_policy_setting(policy, "Semantics.class.dog", "unlisted"));
  EXPECT_EQ(policy.lookup("dog").category, MotionCategory::unlisted);
  // Classes of custom models are kept by name.
  EXPECT_TRUE(apply_class_policy_setting(policy, "Semantics.class.forklift", "dynamic"));
  EXPECT_EQ(policy.lookup("Forklift"), (ClassMotion{MotionCategory::dynamic, 1.0}));
  EXPECT_FALSE(apply_class_policy_setting(policy, "ORBextractor.nFeatures", "1000"));
}

TEST(ClassPolicy, BadValuesNameTheKey) {
  ClassPolicy policy = ClassPolicy::ypl();
  const auto message_of = [&](const char* key, const char* value) -> std::string {
    try {
      apply_class_policy_setting(policy, key, value);
    } catch (const Error& error) {
      return error.what();
    }
    return "no error";
  };
  EXPECT_NE(message_of("Semantics.class.chair", "1.5").find("Semantics.class.chair"),
            std::string::npos);
  EXPECT_NE(message_of("Semantics.class.chair", "sometimes").find("sometimes"), std::string::npos);
  EXPECT_NE(message_of("Semantics.class.chair", "dynamic:x").find("Semantics.class.chair"),
            std::string::npos);
  EXPECT_NE(message_of("Semantics.policy", "dynaslam").find("ypl or lightweight"),
            std::string::npos);
  EXPECT_THROW(policy.set("chair", {MotionCategory::dynamic, -0.1}), Error);
}

TEST(ClassPolicy, DescribeRoundTripsThroughTheSettingsKeys) {
  ClassPolicy original = ClassPolicy::lightweight();
  apply_class_policy_setting(original, "Semantics.class.chair", "dynamic:0.8");
  ClassPolicy rebuilt = ClassPolicy::ypl();
  for (const auto& [key, value] : describe(original)) {
    ASSERT_TRUE(apply_class_policy_setting(rebuilt, key, value)) << key;
  }
  EXPECT_EQ(rebuilt.name(), "lightweight");
  EXPECT_EQ(rebuilt.classes(), original.classes());
  const auto keys = describe(original);
  EXPECT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys.at("Semantics.class.chair"), "dynamic:0.8");
}

TEST(ClassPolicy, OverridesSurviveAChangeOfPreset) {
  ClassPolicy policy = ClassPolicy::ypl();
  apply_class_policy_setting(policy, "Semantics.class.sports_ball", "static:0.1");
  apply_class_policy_setting(policy, "Semantics.class.person", "unlisted");
  apply_class_policy_setting(policy, "Semantics.policy", "lightweight");
  EXPECT_EQ(policy.lookup("sports ball"), (ClassMotion{MotionCategory::static_object, 0.1}));
  EXPECT_EQ(policy.lookup("person").category, MotionCategory::unlisted);
  EXPECT_EQ(policy.lookup("dog"), (ClassMotion{MotionCategory::dynamic, 1.0}));
  EXPECT_EQ(policy.classes().size(), 19u);
}

TEST(ClassPolicy, CategoryNamesParse) {
  EXPECT_EQ(parse_motion_category("Potentially-Dynamic"), MotionCategory::potentially_dynamic);
  EXPECT_EQ(parse_motion_category("potential"), MotionCategory::potentially_dynamic);
  EXPECT_EQ(parse_motion_category("static"), MotionCategory::static_object);
  EXPECT_THROW(parse_motion_category("moving"), Error);
  EXPECT_EQ(to_string(MotionCategory::static_object), "static");
}

}  // namespace
}  // namespace stillslam
