#pragma once
// Each subcommand registers itself on the root app; main() only dispatches and reports errors.
#include <CLI/CLI.hpp>

namespace stillslam::cli {

void add_run_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_detect_command(CLI::App& app);
void add_vocab_command(CLI::App& app);
void add_consistency_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_blur_command(CLI::App& app);

}  // namespace stillslam::cli
