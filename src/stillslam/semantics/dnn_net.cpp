#include "stillslam/semantics/dnn_net.hpp"

#include <string>

#include "stillslam/semantics/vectorised_sigmoid.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {

cv::dnn::Net read_cpu_net(const std::filesystem::path& network,
                          const std::filesystem::path& darknet_config) {
  register_vectorised_sigmoid();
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

cv::Size checked_input_size(const std::string& role, const std::string& model, cv::Size native,
                            bool fixed, cv::Size requested, int multiple, const std::string& why) {
  if (requested == cv::Size()) {
    return native;
  }
  const std::string what = role + " input size " + std::to_string(requested.width) + "x" +
                           std::to_string(requested.height) + " for model " + model;
  if (fixed && requested != native) {
    throw Error(what + ": this export only takes " + std::to_string(native.width) + "x" +
                std::to_string(native.height));
  }
  if (requested.width <= 0 || requested.height <= 0 || requested.width % multiple != 0 ||
      requested.height % multiple != 0) {
    throw Error(what + (multiple > 1 ? ": width and height must be positive multiples of " +
                                           std::to_string(multiple) + " (" + why + ")"
                                     : std::string(": width and height must be positive")));
  }
  return requested;
}

}  // namespace stillslam
