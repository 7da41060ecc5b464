// Image enhancement in the run: every frame's blur is in stats.json, and with deblurring on, a
// sequence of sharp frames is left alone: no frame deblurred, the same trajectory bit for bit.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/cli_run.hpp"
#include "support/process.hpp"
#include "support/temp_dir.hpp"

namespace stillslam::test {
namespace {

TEST(EnhanceInTheRun, SharpFramesAreMeasuredAndLeftAlone) {
  const TempDir dir;
  const auto room = dir / "room";
  const auto synth = synth_static_room(room, 40, 5);
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  const auto run = [&](const std::string& name, const std::string& enhance) {
    return run_without_detector(room, dir / name, "--set Enhance.enabled=" + enhance);
  };
  const auto off = run("off", "0");
  ASSERT_EQ(off.exit_code, 0) << off.output;
  const auto on = run("on", "1");
  ASSERT_EQ(on.exit_code, 0) << on.output;

  const auto stats = read_json(dir / "on" / "stats.json");
  ASSERT_EQ(stats["frames"].size(), 40U);
  for (const auto& frame : stats["frames"]) {
    ASSERT_TRUE(frame.contains("enhance")) << frame.dump();
    const double blur = frame["enhance"]["blur"].get<double>();
    EXPECT_GT(blur, 0.0);
    EXPECT_LT(blur, 1.0);
    EXPECT_FALSE(frame["enhance"]["enhanced"].get<bool>()) << frame.dump();
  }
  const auto& summary = stats["summary"]["enhance"];
  EXPECT_EQ(summary["frames_enhanced"].get<int>(), 0);
  EXPECT_EQ(summary["blur"]["count"].get<int>(), 40);
  EXPECT_EQ(stats["settings"]["Enhance.enabled"], "1");
  EXPECT_EQ(read_text(dir / "on" / "trajectory.txt"), read_text(dir / "off" / "trajectory.txt"));
}

}  // namespace
}  // namespace stillslam::test
