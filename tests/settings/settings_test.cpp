// ORB-SLAM2/3 settings files parse to the right numbers, overrides and describe() agree.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "settings_test_support.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/util/error.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

using test::settings_fixture;
using ::testing::HasSubstr;

void expect_orb_defaults(const OrbExtractorSettings& orb, int n_features) {
  EXPECT_EQ(orb.n_features, n_features);
  EXPECT_DOUBLE_EQ(orb.scale_factor, 1.2);
  EXPECT_EQ(orb.n_levels, 8);
  EXPECT_EQ(orb.ini_th_fast, 20);
  EXPECT_EQ(orb.min_th_fast, 7);
}

TEST(OrbSlamSettingsFiles, Orbslam2Tum1) {
  const auto loaded = load_settings(settings_fixture("orbslam2_tum1.yaml"));
  EXPECT_THAT(loaded.warnings, ::testing::IsEmpty());
  const Settings& s = loaded.settings;
  const PinholeCamera& c = s.camera.camera;
  EXPECT_EQ(s.camera.model, CameraModel::pinhole);
  EXPECT_DOUBLE_EQ(c.fx(), 517.306408);
  EXPECT_DOUBLE_EQ(c.fy(), 516.469215);
  EXPECT_DOUBLE_EQ(c.cx(), 318.643040);
  EXPECT_DOUBLE_EQ(c.cy(), 255.313989);
  EXPECT_DOUBLE_EQ(c.distortion().k1, 0.262383);
  EXPECT_DOUBLE_EQ(c.distortion().k2, -0.953104);
  EXPECT_DOUBLE_EQ(c.distortion().p1, -0.005358);
  EXPECT_DOUBLE_EQ(c.distortion().p2, 0.002628);
  EXPECT_DOUBLE_EQ(c.distortion().k3, 1.163314);
  EXPECT_EQ(c.width(), 640);
  EXPECT_EQ(c.height(), 480);
  EXPECT_DOUBLE_EQ(s.camera.fps, 30.0);
  EXPECT_DOUBLE_EQ(s.camera.bf, 40.0);
  EXPECT_TRUE(s.camera.colour_order_rgb);
  EXPECT_DOUBLE_EQ(s.depth.th_depth, 40.0);
  EXPECT_DOUBLE_EQ(s.depth.depth_map_factor, 5000.0);
  expect_orb_defaults(s.orb, 1000);
  EXPECT_EQ(s.source_file, settings_fixture("orbslam2_tum1.yaml"));
}

TEST(OrbSlamSettingsFiles, Orbslam2Tum2HasItsOwnDepthFactor) {
  const auto loaded = load_settings(settings_fixture("orbslam2_tum2.yaml"));
  EXPECT_THAT(loaded.warnings, ::testing::IsEmpty());
  const PinholeCamera& c = loaded.settings.camera.camera;
  EXPECT_DOUBLE_EQ(c.fx(), 520.908620);
  EXPECT_DOUBLE_EQ(c.fy(), 521.007327);
  EXPECT_DOUBLE_EQ(c.cx(), 325.141442);
  EXPECT_DOUBLE_EQ(c.cy(), 249.701764);
  EXPECT_DOUBLE_EQ(c.distortion().k1, 0.231222);
  EXPECT_DOUBLE_EQ(c.distortion().k3, 0.917205);
  EXPECT_DOUBLE_EQ(loaded.settings.depth.depth_map_factor, 5208.0);
}

TEST(OrbSlamSettingsFiles, Orbslam2Tum3WithoutK3IsUndistorted) {
  const auto loaded = load_settings(settings_fixture("orbslam2_tum3.yaml"));
  EXPECT_THAT(loaded.warnings, ::testing::IsEmpty());
  const PinholeCamera& c = loaded.settings.camera.camera;
  EXPECT_DOUBLE_EQ(c.fx(), 535.4);
  EXPECT_DOUBLE_EQ(c.fy(), 539.2);
  EXPECT_DOUBLE_EQ(c.cx(), 320.1);
  EXPECT_DOUBLE_EQ(c.cy(), 247.6);
  EXPECT_TRUE(c.distortion().is_zero());
  EXPECT_FALSE(loaded.settings.keys_given.contains("Camera.k3"));
  EXPECT_TRUE(loaded.settings.keys_given.contains("Camera.k1"));
}

