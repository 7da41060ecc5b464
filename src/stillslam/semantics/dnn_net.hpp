#pragma once
// Reads a checked model file into a cv::dnn network that runs on the CPU, for the detectors and
// the person segmenter alike.
#include <filesystem>
#include <string>

#include <opencv2/dnn.hpp>

namespace stillslam {

// An ONNX network, or a Darknet one when `darknet_config` is given. Throws stillslam::Error
// naming `network` when cv::dnn cannot read it or reads no layers.
[[nodiscard]] cv::dnn::Net read_cpu_net(const std::filesystem::path& network,
                                        const std::filesystem::path& darknet_config = {});

// The network input a setting asks for: the export's `native` size when `requested` is 0x0,
// else `requested` within the export's limits: a `fixed` export takes only its native size,
// and other sizes must be positive multiples of `multiple` (1: any positive size; `why`, e.g.
// "the largest stride", says where a larger one comes from). Throws stillslam::Error naming
// `role` ("detector", "person segmenter"), the size, `model` and the problem.
[[nodiscard]] cv::Size checked_input_size(const std::string& role, const std::string& model,
                                          cv::Size native, bool fixed, cv::Size requested,
                                          int multiple = 1, const std::string& why = {});

}  // namespace stillslam
