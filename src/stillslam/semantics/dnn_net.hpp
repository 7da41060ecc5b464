#pragma once
// Reads a checked model file into a cv::dnn network that runs on the CPU, for the detectors and
// the person segmenter alike.
#include <filesystem>

#include <opencv2/dnn.hpp>

namespace stillslam {

// An ONNX network, or a Darknet one when `darknet_config` is given. Throws stillslam::Error
// naming `network` when cv::dnn cannot read it or reads no layers.
[[nodiscard]] cv::dnn::Net read_cpu_net(const std::filesystem::path& network,
                                        const std::filesystem::path& darknet_config = {});

}  // namespace stillslam
