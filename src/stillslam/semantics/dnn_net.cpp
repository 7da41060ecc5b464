#include "stillslam/semantics/dnn_net.hpp"

#include <string>

#include "stillslam/util/error.hpp"

namespace stillslam {

cv::dnn::Net read_cpu_net(const std::filesystem::path& network,
                          const std::filesystem::path& darknet_config) {
  cv::dnn::Net net;
  try {
    net = darknet_config.empty()
              ? cv::dnn::readNetFromONNX(network.string())
              : cv::dnn::readNetFromDarknet(darknet_config.string(), network.string());
  } catch (const cv::Exception& exception) {
    throw Error(network, "cv::dnn cannot read this model: " + std::string(exception.what()));
  }
  if (net.empty()) {
    throw Error(network, "cv::dnn read no layers from this model");
  }
  // Plain OpenCV kernels on the CPU: the only backend every target machine has, and the one
  // whose numbers the tests and benchmarks were checked with.
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return net;
}

}  // namespace stillslam