TEST(OrbSlamSettingsFiles, Orbslam3Tum1UsesCamera1KeysAndMetricBaseline) {
  const auto loaded = load_settings(settings_fixture("orbslam3_tum1.yaml"));
  EXPECT_THAT(loaded.warnings, ::testing::IsEmpty());
  const Settings& s = loaded.settings;
  const PinholeCamera& c = s.camera.camera;
  EXPECT_DOUBLE_EQ(c.fx(), 517.306408);
  EXPECT_DOUBLE_EQ(c.fy(), 516.469215);
  EXPECT_DOUBLE_EQ(c.cx(), 318.643040);
  EXPECT_DOUBLE_EQ(c.cy(), 255.313989);
  EXPECT_DOUBLE_EQ(c.distortion().k1, 0.262383);
  EXPECT_DOUBLE_EQ(c.distortion().k3, 1.163314);
  EXPECT_EQ(c.width(), 640);
  EXPECT_EQ(c.height(), 480);
  EXPECT_DOUBLE_EQ(s.camera.fps, 30.0);
  EXPECT_DOUBLE_EQ(s.camera.bf, 0.07732 * 517.306408);  // ORB-SLAM3: bf = Stereo.b * fx
  EXPECT_DOUBLE_EQ(s.depth.th_depth, 40.0);
  EXPECT_DOUBLE_EQ(s.depth.depth_map_factor, 5000.0);
  expect_orb_defaults(s.orb, 1000);
  // Whatever the spelling, the key counts under its primary name.
  EXPECT_TRUE(s.keys_given.contains("DepthMapFactor"));
  EXPECT_TRUE(s.keys_given.contains("Camera.fx"));
}

TEST(OrbSlamSettingsFiles, Orbslam3EurocReadsFirstCameraAndIgnoresImu) {
  const auto loaded = load_settings(settings_fixture("orbslam3_euroc.yaml"));
  EXPECT_THAT(loaded.warnings, ::testing::IsEmpty());
  const Settings& s = loaded.settings;
  const PinholeCamera& c = s.camera.camera;
  EXPECT_DOUBLE_EQ(c.fx(), 458.654);
  EXPECT_DOUBLE_EQ(c.fy(), 457.296);
  EXPECT_DOUBLE_EQ(c.cx(), 367.215);
  EXPECT_DOUBLE_EQ(c.cy(), 248.375);
  EXPECT_DOUBLE_EQ(c.distortion().k1, -0.28340811);
  EXPECT_DOUBLE_EQ(c.distortion().k2, 0.07395907);
  EXPECT_DOUBLE_EQ(c.distortion().p1, 0.00019359);
  EXPECT_DOUBLE_EQ(c.distortion().p2, 1.76187114e-05);
  EXPECT_DOUBLE_EQ(c.distortion().k3, 0.0);
  EXPECT_EQ(c.width(), 752);
  EXPECT_EQ(c.height(), 480);
  EXPECT_DOUBLE_EQ(s.camera.fps, 20.0);
  EXPECT_DOUBLE_EQ(s.depth.th_depth, 60.0);
  expect_orb_defaults(s.orb, 1200);
  EXPECT_FALSE(s.keys_given.contains("DepthMapFactor"));  // a stereo file has none
  EXPECT_THROW(require_keys(s, {"RGBD.DepthMapFactor"}), Error);
}

