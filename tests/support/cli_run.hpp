#pragma once
// Helpers for tests that drive the stillslam CLI and read what it wrote.
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/process.hpp"
#include "support/shared_data.hpp"

namespace stillslam::test {

inline std::string cli() {
  return quoted(cli_path().string());
}

inline nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::trunc);
  out << text;
}

// `stillslam synth --quiet OPTIONS --out OUT`, for tests whose input is a synthetic sequence.
// Renders are kept in the build folder, keyed by the options and by the CLI binary's size and
// modification time, and copied to `out`: suites that render the same sequence (the 360-frame
// loop: SLAM, monocular, multi-session; each of a suite's test processes) render it once per
// build, and a rebuilt renderer renders afresh. ctest runs two processes at once: each renders into
// a folder of its own and renames it into place, and the one that loses drops its copy. The synth
// command's own tests run it directly. An `out` that already holds files is rendered into
// directly, as synth replaces only its own earlier output.
inline CommandResult render_synthetic(const std::string& options,
                                      const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_empty(out, error) && !error) {
    return run_command(cli() + " synth --quiet " + options + " --out " + quoted(out.string()));
  }
  const fs::path binary = cli_path();
  const std::string stamp = std::to_string(fs::file_size(binary)) + "-" +
                            std::to_string(fs::last_write_time(binary).time_since_epoch().count());
  const fs::path cache = binary.parent_path() / "test-synth-cache";
  std::string name = options;
  for (char& c : name) {
    c = std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' ? c : '_';
  }
  name.erase(0, name.find_first_not_of('_'));
  const fs::path cached = cache / stamp / name;
  if (!fs::exists(cached / "dataset")) {
    fs::create_directories(cache / stamp);
    for (const auto& entry : fs::directory_iterator(cache)) {
      if (entry.path().filename() != stamp) {
        fs::remove_all(entry.path(), error);  // renders of an earlier build of the CLI
      }
    }
    const fs::path staging = cache / stamp / (name + ".rendering." + std::to_string(::getpid()));
    fs::remove_all(staging);
    const CommandResult made = run_command(cli() + " synth --quiet " + options + " --out " +
                                           quoted((staging / "dataset").string()));
    if (made.exit_code != 0) {
      fs::remove_all(staging, error);
      return made;
    }
    std::ofstream(staging / "output.txt") << made.output;
    fs::rename(staging, cached, error);
    if (error) {
      fs::remove_all(staging);  // another process put the same render in place first
    }
  }
  fs::create_directories(out);
  fs::copy(cached / "dataset", out, fs::copy_options::recursive);
  return {0, read_text(cached / "output.txt")};
}

// Renders a short static synthetic room (nothing moves in it) into `out`.
inline CommandResult synth_static_room(const std::filesystem::path& out, int frames, int seed) {
  return render_synthetic(
      "--scenario static --frames " + std::to_string(frames) + " --seed " + std::to_string(seed),
      out);
}

// A static synthetic room rendered into `out` on the first call and reused after: a test suite
// whose tests mostly need it, but not all (those on ../shared's real data do not), renders it
// only when a test that does runs. A failed render fails the calling test.
inline std::filesystem::path static_room(const std::filesystem::path& out, int frames, int seed) {
  if (!std::filesystem::exists(out / "rgb.txt")) {
    const auto result = synth_static_room(out, frames, seed);
    EXPECT_EQ(result.exit_code, 0) << result.output;
  }
  return out;
}

// `stillslam run` in deterministic mode without the detector (Dynamics.strategy=none), for
// sequences where nothing moves; `extra` adds options.
inline CommandResult run_without_detector(const std::filesystem::path& dataset,
                                          const std::filesystem::path& out,
                                          const std::string& extra = "") {
  return run_command(cli() + " run --deterministic --set Dynamics.strategy=none --dataset " +
                     quoted(dataset.string()) + " --out " + quoted(out.string()) + " " + extra);
}

}  // namespace stillslam::test
