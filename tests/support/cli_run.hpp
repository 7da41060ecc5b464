#pragma once
// Helpers for tests that drive the stillslam CLI and read what it wrote.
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

// Renders a short static synthetic room (nothing moves in it) into `out`.
inline CommandResult synth_static_room(const std::filesystem::path& out, int frames, int seed) {
  return run_command(cli() + " synth --quiet --scenario static --frames " + std::to_string(frames) +
                     " --seed " + std::to_string(seed) + " --out " + quoted(out.string()));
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
