// Every broken settings file gives a stillslam::Error naming the file, the key and the problem;
// keys stillslam does not know give warnings naming the file and the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "settings_test_support.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

using test::minimal_settings_text;
using test::replace_line;
using test::write_text;
using ::testing::AllOf;
using ::testing::HasSubstr;

struct BrokenSettings {
  std::string name;         // also the file name, so the message must contain it
  std::string line_start;   // the line of the minimal file to replace
  std::string replacement;  // empty: the line is removed
  std::string problem;      // words the message must contain
};

class BrokenSettingsFile : public ::testing::TestWithParam<BrokenSettings> {};

TEST_P(BrokenSettingsFile, ThrowsErrorNamingFileKeyAndProblem) {
  const BrokenSettings& broken = GetParam();
  test::TempDir dir;
  const auto file =
      write_text(dir, broken.name + ".yaml",
                 replace_line(minimal_settings_text(), broken.line_start, broken.replacement));
  try {
    (void)load_settings(file);
    FAIL() << broken.name << " was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(broken.name + ".yaml"), HasSubstr(broken.problem)));
  }
}

INSTANTIATE_TEST_SUITE_P(
    InvalidValues, BrokenSettingsFile,
    ::testing::Values(
        BrokenSettings{"negative_fx", "Camera.fx", "Camera.fx: -500.0",
                       "key 'Camera.fx' must be > 0, got -500"},
        BrokenSettings{"zero_fy", "Camera.fy", "Camera.fy: 0", "key 'Camera.fy' must be > 0"},
        BrokenSettings{"string_fx", "Camera.fx", "Camera.fx: \"five hundred\"",
                       "key 'Camera.fx' must be a number, got the string 'five hundred'"},
        BrokenSettings{"matrix_fx", "Camera.fx",
                       "Camera.fx: !!opencv-matrix\n  rows: 1\n  cols: 1\n  dt: d\n  data: [5.0]",
                       "key 'Camera.fx' must be a number, got a mapping"},
        BrokenSettings{"sequence_k1", "Camera.k1", "Camera.k1: [0.1, 0.2]",
                       "key 'Camera.k1' must be a number, got a sequence"},
        BrokenSettings{"zero_depth_factor", "DepthMapFactor", "DepthMapFactor: 0.0",
                       "key 'DepthMapFactor' must be > 0, got 0"},
        BrokenSettings{"negative_depth_factor", "DepthMapFactor", "DepthMapFactor: -5000",
                       "key 'DepthMapFactor' must be > 0"},
        BrokenSettings{"zero_width", "Camera.width", "Camera.width: 0",
                       "key 'Camera.width' must be >= 1, got 0"},
        BrokenSettings{"negative_height", "Camera.height", "Camera.height: -480",
                       "key 'Camera.height' must be >= 1"},
        BrokenSettings{"real_width", "Camera.width", "Camera.width: 640.5",
                       "key 'Camera.width' must be an integer, got the number 640.5"},
        BrokenSettings{"cx_outside", "Camera.cx", "Camera.cx: 640.0",
                       "key 'Camera.cx' = 640 puts the principal point outside the image"},
        BrokenSettings{"cy_negative", "Camera.cy", "Camera.cy: -1.0",
                       "key 'Camera.cy' = -1 puts the principal point outside the image"},
        BrokenSettings{"zero_features", "ORBextractor.nFeatures", "ORBextractor.nFeatures: 0",
                       "key 'ORBextractor.nFeatures' must be >= 1, got 0"},
        BrokenSettings{"real_features", "ORBextractor.nFeatures", "ORBextractor.nFeatures: 1000.0",
                       "key 'ORBextractor.nFeatures' must be an integer"},
        BrokenSettings{"scale_one", "ORBextractor.scaleFactor", "ORBextractor.scaleFactor: 1.0",
                       "key 'ORBextractor.scaleFactor' must be > 1, got 1"},
        BrokenSettings{"zero_levels", "ORBextractor.nLevels", "ORBextractor.nLevels: 0",
                       "key 'ORBextractor.nLevels' must be >= 1"},
        BrokenSettings{"min_above_ini", "ORBextractor.minThFAST", "ORBextractor.minThFAST: 21",
                       "key 'ORBextractor.minThFAST' = 21 is above 'ORBextractor.iniThFAST' = 20"},
        BrokenSettings{"zero_fps", "Camera.fps", "Camera.fps: 0", "key 'Camera.fps' must be > 0"},
        BrokenSettings{"negative_bf", "Camera.bf", "Camera.bf: -40", "key 'Camera.bf' must be > 0"},
        BrokenSettings{"rgb_two", "Camera.RGB", "Camera.RGB: 2",
                       "key 'Camera.RGB' must be 0 or 1, got the integer 2"},
        BrokenSettings{"rgb_string", "Camera.RGB", "Camera.RGB: \"RGB\"",
                       "key 'Camera.RGB' must be 0 or 1, got the string 'RGB'"},
        BrokenSettings{"zero_th_depth", "ThDepth", "ThDepth: 0", "key 'ThDepth' must be > 0"},
        BrokenSettings{"fisheye", "Camera.fps", "Camera.fps: 30\nCamera.type: \"KannalaBrandt8\"",
                       "key 'Camera.type' must be \"PinHole\" or \"Rectified\""},
        BrokenSettings{"unknown_tracker", "Camera.fps", "Camera.fps: 30\nRun.tracker: orb",
                       "key 'Run.tracker' must be slam or rgbd-odometry, got 'orb'"},
        BrokenSettings{"min_depth_above_max", "Camera.fps",
                       "Camera.fps: 30\nRgbdOdometry.minDepth: 5.0",
                       "key 'RgbdOdometry.maxDepth' = 4 must be above 'RgbdOdometry.minDepth' = 5"},
        BrokenSettings{"percent_over", "Camera.fps",
                       "Camera.fps: 30\nRgbdOdometry.maxPointsPartPercent: 101",
                       "key 'RgbdOdometry.maxPointsPartPercent' must be in 1..100"},
        BrokenSettings{"depth_camera_without_fy", "Camera.fps",
                       "Camera.fps: 30\nDepthCamera.fx: 585.0",
                       "key 'DepthCamera.fy' must be > 0 when 'DepthCamera.fx' = 585"},
        BrokenSettings{"negative_depth_focal", "Camera.fps",
                       "Camera.fps: 30\nDepthCamera.fx: -585.0", "must be >= 0"}),
    [](const auto& info) { return info.param.name; });

