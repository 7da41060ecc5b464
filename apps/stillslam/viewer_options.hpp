#pragma once
// The viewer's command-line options, shared by `run --viewer` and `view`.
#include <CLI/CLI.hpp>

#include "stillslam/viewer/viewer_server.hpp"

namespace stillslam::cli {

// The port of `port` (given without a value: 8765) on the host of `address` (not given:
// 127.0.0.1, loopback only).
ViewerAddress viewer_address_from(const CLI::Option& port, const CLI::Option& address);

}  // namespace stillslam::cli
