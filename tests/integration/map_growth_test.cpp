// A revisited place must not grow the map (issue 16, item 5, in short): the synthetic loop room
// gone round again and again through the deterministic system, timestamps counting on. After
// the first laps have mapped the room and closed the loop, later laps may refine the map but
// not keep adding to it. The soak benchmark (bench/soak_bench.cpp) measures the same over
// 20,000 real-time frames; this is the few-minute check that keyframe and landmark culling
// keep working.
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "stillslam/synth/dataset_writer.hpp"
#include "stillslam/synth/synthetic_sequence.hpp"
#include "stillslam/system.hpp"
#include "support/temp_dir.hpp"

namespace stillslam::test {
namespace {

constexpr int kFramesPerLap = 150;
constexpr int kLaps = 6;
// The first lap maps the room; the second builds on it until the loop detector sees the revisit
// and closes the loop. From the end of the third every place has been mapped and joined.
constexpr int kSettledLap = 3;

struct LapEnd {
  double keyframes = 0.0;
  double landmarks = 0.0;
  double loops = 0.0;
};

TEST(MapGrowth, RevisitingTheSameRoomStopsGrowingTheMap) {
  const TempDir dir;
  synth::SynthSettings settings;
  settings.scenario = synth::SynthScenario::loop;
  settings.frames = kFramesPerLap;
  settings.seed = 3;
  settings = settings.with_image_size(320, 240);
  const synth::SyntheticSequence sequence(settings);
  std::ofstream(dir / "orbslam_settings.yaml") << synth::orbslam_settings_yaml(settings);
  std::vector<synth::SynthFrame> lap;
  for (int i = 0; i < kFramesPerLap; ++i) {
    lap.push_back(sequence.render(static_cast<std::size_t>(i)));
  }

  SystemOptions options;
  options.deterministic = true;
  options.overrides = {"Dynamics.strategy=none"};
  System slam(dir / "orbslam_settings.yaml", options);
  const double interval = 1.0 / settings.fps;
  std::vector<LapEnd> ends;
  int lost = 0;
  for (int pass = 0; pass < kLaps; ++pass) {
    for (int i = 0; i < kFramesPerLap; ++i) {
      const double timestamp =
          sequence.timestamp(static_cast<std::size_t>(i)) + pass * kFramesPerLap * interval;
      const TrackedFrame tracked =
          slam.track_rgbd(lap[static_cast<std::size_t>(i)].colour,
                          lap[static_cast<std::size_t>(i)].depth, timestamp);
      lost += tracked.state == TrackingState::ok ? 0 : 1;
    }
    const std::map<std::string, double> counters = slam.counters();
    ends.push_back(
        {counters.at("keyframes"), counters.at("landmarks"), counters.at("loops_closed")});
    std::cout << "lap " << pass + 1 << ": keyframes " << ends.back().keyframes << ", landmarks "
              << ends.back().landmarks << ", loops closed " << ends.back().loops << '\n';
  }
  slam.shutdown();
  EXPECT_EQ(lost, 0);
  const LapEnd& settled = ends[kSettledLap - 1];
  EXPECT_GE(settled.loops, 1.0) << "the revisit closed no loop";
  // Measured (deterministic, seed 3): 48 keyframes and 8,932 landmarks from lap 3 to lap 8, not
  // one more. Allowed: one keyframe and 2 % of the landmarks over the last three laps.
  EXPECT_LE(ends.back().keyframes, settled.keyframes + 1.0);
  EXPECT_LE(ends.back().landmarks, 1.02 * settled.landmarks);
}

}  // namespace
}  // namespace stillslam::test
