#pragma once
// Checks on YAML text before cv::FileStorage parses it (settings files, EuRoC sensor.yaml).
#include <filesystem>
#include <string_view>

namespace stillslam {

// OpenCV 4.6's YAML parser never returns on some inputs with a value on a document marker's
// line ("--- - a" or "----S", then another such marker and an indented line; found by
// fuzz/euroc_camera_fuzzer). Neither ORB-SLAM's settings files nor EuRoC's sensor.yaml put
// anything after "---", and OpenCV writes it alone on its line, so such a line is refused here
// with an Error naming `file` and the line, before OpenCV sees it.
void check_yaml_for_opencv(const std::filesystem::path& file, std::string_view text);

}  // namespace stillslam
