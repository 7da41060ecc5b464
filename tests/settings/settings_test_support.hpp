#pragma once
// Helpers of the settings tests: fixture paths and small settings files written on the fly.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "support/build_paths.hpp"
#include "support/temp_dir.hpp"

namespace stillslam::test {

inline std::filesystem::path settings_fixture(const std::string& name) {
  return tests_dir() / "settings" / "fixtures" / name;
}

// A complete, valid ORB-SLAM2-style RGB-D settings file; tests edit one line of it.
inline std::string minimal_settings_text() {
  return "%YAML:1.0\n"
         "Camera.fx: 500.0\n"
         "Camera.fy: 510.0\n"
         "Camera.cx: 320.0\n"
         "Camera.cy: 240.0\n"
         "Camera.k1: 0.0\n"
         "Camera.k2: 0.0\n"
         "Camera.p1: 0.0\n"
         "Camera.p2: 0.0\n"
         "Camera.width: 640\n"
         "Camera.height: 480\n"
         "Camera.fps: 30.0\n"
         "Camera.bf: 40.0\n"
         "Camera.RGB: 1\n"
         "ThDepth: 40.0\n"
         "DepthMapFactor: 5000.0\n"
         "ORBextractor.nFeatures: 1000\n"
         "ORBextractor.scaleFactor: 1.2\n"
         "ORBextractor.nLevels: 8\n"
         "ORBextractor.iniThFAST: 20\n"
         "ORBextractor.minThFAST: 7\n";
}

// `text` with the line that starts with `line_start` replaced by `replacement` (removed if empty).
inline std::string replace_line(const std::string& text, const std::string& line_start,
                                const std::string& replacement) {
  const auto begin = text.find("\n" + line_start);
  EXPECT_NE(begin, std::string::npos) << "no line starting with " << line_start;
  if (begin == std::string::npos) {
    return text;
  }
  const auto end = text.find('\n', begin + 1);
  return text.substr(0, begin + 1) + (replacement.empty() ? "" : replacement + "\n") +
         text.substr(end + 1);
}

inline std::filesystem::path write_text(const TempDir& dir, const std::string& name,
                                        const std::string& text) {
  const auto path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

}  // namespace stillslam::test
