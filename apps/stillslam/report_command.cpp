// `stillslam report RUN_DIR`: an HTML page of a run, with SVG plots.
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "stillslam/report/run_report.hpp"

namespace stillslam::cli {

void add_report_command(CLI::App& app) {
  auto run_dir = std::make_shared<std::filesystem::path>();
  CLI::App* report = app.add_subcommand(
      "report", "Write RUN_DIR/report.html: trajectory vs ground truth, error over time, timings");
  report->add_option("RUN_DIR", *run_dir, "the --out folder of `stillslam run`")->required();
  report->callback([run_dir] { std::cout << write_run_report(*run_dir).string() << '\n'; });
}

}  // namespace stillslam::cli
