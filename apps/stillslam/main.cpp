// stillslam command-line interface: a thin client of the library.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "stillslam/util/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"stillslam: visual SLAM that maps what is still and ignores what moves"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "stillslam 0.1.0");
  stillslam::cli::add_run_command(app);
  stillslam::cli::add_eval_command(app);
  stillslam::cli::add_report_command(app);
  stillslam::cli::add_synth_command(app);
  stillslam::cli::add_detect_command(app);
  stillslam::cli::add_vocab_command(app);
  stillslam::cli::add_consistency_command(app);
  stillslam::cli::add_bench_command(app);
  stillslam::cli::add_view_command(app);
  stillslam::cli::add_blur_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const stillslam::Error& error) {
    std::cerr << "stillslam: error: " << error.what() << '\n';
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "stillslam: internal error: " << error.what() << '\n';
    return 3;
  }
  return 0;
}