TEST(OrbSlamSettingsFiles, CameraFromSettingsIsThePinholeCamera) {
  const PinholeCamera camera =
      load_settings(settings_fixture("orbslam2_tum3.yaml")).settings.camera.camera;
  const cv::Mat k = camera.intrinsic_matrix();
  EXPECT_DOUBLE_EQ(k.at<double>(0, 0), 535.4);
  EXPECT_DOUBLE_EQ(k.at<double>(1, 1), 539.2);
  EXPECT_DOUBLE_EQ(k.at<double>(0, 2), 320.1);
  EXPECT_DOUBLE_EQ(k.at<double>(1, 2), 247.6);
  // A point on the optical axis lands on the principal point; one at x = z lands fx to the right.
  const Eigen::Vector2d centre = camera.project({0.0, 0.0, 2.0});
  EXPECT_DOUBLE_EQ(centre.x(), 320.1);
  EXPECT_DOUBLE_EQ(centre.y(), 247.6);
  EXPECT_DOUBLE_EQ(camera.project({2.0, 0.0, 2.0}).x(), 320.1 + 535.4);
  EXPECT_TRUE(camera.is_inside(centre));
}

// Every settings file shipped with the shared data must read without a single warning.
TEST(SharedSettingsFiles, ReadWithoutWarnings) {
  STILLSLAM_REQUIRE_SHARED(data, "data");
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(data)) {
    if (entry.path().filename() != "orbslam_settings.yaml") {
      continue;
    }
    ++files;
    const auto loaded = load_settings(entry.path());
    EXPECT_THAT(loaded.warnings, ::testing::IsEmpty()) << entry.path();
    EXPECT_EQ(loaded.settings.camera.camera.width(), 640) << entry.path();
    EXPECT_EQ(loaded.settings.camera.camera.height(), 480) << entry.path();
  }
  EXPECT_GE(files, 5);  // bonn, 7scenes and the three TUM folders
}

TEST(SharedSettingsFiles, DepthFactorsAndDistortionOfEachDataset) {
  STILLSLAM_REQUIRE_SHARED(bonn, "data/bonn_crowd_f000-399/orbslam_settings.yaml");
  STILLSLAM_REQUIRE_SHARED(kitchen, "data/7scenes_redkitchen_f000-599/orbslam_settings.yaml");
  STILLSLAM_REQUIRE_SHARED(desk,
                           "data/tum/rgbd_dataset_freiburg1_desk_9frames/orbslam_settings.yaml");
  const Settings bonn_settings = load_settings(bonn).settings;
  EXPECT_DOUBLE_EQ(bonn_settings.depth.depth_map_factor, 5000.0);
  EXPECT_DOUBLE_EQ(bonn_settings.camera.camera.fx(), 542.822841);
  EXPECT_DOUBLE_EQ(bonn_settings.camera.camera.distortion().k1, 0.039903);
  EXPECT_DOUBLE_EQ(bonn_settings.camera.camera.distortion().p2, -0.000144);
  const Settings kitchen_settings = load_settings(kitchen).settings;
  EXPECT_DOUBLE_EQ(kitchen_settings.depth.depth_map_factor, 1000.0);
  EXPECT_DOUBLE_EQ(kitchen_settings.camera.camera.fx(), 585.0);
  EXPECT_TRUE(kitchen_settings.camera.camera.distortion().is_zero());
  const Settings desk_settings = load_settings(desk).settings;
  EXPECT_DOUBLE_EQ(desk_settings.camera.camera.distortion().k3, 1.163314);
  EXPECT_NO_THROW(require_keys(desk_settings, {"DepthMapFactor", "Camera.fx"}));
}

