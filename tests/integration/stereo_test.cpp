// Stereo end to end through the CLI: synthetic rectified pairs written in EuRoC's layout,
// tracked from the EuRoC reader (static and with people walking), the same trajectory whichever
// calibration the run takes (the sensor.yaml files, ORB-SLAM2's Camera.bf, ORB-SLAM3's
// Camera1/Camera2 + Stereo.T_c1_c2), the walkers' points rejected by their masks, and broken
// EuRoC inputs giving errors that name the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli_run.hpp"
#include "support/process.hpp"
#include "support/temp_dir.hpp"

namespace stillslam::test {
namespace {

namespace fs = std::filesystem;

constexpr int kStereoFrames = 150;

class StereoSequences : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    for (const char* scenario : {"static", "dynamic"}) {
      const auto result =
          render_synthetic(std::string("--layout euroc --scenario ") + scenario + " --frames " +
                               std::to_string(kStereoFrames) + " --seed 3",
                           *dir_ / scenario);
      ASSERT_EQ(result.exit_code, 0) << result.output;
    }
    const auto small =
        render_synthetic("--layout euroc --scenario static --frames 10 --seed 3", *dir_ / "small");
    ASSERT_EQ(small.exit_code, 0) << small.output;
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static fs::path path(const std::string& name) { return *dir_ / name; }

  static CommandResult run(const fs::path& dataset, const std::string& name,
                           const std::string& extra = "") {
    return run_command(cli() + " run --deterministic --set Dynamics.strategy=none --dataset " +
                       quoted(dataset.string()) + " --out " + quoted(path(name).string()) + " " +
                       extra);
  }

  static fs::path copy_of_small(const std::string& name) {
    fs::copy(path("small"), path(name), fs::copy_options::recursive);
    return path(name);
  }

