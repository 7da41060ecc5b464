// The Semantics.portrait* keys: the portrait segmenter's use on frames without depth, its model,
// input size, threshold and crop margin, read like every other group; bad values name the key.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "settings_test_support.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

TEST(PortraitSettingKeys, DefaultToAutoWithTheModelsOwnInput) {
  const Settings settings = load_settings(test::settings_fixture("orbslam2_tum1.yaml")).settings;
  EXPECT_EQ(settings.portrait.use, PortraitMaskUse::when_present);
  EXPECT_EQ(settings.portrait.segmenter.model, "sinet_portrait");
  EXPECT_EQ(settings.portrait.segmenter.input_size, cv::Size());
  EXPECT_DOUBLE_EQ(settings.portrait.segmenter.person_probability, 0.5);
  EXPECT_EQ(describe(settings).at("Semantics.portraitMasks"), "auto");
}

TEST(PortraitSettingKeys, OverridesSetTheFields) {
  Settings settings = load_settings(test::settings_fixture("orbslam2_tum1.yaml")).settings;
  apply_overrides(settings, {"Semantics.portraitMasks=1", "Semantics.portraitInputSize=320",
                             "Semantics.portraitThreshold=0.6", "Semantics.portraitMargin=0.3"});
  EXPECT_EQ(settings.portrait.use, PortraitMaskUse::required);
  EXPECT_EQ(settings.portrait.segmenter.input_size, cv::Size(320, 320));
  EXPECT_DOUBLE_EQ(settings.portrait.segmenter.person_probability, 0.6);
  EXPECT_DOUBLE_EQ(settings.portrait.segmenter.margin, 0.3);
  apply_overrides(settings, {"Semantics.portraitMasks=0"});
  EXPECT_EQ(settings.portrait.use, PortraitMaskUse::off);
}

// A settings file gives 0 and 1 as YAML integers.
TEST(PortraitSettingKeys, ReadFromAFileAsIntegers) {
  test::TempDir dir;
  const std::filesystem::path file = dir / "settings.yaml";
  std::ifstream fixture(test::settings_fixture("orbslam2_tum1.yaml"));
  std::ofstream out(file);
  out << fixture.rdbuf() << "Semantics.portraitMasks: 0\n";
  out.close();
  EXPECT_EQ(load_settings(file).settings.portrait.use, PortraitMaskUse::off);
}

TEST(PortraitSettingKeys, BadValuesNameTheKey) {
  Settings settings = load_settings(test::settings_fixture("orbslam2_tum1.yaml")).settings;
  for (const char* bad : {"Semantics.portraitMasks=maybe", "Semantics.portraitMasks=2",
                          "Semantics.portraitInputSize=-1", "Semantics.portraitThreshold=1",
                          "Semantics.portraitMargin=-0.1"}) {
    try {
      apply_overrides(settings, {bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const Error& error) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
      EXPECT_NE(std::string(error.what()).find(key), std::string::npos) << error.what();
    }
  }
}

}  // namespace
}  // namespace stillslam