TEST(SettingsOverrides, ChangeTheNamedKeysUnderEitherSpelling) {
  Settings s = load_settings(settings_fixture("orbslam2_tum1.yaml")).settings;
  apply_overrides(s, {"ORBextractor.nFeatures=1500", "Camera1.fx=600.5", "RGBD.DepthMapFactor=1000",
                      "Run.prefetchFrames=0", "Run.tracker=rgbd-odometry", "Camera.RGB=0",
                      "RgbdOdometry.maxDepth=+3.5"});
  EXPECT_EQ(s.orb.n_features, 1500);
  EXPECT_DOUBLE_EQ(s.camera.camera.fx(), 600.5);
  EXPECT_DOUBLE_EQ(s.camera.camera.fy(), 516.469215);  // the rest of the camera is untouched
  EXPECT_DOUBLE_EQ(s.camera.camera.distortion().k3, 1.163314);
  EXPECT_DOUBLE_EQ(s.depth.depth_map_factor, 1000.0);
  EXPECT_EQ(s.run.prefetch_frames, 0);
  EXPECT_FALSE(s.camera.colour_order_rgb);
  EXPECT_DOUBLE_EQ(s.rgbd_odometry.max_depth, 3.5);
  apply_overrides(s, {"Viewer.PointSize=3"});  // a known ORB-SLAM key we ignore: no effect
  EXPECT_EQ(describe(s).count("Viewer.PointSize"), 0U);
}

TEST(SettingsOverrides, StereoBaselineBecomesBfWithTheCurrentFocalLength) {
  Settings s = load_settings(settings_fixture("orbslam2_tum3.yaml")).settings;
  apply_overrides(s, {"Stereo.b=0.1"});
  EXPECT_DOUBLE_EQ(s.camera.bf, 0.1 * 535.4);
  EXPECT_EQ(describe(s).at("Stereo.b"), "0.1");
}

TEST(SettingsOverrides, CarriedMaskMaxAgeIsADynamicsKeyInMilliseconds) {
  Settings s = load_settings(settings_fixture("orbslam2_tum1.yaml")).settings;
  EXPECT_DOUBLE_EQ(s.dynamics.carried_max_age_ms, DynamicsSettings{}.carried_max_age_ms);
  apply_overrides(s, {"Dynamics.carriedMaskMaxAgeMs=120"});
  EXPECT_DOUBLE_EQ(s.dynamics.carried_max_age_ms, 120.0);
  EXPECT_EQ(describe(s).at("Dynamics.carriedMaskMaxAgeMs"), "120");
  EXPECT_THROW(apply_overrides(s, {"Dynamics.carriedMaskMaxAgeMs=-1"}), Error);
}

TEST(SettingsOverrides, MissedDetectionHoldAndMaskGrowthAreKeys) {
  Settings s = load_settings(settings_fixture("orbslam2_tum1.yaml")).settings;
  EXPECT_DOUBLE_EQ(s.dynamics.missed_hold_ms, DynamicsSettings{}.missed_hold_ms);
  apply_overrides(s, {"Dynamics.missedDetectionHoldMs=200"});
  EXPECT_DOUBLE_EQ(s.dynamics.missed_hold_ms, 200.0);
  EXPECT_THROW(apply_overrides(s, {"Dynamics.missedDetectionHoldMs=-5"}), Error);
  EXPECT_DOUBLE_EQ(s.masks.growth.max_share, MaskGrowthSettings{}.max_share);
  apply_overrides(s, {"Semantics.maskGrowthShare=0.1"});
  EXPECT_DOUBLE_EQ(s.masks.growth.max_share, 0.1);
  EXPECT_THROW(apply_overrides(s, {"Semantics.maskGrowthShare=2"}), Error);
  EXPECT_DOUBLE_EQ(s.masks.depth.surface_step_relative, DepthMaskSettings{}.surface_step_relative);
  apply_overrides(s, {"Semantics.maskSurfaceStep=0.03"});
  EXPECT_DOUBLE_EQ(s.masks.depth.surface_step_relative, 0.03);
  EXPECT_THROW(apply_overrides(s, {"Semantics.maskSurfaceStep=-1"}), Error);
}

