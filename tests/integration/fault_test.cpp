// Issue 16, faults: a run stopped by SIGINT writes what it tracked; runs killed at random moments
// leave each output file absent or complete; an output folder that cannot be written, or fills
// up, is a clear error and never a broken file.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "stillslam/io/map_files.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/report/frame_thumbnails.hpp"
#include "support/cli_run.hpp"
#include "support/process.hpp"
#include "support/temp_dir.hpp"

namespace stillslam::test {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

class Faults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    for (const auto& [name, frames] : {std::pair{"room", 150}, std::pair{"small", 20}}) {
      const auto made = render_synthetic(
          "--scenario static --frames " + std::to_string(frames) + " --seed 7", *dir_ / name);
      ASSERT_EQ(made.exit_code, 0) << made.output;
    }
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static fs::path path(const std::string& name) { return *dir_ / name; }

  // The synthetic room has nothing that moves: no detector (and no model files) needed.
  static std::string run_line(const std::string& dataset, const fs::path& out,
                              const std::string& extra = "") {
    return cli() + " run --set Dynamics.strategy=none --dataset " + quoted(path(dataset).string()) +
           " --out " + quoted(out.string()) + " " + extra;
  }

  static inline std::unique_ptr<TempDir> dir_;
};

std::size_t pose_count(const fs::path& file) {
  return read_tum_trajectory(file).size();
}

TEST_F(Faults, SigintEndsTheRunAndWritesTheTrajectorySoFar) {
  // 150 frames fed in recorded time take 5 s; the signal comes 3 s in.
  const auto out = path("interrupted");
  const pid_t pid =
      start_command(run_line("room", out, "--playback-rate 1"), path("interrupted.log").string());
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  const ProcessEnd end = wait_for(pid);
  const std::string log = read_text(path("interrupted.log"));
  EXPECT_EQ(end.exit_code, 128 + SIGINT) << log;
  EXPECT_NE(log.find("SIGINT received"), std::string::npos) << log;

  const auto stats = read_json(out / "stats.json");
  EXPECT_TRUE(stats["summary"]["interrupted"].get<bool>());
  const std::size_t handled = stats["frames"].size();
  EXPECT_GE(handled, 1u);
  EXPECT_LT(handled + stats["summary"]["dropped"].get<std::size_t>(), 150u);
  EXPECT_EQ(pose_count(out / "trajectory.txt"), stats["summary"]["tracked"].get<std::size_t>());
  EXPECT_GE(read_json(out / "metrics.json")["ate"]["pairs"].get<std::size_t>(), 1u);
}

// map.ply is for other programs: complete when it has as many vertex lines as its header says.
void expect_complete_ply(const fs::path& file) {
  std::istringstream text(read_text(file));
  std::string line;
  std::size_t vertices = 0;
  bool header_ended = false;
  ASSERT_TRUE(std::getline(text, line) && line == "ply") << file;
  while (std::getline(text, line)) {
    if (line.rfind("element vertex ", 0) == 0) {
      vertices = std::stoul(line.substr(15));
    } else if (line == "end_header") {
      header_ended = true;
      break;
    }
  }
  ASSERT_TRUE(header_ended) << file;
  std::size_t rows = 0;
  while (std::getline(text, line)) {
    rows += line.empty() ? 0 : 1;
  }
  EXPECT_EQ(rows, vertices) << file;
}

