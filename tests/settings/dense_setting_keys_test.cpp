// The Dense.* keys: read through the settings registry like every other group, defaults kept
// for keys not given, bad values refused naming the key.
#include <gtest/gtest.h>

#include "settings_test_support.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

TEST(DenseSettingKeys, OverridesSetTheFieldsAndDescribeRoundTrips) {
  Settings settings = load_settings(test::settings_fixture("orbslam2_tum1.yaml")).settings;
  apply_overrides(settings, {"Dense.enabled=1", "Dense.voxelSize=0.01", "Dense.maskDilation=7",
                             "Dense.octomapResolution=0.1"});
  EXPECT_TRUE(settings.dense.enabled);
  EXPECT_DOUBLE_EQ(settings.dense.voxel_size, 0.01);
  EXPECT_EQ(settings.dense.mask_dilation_px, 7);
  EXPECT_DOUBLE_EQ(settings.dense.octomap_resolution, 0.1);
  EXPECT_DOUBLE_EQ(settings.dense.max_depth, DenseSettings{}.max_depth);
  const auto described = describe(settings);
  ASSERT_TRUE(described.contains("Dense.truncation"));
  EXPECT_EQ(described.at("Dense.maskDilation"), "7");
}

TEST(DenseSettingKeys, BadValuesNameTheKey) {
  Settings settings = load_settings(test::settings_fixture("orbslam2_tum1.yaml")).settings;
  for (const char* bad : {"Dense.voxelSize=0", "Dense.maxDepth=-1", "Dense.octomapPixelStep=0",
                          "Dense.maskDilation=-2", "Dense.enabled=maybe"}) {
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
