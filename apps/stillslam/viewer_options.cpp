#include "viewer_options.hpp"

namespace stillslam::cli {

ViewerAddress viewer_address_from(const CLI::Option& port, const CLI::Option& address) {
  ViewerAddress result;
  if (!port.results().empty()) {
    result.port = std::stoi(port.results().front());  // checked by CLI::Range
  }
  if (!address.results().empty()) {
    result.host = address.results().front();
  }
  return result;
}

}  // namespace stillslam::cli
