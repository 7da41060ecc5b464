// `stillslam view RUN_DIR`: the viewer's page for a finished run, until Ctrl-C.

#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include "commands.hpp"
#include "stillslam/util/termination_signals.hpp"
#include "stillslam/viewer/recorded_run.hpp"
#include "viewer_options.hpp"

namespace stillslam::cli {

void add_view_command(CLI::App& app) {
  auto run_dir = std::make_shared<std::filesystem::path>();
  CLI::App* view =
      app.add_subcommand("view",
                         "Serve the viewer's page for a finished run (its map.json, stats.json, "
                         "trajectory.txt) at http://127.0.0.1:PORT/ until Ctrl-C");
  view->add_option("RUN_DIR", *run_dir, "the --out folder of `stillslam run`")
      ->required()
      ->check(CLI::ExistingDirectory);
  auto* port = view->add_option("--port", "port to listen on (default 8765; 0 = any free one)")
                   ->check(CLI::Range(0, 65535));
  auto* address =
      view->add_option("--address", "address to listen on (default 127.0.0.1: this machine only)");
  view->callback([run_dir, port, address] {
    const TerminationSignals signals;  // first, before the server's threads exist
    const RecordedRun run(*run_dir);
    const ViewerServer server(run, viewer_address_from(*port, *address), ViewerSettings{});
    std::cout << "viewer: " << server.url() << " (Ctrl-C to stop)" << std::endl;
    while (!signals.stop_token().stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
}

}  // namespace stillslam::cli