INSTANTIATE_TEST_SUITE_P(
    MissingOrAmbiguousKeys, BrokenSettingsFile,
    ::testing::Values(
        BrokenSettings{"missing_fx", "Camera.fx", "",
                       "required key 'Camera.fx' or 'Camera1.fx' is missing"},
        BrokenSettings{"missing_width", "Camera.width", "",
                       "required key 'Camera.width' is missing"},
        BrokenSettings{"fx_twice_differently", "Camera.fx", "Camera.fx: 500.0\nCamera.fx: 501.0",
                       "key 'Camera.fx' is the number 500 but 'Camera.fx' is the number 501"},
        BrokenSettings{"fx_and_camera1_fx_differ", "Camera.fx",
                       "Camera.fx: 500.0\nCamera1.fx: 505.0",
                       "key 'Camera.fx' is the number 500 but 'Camera1.fx' is the number 505"},
        BrokenSettings{"bf_and_baseline_differ", "Camera.fps", "Camera.fps: 30\nStereo.b: 0.5",
                       "key 'Stereo.b' 0.5 m gives bf = 250 but Camera.bf is 40"}),
    [](const auto& info) { return info.param.name; });

TEST(SettingsFileErrors, MissingFileNamesIt) {
  test::TempDir dir;
  try {
    (void)load_settings(dir / "absent.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("absent.yaml"), HasSubstr("does not exist")));
  }
}

TEST(SettingsFileErrors, FolderIsNotASettingsFile) {
  test::TempDir dir;
  EXPECT_THAT([&] { (void)load_settings(dir.path()); },
              ::testing::ThrowsMessage<Error>(HasSubstr("is a folder, not a settings file")));
}

TEST(SettingsFileErrors, MissingYamlHeaderIsExplained) {
  test::TempDir dir;
  const auto file = write_text(dir, "no_header.yaml", "Camera.fx: 500.0\n");
  EXPECT_THAT([&] { (void)load_settings(file); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("no_header.yaml"), HasSubstr("first line must be %YAML:1.0"))));
}

TEST(SettingsFileErrors, EmptyFileIsExplained) {
  test::TempDir dir;
  const auto file = write_text(dir, "empty.yaml", "");
  EXPECT_THAT([&] { (void)load_settings(file); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("empty.yaml"), HasSubstr("first line must be %YAML:1.0"))));
}

TEST(SettingsFileErrors, HeaderOnlyFileHasNoSettings) {
  test::TempDir dir;
  const auto file = write_text(dir, "header_only.yaml", "%YAML:1.0\n");
  EXPECT_THAT([&] { (void)load_settings(file); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("header_only.yaml"), HasSubstr("contains no settings"))));
}

TEST(SettingsFileErrors, SyntaxErrorCarriesOpenCvsLineNumber) {
  test::TempDir dir;
  const auto file = write_text(dir, "syntax.yaml",
                               minimal_settings_text() +
                                   "Tbc: !!opencv-matrix\n  rows: 2\n  cols: 2\n  dt: f\n"
                                   "  data: [1.0, 0.0\n     0.0, 1.0]\n");
  EXPECT_THAT(
      [&] { (void)load_settings(file); },
      ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("syntax.yaml"), HasSubstr("cannot be parsed"),
                                            HasSubstr("Missing , between the elements"))));
}