  static inline std::unique_ptr<TempDir> dir_;
};

// Every frame tracked in stereo mode, the ATE printed and checked against `max_ate`.
void expect_tracked_to_the_end(const fs::path& out, double max_ate) {
  const auto stats = read_json(out / "stats.json");
  EXPECT_EQ(stats["run"]["sensor"], "stereo");
  EXPECT_EQ(stats["summary"]["tracked"], kStereoFrames);
  const auto metrics = read_json(out / "metrics.json");
  EXPECT_EQ(metrics["ate"]["pairs"], kStereoFrames);
  const double ate = metrics["ate"]["rmse"].get<double>();
  std::cout << out.filename().string() << ": ATE RMSE " << ate << " m over "
            << metrics["ate"]["pairs"] << " frames\n";
  EXPECT_LE(ate, max_ate);
}

TEST_F(StereoSequences, StaticRoomIsTrackedToTheEndWithinOneCentimetre) {
  const auto result = run(path("static"), "static-run");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  expect_tracked_to_the_end(path("static-run"), 0.01);
}

TEST_F(StereoSequences, DynamicRoomIsTrackedToTheEnd) {
  // The walking cylinders are no COCO class, so no strategy rejects them (the detector finds
  // nothing; measured: the default strategy gives the same trajectory as none). Measured ATE
  // with seed 3, 150 frames: 0.019 m stereo, 0.017 m RGB-D on the TUM-layout twin; so only
  // tracking to the end is asserted here and the ATE is printed (with the walkers rejected,
  // the next test).
  const auto result = run(path("dynamic"), "dynamic-run");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  expect_tracked_to_the_end(path("dynamic-run"), std::numeric_limits<double>::infinity());
}

TEST_F(StereoSequences, DynamicRoomWithItsMoversRejectedIsWithinOneCentimetre) {
  // The same room with the walkers' points rejected by the sequence's own masks (masks.txt,
  // Dynamics.strategy=ground_truth), as a detector that knew them would: the stereo path with
  // rejection. ORB-SLAM2's stereo start needs 500 stereo points, which the first frames lack
  // once the walkers' are gone (measured: the map starts at frame 4, ATE 0.0013 m over the
  // 146 frames from there; 0.019 m without rejection).
  const auto result =
      run(path("dynamic"), "dynamic-masked-run", "--set Dynamics.strategy=ground_truth");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto stats = read_json(path("dynamic-masked-run") / "stats.json");
  EXPECT_EQ(stats["run"]["sensor"], "stereo");
  EXPECT_EQ(stats["summary"]["lost"], 0);
  EXPECT_LE(stats["summary"]["not_initialised"].get<int>(), 10);
  EXPECT_EQ(stats["summary"]["tracked"].get<int>() + stats["summary"]["not_initialised"].get<int>(),
            kStereoFrames);
  const auto metrics = read_json(path("dynamic-masked-run") / "metrics.json");
  const double ate = metrics["ate"]["rmse"].get<double>();
  std::cout << "dynamic-masked-run: ATE RMSE " << ate << " m over " << metrics["ate"]["pairs"]
            << " frames\n";
  EXPECT_LE(ate, 0.01);
}

TEST_F(StereoSequences, EveryCalibrationSourceGivesTheSameTrajectory) {
  // auto: the settings have no Camera2.*, so the sensor.yaml files are rectified.
  ASSERT_EQ(run(path("static"), "from-yaml", "--max-frames 60").exit_code, 0);
  const auto orbslam2 =
      run(path("static"), "from-bf", "--max-frames 60 --set Stereo.calibration=settings");
  ASSERT_EQ(orbslam2.exit_code, 0) << orbslam2.output;
  // ORB-SLAM3: both cameras and the transform between them.
  const auto synth_settings = read_text(path("static") / "orbslam_settings.yaml");
  const fs::path orbslam3 = path("orbslam3.yaml");
  write_text(orbslam3, synth_settings +
                           "Camera2.fx: 525.0\nCamera2.fy: 525.0\nCamera2.cx: 319.5\n"
                           "Camera2.cy: 239.5\nStereo.T_c1_c2: !!opencv-matrix\n  rows: 4\n"
                           "  cols: 4\n  dt: d\n  data: [1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0, "
                           "0, 0, 0, 1]\n");
  const auto from_pair =
      run(path("static"), "from-pair", "--max-frames 60 --settings " + quoted(orbslam3.string()));
  ASSERT_EQ(from_pair.exit_code, 0) << from_pair.output;
  const std::string reference = read_text(path("from-yaml") / "trajectory.txt");
  EXPECT_FALSE(reference.empty());
  EXPECT_EQ(read_text(path("from-bf") / "trajectory.txt"), reference);
  EXPECT_EQ(read_text(path("from-pair") / "trajectory.txt"), reference);
}

TEST_F(StereoSequences, ModesTheFolderCannotGiveAreClearErrors) {
  const auto rgbd = run(path("small"), "rgbd", "--mode rgbd");
  EXPECT_NE(rgbd.exit_code, 0);
  EXPECT_NE(rgbd.output.find("no depth images"), std::string::npos) << rgbd.output;
}

TEST_F(StereoSequences, BrokenEurocInputsNameTheFile) {
  struct Case {
    std::string name;
    std::function<void(const fs::path&)> damage;
    std::string file;  // what the error must name
    std::string words;
  };
  const std::vector<Case> cases = {
      {"no-cam1", [](const fs::path& d) { fs::remove_all(d / "mav0" / "cam1"); }, "cam1",
       "missing"},
      {"mismatched-stamps",
       [](const fs::path& d) {
         // cam1's timestamps one microsecond later than cam0's: no image has a partner.
         std::vector<long long> stamps;
         for (const auto& entry : fs::directory_iterator(d / "mav0" / "cam1" / "data")) {
           stamps.push_back(std::stoll(entry.path().stem().string()));
         }
         std::sort(stamps.begin(), stamps.end());
         std::string list = "#timestamp [ns],filename\n";
         for (const long long stamp : stamps) {
           list += std::to_string(stamp + 1000) + "," + std::to_string(stamp) + ".png\n";
         }
         write_text(d / "mav0" / "cam1" / "data.csv", list);
       },
       "mav0", "same timestamp"},
      {"zero-baseline",
       [](const fs::path& d) {
         const fs::path yaml = d / "mav0" / "cam1" / "sensor.yaml";
         std::string text = read_text(yaml);
         text.replace(text.find("0.1,"), 3, "0");
         write_text(yaml, text);
       },
       "cam1/sensor.yaml", "baseline"},
      {"non-finite",
       [](const fs::path& d) {
         const fs::path yaml = d / "mav0" / "cam1" / "sensor.yaml";
         std::string text = read_text(yaml);
         const auto at = text.find("intrinsics: [") + 13;
         text.replace(at, text.find(',', at) - at, ".nan");
         write_text(yaml, text);
       },
       "cam1/sensor.yaml", "intrinsics"},
      {"unreadable-yaml",
       [](const fs::path& d) { write_text(d / "mav0" / "cam0" / "sensor.yaml", "T_BS: [: {\n"); },
       "cam0/sensor.yaml", "YAML"},
  };
  for (const Case& c : cases) {
    const fs::path dataset = copy_of_small(c.name);
    c.damage(dataset);
    const auto result = run(dataset, c.name + "-run");
    EXPECT_NE(result.exit_code, 0) << c.name;
    EXPECT_NE(result.output.find(c.file), std::string::npos) << c.name << ": " << result.output;
    EXPECT_NE(result.output.find(c.words), std::string::npos) << c.name << ": " << result.output;
    EXPECT_EQ(result.output.find("terminate"), std::string::npos)
        << c.name << ": " << result.output;
  }
}

}  // namespace
}  // namespace stillslam::test