// Every file `run` writes, checked the way its reader reads it.
void expect_absent_or_complete(const fs::path& out, std::size_t& complete_files) {
  if (!fs::exists(out)) {
    return;
  }
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    if (name == "trajectory.txt" || name == "keyframes.txt" || name == "groundtruth.txt") {
      EXPECT_NO_THROW((void)read_tum_trajectory(entry.path())) << entry.path();
    } else if (name == "stats.json") {
      EXPECT_NO_THROW(EXPECT_TRUE(read_json(entry.path()).contains("summary"))) << entry.path();
    } else if (name == "metrics.json") {
      EXPECT_NO_THROW(EXPECT_TRUE(read_json(entry.path()).contains("ate"))) << entry.path();
    } else if (name == MapFiles::json) {
      EXPECT_NO_THROW((void)read_map_json(entry.path())) << entry.path();
    } else if (name == MapFiles::ply) {
      expect_complete_ply(entry.path());
    } else if (name == ThumbnailFiles::index) {
      EXPECT_NO_THROW(EXPECT_TRUE(read_json(entry.path()).contains("thumbnails"))) << entry.path();
    } else if (name == ThumbnailFiles::folder) {
      for (const auto& picture : fs::directory_iterator(entry.path())) {
        if (picture.path().filename().string()[0] != '.') {
          EXPECT_FALSE(cv::imread(picture.path().string()).empty()) << picture.path();
        }
      }
    } else {
      // Only a temporary of an atomic write may be caught in the act (a dot file, never read).
      EXPECT_EQ(name[0], '.') << "unexpected file " << entry.path();
      continue;
    }
    ++complete_files;
  }
}

TEST_F(Faults, TwentyKillsAtRandomMomentsLeaveNoBrokenFile) {
  const auto timed = Clock::now();
  const auto full = run_command(run_line("small", path("kill-timing"), "--deterministic"));
  const double run_s = std::chrono::duration<double>(Clock::now() - timed).count();
  ASSERT_EQ(full.exit_code, 0) << full.output;

  // Half the kills anywhere in the run, half in its last 30 % where the files are written.
  std::mt19937 random(16);
  std::uniform_real_distribution<double> anywhere(0.0, 1.1 * run_s);
  std::uniform_real_distribution<double> near_the_end(0.7 * run_s, 1.1 * run_s);
  std::size_t complete_files = 0;
  int killed_running = 0;
  for (int kill_number = 0; kill_number < 20; ++kill_number) {
    const auto out = path("killed-" + std::to_string(kill_number));
    const double delay_s = kill_number % 2 == 0 ? anywhere(random) : near_the_end(random);
    const pid_t pid =
        start_command(run_line("small", out, "--deterministic"), (out.string() + ".log"));
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
    kill(pid, SIGKILL);
    killed_running += wait_for(pid).signal == SIGKILL ? 1 : 0;
    expect_absent_or_complete(out, complete_files);
  }
  std::cout << "[ kills ] 20 kills (" << killed_running << " while running) after a " << run_s
            << " s run: " << complete_files << " complete files left, none broken\n";
  EXPECT_GE(killed_running, 10);  // most kills must land while the run is going on

  // A run into a folder where a killed one left a temporary cleans it away.
  const auto reused = path("killed-0");
  fs::create_directories(reused);
  write_text(reused / ".trajectory.txt.tmp12345", "half a traject");
  ASSERT_EQ(run_command(run_line("small", reused, "--deterministic --max-frames 5")).exit_code, 0);
  EXPECT_FALSE(fs::exists(reused / ".trajectory.txt.tmp12345"));
  EXPECT_EQ(pose_count(reused / "trajectory.txt"), 5u);
}

TEST_F(Faults, OutputFolderThatCannotBeMadeIsAnErrorBeforeTracking) {
  const auto blocker = path("a-file");
  write_text(blocker, "in the way");
  const auto result = run_command(run_line("small", blocker / "out"));
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("cannot create the output folder"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find((blocker / "out").string()), std::string::npos) << result.output;
}

// A full disk, as the kernel reports it to a process over its file-size limit (EFBIG; SIGXFSZ
// ignored): 8 KiB holds the trajectory of 20 frames (3 KB) but not stats.json (12 KB).
TEST_F(Faults, AFullDiskIsAClearErrorAndLeavesNoPartialFile) {
  const auto out = path("full");
  const auto result = run_command("bash -c \"trap '' XFSZ; ulimit -f 8; exec " +
                                  run_line("small", out, "--deterministic") + "\"");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("stats.json: write failed (disk full or I/O error)"),
            std::string::npos)
      << result.output;
  EXPECT_EQ(pose_count(out / "trajectory.txt"), 20u);
  EXPECT_FALSE(fs::exists(out / "stats.json"));
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_NE(entry.path().filename().string()[0], '.') << "left behind: " << entry.path();
  }
}

}  // namespace
}  // namespace stillslam::test