TEST(SettingsOverrides, RejectBadInputNamingTheKey) {
  Settings s = load_settings(settings_fixture("orbslam2_tum1.yaml")).settings;
  const auto expect_error = [&s](const std::string& override_text, const std::string& words) {
    try {
      Settings copy = s;
      apply_overrides(copy, {override_text});
      ADD_FAILURE() << override_text << " was accepted";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(words)) << override_text;
    }
  };
  expect_error("Camera.fx=-3", "'Camera.fx' must be > 0, got -3");
  expect_error("ORBextractor.nFeatures=12.5", "'ORBextractor.nFeatures' must be an integer");
  expect_error("ORBextractor.nFeatures=many", "must be an integer, got the string 'many'");
  expect_error("ORBextractor.scaleFactor=1", "'ORBextractor.scaleFactor' must be > 1");
  expect_error("ORBextractor.minThFAST=25", "'ORBextractor.minThFAST' = 25 is above");
  expect_error("Camera.cx=700", "'Camera.cx' = 700 puts the principal point outside");
  expect_error("Camera.RGB=2", "'Camera.RGB' must be 0 or 1");
  expect_error("Run.tracker=orb", "'Run.tracker' must be slam or rgbd-odometry, got 'orb'");
  expect_error("Run.prefetchFrames=-1", "'Run.prefetchFrames' must be >= 0");
  expect_error("DepthMapFactor=0", "'DepthMapFactor' must be > 0, got 0");
  expect_error("Camera.fps=nan", "'Camera.fps' must be a finite number");
  expect_error("Camera.fx=", "'Camera.fx' must be a number, got an empty value");
  expect_error("ORBextractor.nFeaturs=1500",
               "unknown key 'ORBextractor.nFeaturs' (did you mean "
               "'ORBextractor.nFeatures'?)");
  expect_error("nFeatures", "expected Key=Value");
  expect_error("=3", "expected Key=Value");
}

TEST(SettingsDescribe, ListsEveryKeyAndRoundTripsThroughOverrides) {
  const Settings original = load_settings(settings_fixture("orbslam3_tum1.yaml")).settings;
  const auto values = describe(original);
  EXPECT_EQ(values.at("Camera.fx"), "517.306408");
  EXPECT_EQ(values.at("Camera.width"), "640");
  EXPECT_EQ(values.at("Camera.type"), "PinHole");
  EXPECT_EQ(values.at("Run.tracker"), "slam");
  EXPECT_EQ(values.at("DepthMapFactor"), "5000");
  EXPECT_EQ(values.size(), describe_keys().size());

  // Feeding every printed value back in reproduces the settings bit for bit.
  Settings rebuilt = load_settings(settings_fixture("orbslam2_tum3.yaml")).settings;
  std::vector<std::string> overrides;
  for (const auto& [key, value] : values) {
    if (key != "Stereo.b") {  // Camera.bf carries it; Stereo.b is derived from bf / fx
      overrides.push_back(key + "=" + value);
    }
  }
  apply_overrides(rebuilt, overrides);
  EXPECT_EQ(describe(rebuilt), values);
  EXPECT_EQ(rebuilt.camera.bf, original.camera.bf);
  EXPECT_EQ(rebuilt.camera.camera.distortion().k2, original.camera.camera.distortion().k2);
}

TEST(SettingsDescribe, KeysAreDocumentedWithTheirOrbSlam3Spelling) {
  const auto help = describe_keys();
  EXPECT_THAT(help.at("Camera.fx"), HasSubstr("Camera1.fx"));
  EXPECT_THAT(help.at("Camera.fx"), HasSubstr("[required]"));
  EXPECT_THAT(help.at("DepthMapFactor"), HasSubstr("RGBD.DepthMapFactor"));
  EXPECT_THAT(help.at("RgbdOdometry.minDepth"), HasSubstr("(m)"));
  for (const auto& [key, line] : help) {
    EXPECT_FALSE(line.empty()) << key;
  }
}

}  // namespace
}  // namespace stillslam