// Inputs OpenCV's YAML parser mishandles, found by the fuzzers: "length_error" makes it throw
// std::length_error, not cv::Exception, which used to escape load_settings() without naming the
// file (fuzz/settings_fuzzer); "marker" is the shape of input OpenCV 4.6's parser loops forever
// on (fuzz/euroc_camera_fuzzer found it in sensor.yaml; settings files use the same parser).
TEST(SettingsFileErrors, InputsOpenCvMishandlesAreErrorsNamingTheFile) {
  struct Case {
    std::string name;
    std::string text;
    std::string problem;
  };
  for (const Case& c : {Case{"length_error", "%YAML:1.0\na:\n c:4\n :", "cannot be parsed"},
                        Case{"marker", "%YAML:1.0\n--- - a\n--- -\n ", "line 2: '--- - a'"}}) {
    test::TempDir dir;
    const auto file = write_text(dir, c.name + ".yaml", c.text);
    EXPECT_THAT(
        [&] { (void)load_settings(file); },
        ::testing::ThrowsMessage<Error>(AllOf(HasSubstr(c.name + ".yaml"), HasSubstr(c.problem))));
  }
}

TEST(SettingsFileWarnings, UnknownKeysAreNamedWithFileAndSuggestion) {
  test::TempDir dir;
  const auto file = write_text(dir, "typo.yaml",
                               minimal_settings_text() +
                                   "ORBextractor.nFeature: 1500\n"
                                   "Mapping.whatever: 3\n");
  const auto loaded = load_settings(file);
  ASSERT_EQ(loaded.warnings.size(), 2U);
  EXPECT_THAT(loaded.warnings[0],
              AllOf(HasSubstr("typo.yaml"), HasSubstr("unknown key 'ORBextractor.nFeature'"),
                    HasSubstr("did you mean 'ORBextractor.nFeatures'?")));
  EXPECT_THAT(loaded.warnings[1],
              AllOf(HasSubstr("typo.yaml"), HasSubstr("unknown key 'Mapping.whatever'"),
                    ::testing::Not(HasSubstr("did you mean"))));
  EXPECT_EQ(loaded.settings.orb.n_features, 1000);  // the typo changed nothing
}

TEST(SettingsFileWarnings, KnownButIgnoredOrbSlamKeysAreSilent) {
  test::TempDir dir;
  const auto file = write_text(dir, "ignored.yaml",
                               minimal_settings_text() +
                                   "File.version: \"1.0\"\n"
                                   "IMU.Frequency: 200\n"
                                   "LoopClosing.CPU: 2\n"
                                   "System.thFarPoints: 20.0\n"
                                   "Viewer.imageViewScale: 1.0\n"
                                   "Camera2.fx: 400.0\n"
                                   "LEFT.width: 752\n");
  EXPECT_THAT(load_settings(file).warnings, ::testing::IsEmpty());
}

TEST(SettingsFileWarnings, ImageResizingKeysAreUnsupportedAndSaySo) {
  test::TempDir dir;
  const auto file =
      write_text(dir, "resize.yaml", minimal_settings_text() + "Camera.newWidth: 600\n");
  const auto loaded = load_settings(file);
  ASSERT_EQ(loaded.warnings.size(), 1U);
  EXPECT_THAT(loaded.warnings[0], AllOf(HasSubstr("resize.yaml"), HasSubstr("Camera.newWidth"),
                                        HasSubstr("not supported")));
}

TEST(SettingsFileWarnings, RectifiedCameraDropsDistortionAsOrbSlam3Does) {
  test::TempDir dir;
  const auto file =
      write_text(dir, "rectified.yaml",
                 replace_line(minimal_settings_text(), "Camera.k1", "Camera.k1: 0.2") +
                     "Camera.type: \"Rectified\"\n");
  const auto loaded = load_settings(file);
  ASSERT_EQ(loaded.warnings.size(), 1U);
  EXPECT_THAT(loaded.warnings[0], HasSubstr("distortion coefficients are ignored"));
  EXPECT_EQ(loaded.settings.camera.model, CameraModel::rectified);
  EXPECT_TRUE(loaded.settings.camera.camera.distortion().is_zero());
  EXPECT_DOUBLE_EQ(loaded.settings.camera.camera.fx(), 500.0);
}

TEST(SettingsFileErrors, RequireKeysNamesTheFileAndMissingKey) {
  test::TempDir dir;
  const auto file = write_text(dir, "no_factor.yaml",
                               replace_line(minimal_settings_text(), "DepthMapFactor", ""));
  const Settings settings = load_settings(file).settings;
  EXPECT_THAT(
      [&] {
        require_keys(settings, {"Camera.fx", "RGBD.DepthMapFactor"});
      },
      ::testing::ThrowsMessage<Error>(
          AllOf(HasSubstr("no_factor.yaml"), HasSubstr("'DepthMapFactor' is required"))));
}

}  // namespace
}  // namespace stillslam
