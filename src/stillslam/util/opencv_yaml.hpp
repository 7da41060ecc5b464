#pragma once
// Checks on YAML text before cv::FileStorage parses it (settings files, EuRoC sensor.yaml).
#include <filesystem>
#include <string_view>

namespace stillslam {

// OpenCV 4.6's YAML parser never returns on some inputs around document markers: after a
// document has ended it loops for ever on a '-' that does not start "---" — reached through a
// value on a "---" line ("----S", "--- - a") or through content after a "..." document end
// ("a: 1\n...\n-x"); both found by fuzz/euroc_camera_fuzzer. Neither ORB-SLAM's settings files
// nor EuRoC's sensor.yaml put anything on a marker's line or after "...", and OpenCV writes the
// markers alone on their lines, so such input is refused here with an Error naming `file` and
// the line, before OpenCV sees it.
void check_yaml_for_opencv(const std::filesystem::path& file, std::string_view text);

}  // namespace stillslam