namespace stillslam {
namespace {

TEST(StereoSettings, Orbslam3EurocGivesTheSecondCameraAndTheTransform) {
  const Settings s = load_settings(test::settings_fixture("orbslam3_euroc.yaml")).settings;
  const RightCameraSettings& right = s.stereo.right_camera;
  EXPECT_TRUE(right.given());
  EXPECT_DOUBLE_EQ(right.fx, 457.587);
  EXPECT_DOUBLE_EQ(right.cy, 255.238);
  EXPECT_DOUBLE_EQ(right.k1, -0.28368365);
  EXPECT_DOUBLE_EQ(right.p2, -3.55590700e-05);
  EXPECT_TRUE(s.keys_given.contains("Stereo.T_c1_c2"));
  ASSERT_EQ(s.stereo.left_from_right.size(), 16U);
  // EuRoC's cam1 is 11 cm to the right of cam0; the last row is 0 0 0 1.
  EXPECT_NEAR(s.stereo.left_from_right[3], 0.110, 0.001);
  EXPECT_DOUBLE_EQ(s.stereo.left_from_right[15], 1.0);
  EXPECT_EQ(s.stereo.calibration, StereoCalibrationSource::automatic);
}

TEST(StereoSettings, CalibrationSourceDepthLimitsAndTransformOverride) {
  Settings s = load_settings(test::settings_fixture("orbslam2_tum1.yaml")).settings;
  apply_overrides(s, {"Stereo.calibration=dataset", "Stereo.minDepth=0.3", "Stereo.maxDepth=20",
                      "Stereo.T_c1_c2=1,0,0,0.2,0,1,0,0,0,0,1,0,0,0,0,1"});
  EXPECT_EQ(s.stereo.calibration, StereoCalibrationSource::dataset);
  EXPECT_DOUBLE_EQ(s.stereo.matcher.min_depth, 0.3);
  EXPECT_DOUBLE_EQ(s.stereo.matcher.max_depth, 20.0);
  EXPECT_DOUBLE_EQ(s.stereo.left_from_right[3], 0.2);
  EXPECT_EQ(describe(s).at("Stereo.T_c1_c2"), "1,0,0,0.2,0,1,0,0,0,0,1,0,0,0,0,1");
}

TEST(StereoSettings, BrokenStereoValuesNameTheKey) {
  const Settings original = load_settings(test::settings_fixture("orbslam2_tum1.yaml")).settings;
  Settings s = original;
  const auto message = [&](const std::string& override_text) {
    try {
      apply_overrides(s, {override_text});
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("Stereo.calibration=sensor"), HasSubstr("auto, dataset or settings"));
  EXPECT_THAT(message("Stereo.T_c1_c2=1,0,0"), HasSubstr("must hold 16 numbers"));
  EXPECT_THAT(message("Stereo.T_c1_c2=2,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1"),
              HasSubstr("not a rigid transform"));
  EXPECT_THAT(message("Stereo.T_c1_c2=1,0,0,nan,0,1,0,0,0,0,1,0,0,0,0,1"),
              HasSubstr("Stereo.T_c1_c2"));
  EXPECT_THAT(message("Stereo.maxDepth=-1"), HasSubstr("Stereo.maxDepth"));
  s = original;
  EXPECT_THAT(message("Stereo.minDepth=5"), HasSubstr("no error"));
  EXPECT_THAT(message("Stereo.maxDepth=2"), HasSubstr("must be above 'Stereo.minDepth'"));
}

TEST(StereoSettings, AMatrixOfTheWrongShapeInAFileIsAnError) {
  test::TempDir dir;
  const auto file =
      test::write_text(dir, "shape.yaml",
                       test::minimal_settings_text() +
                           "Stereo.T_c1_c2: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: f\n"
                           "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n");
  try {
    (void)load_settings(file);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::AllOf(HasSubstr("shape.yaml"), HasSubstr("Stereo.T_c1_c2"),
                                           HasSubstr("4 x 4"), HasSubstr("3 x 3")));
  }
}

}  // namespace
}  // namespace stillslam
