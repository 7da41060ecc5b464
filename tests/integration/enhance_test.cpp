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

// `stillslam blur`: the blurred copy is a folder run reads, its frames blurred by the camera's
// ground-truth motion (the synthetic room's camera moves between every pair of frames), with the
// original's ground-truth masks.
TEST(BlurCommand, WritesABlurredCopyThatRunReads) {
  const TempDir dir;
  const auto room = dir / "room";
  ASSERT_EQ(synth_static_room(room, 20, 5).exit_code, 0);
  const auto blurred = dir / "blurred";
  const auto made = run_command(cli() + " blur --dataset " + quoted(room.string()) + " --out " +
                                quoted(blurred.string()) + " --exposure-ms 60");
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const auto report = read_json(blurred / "blur.json");
  EXPECT_EQ(report["frames"].get<int>(), 20);
  EXPECT_GE(report["blurred"].get<int>(), 18);  // the first and last lack ground truth around them
  // The original's ground-truth masks are listed by absolute path, so the copy is scored too.
  EXPECT_EQ(report["masks"].get<int>(), 20);
  const std::string masks = read_text(blurred / "masks.txt");
  EXPECT_NE(masks.find((std::filesystem::absolute(room) / "masks" / "").string()),
            std::string::npos)
      << masks;
  const auto run = run_without_detector(blurred, dir / "run");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto sharp = run_without_detector(room, dir / "sharp");
  ASSERT_EQ(sharp.exit_code, 0) << sharp.output;
  // The blur measure sees it: every blurred frame measures blurrier than its sharp original.
  const auto blurry = read_json(dir / "run" / "stats.json")["frames"];
  const auto crisp = read_json(dir / "sharp" / "stats.json")["frames"];
  ASSERT_EQ(blurry.size(), crisp.size());
  int blurrier = 0;
  for (std::size_t i = 0; i < blurry.size(); ++i) {
    blurrier +=
        blurry[i]["enhance"]["blur"].get<double>() > crisp[i]["enhance"]["blur"].get<double>();
  }
  EXPECT_GE(blurrier, report["blurred"].get<int>());

  std::filesystem::remove(room / "groundtruth.txt");
  const auto refused = run_command(cli() + " blur --dataset " + quoted(room.string()) + " --out " +
                                   quoted((dir / "none").string()));
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.output.find("has no groundtruth.txt"), std::string::npos) << refused.output;
}

}  // namespace
}  // namespace stillslam::test
