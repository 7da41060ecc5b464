// `stillslam eval`: TUM-benchmark ATE and RPE of an estimated trajectory against ground truth.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "stillslam/eval/ate.hpp"
#include "stillslam/eval/evaluation_json.hpp"
#include "stillslam/eval/rpe.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/util/atomic_file.hpp"

namespace stillslam::cli {
namespace {

struct EvalArguments {
  std::filesystem::path ground_truth;
  std::filesystem::path estimate;
  std::string alignment = "se3";
  std::filesystem::path alignment_source;
  double max_difference = AteOptions{}.max_difference;
  double rpe_delta = RpeOptions{}.delta;
  std::string rpe_unit = "s";
  std::filesystem::path json_output;
  std::filesystem::path errors_output;
};

std::string figures_line(const ErrorStatistics& s, const char* unit) {
  return fmt::format(
      "rmse {0:.6f} {1}  mean {2:.6f} {1}  median {3:.6f} {1}  std {4:.6f} {1}  "
      "min {5:.6f} {1}  max {6:.6f} {1}",
      s.rmse, unit, s.mean, s.median, s.std, s.min, s.max);
}

void print_summary(const AteResult& ate, const RpeResult& rpe) {
  const auto alignment = alignment_name(ate.options.alignment);
  std::cout << fmt::format("ATE  {} pairs (align {}, max difference {} s", ate.statistics.pairs,
                           alignment, ate.options.max_difference);
  if (ate.options.alignment == Alignment::sim3) {
    std::cout << fmt::format(", scale {:.6f}", ate.alignment.scale());
  }
  std::cout << ")\n  translation  " << figures_line(ate.statistics, "m") << '\n';
  std::cout << fmt::format("RPE  {} pairs (delta {} {})\n", rpe.translation.pairs,
                           rpe.options.delta, delta_unit_name(rpe.options.unit));
  std::cout << "  translation  " << figures_line(rpe.translation, "m") << '\n';
  std::cout << "  rotation     " << figures_line(rpe.rotation_degrees, "deg") << '\n';
}

void write_ate_errors(const std::filesystem::path& file, const AteResult& ate) {
  write_file_atomically(file, [&ate](std::ostream& out) {
    out << "# timestamp ate_error_m  (estimate stamp, position error after alignment)\n";
    for (const auto& frame : ate.errors) {
      out << fmt::format("{:.6f} {}\n", frame.timestamp, frame.error);
    }
  });
}

void run_eval(const EvalArguments& arguments) {
  const Trajectory ground_truth = read_tum_trajectory(arguments.ground_truth);
  const Trajectory estimate = read_tum_trajectory(arguments.estimate);

  AteOptions ate_options;
  ate_options.alignment = parse_alignment(arguments.alignment);
  ate_options.max_difference = arguments.max_difference;
  if (!arguments.alignment_source.empty()) {
    // Fitted on the other trajectory, then applied unchanged to this one.
    const AteResult source =
        compute_ate(ground_truth, read_tum_trajectory(arguments.alignment_source), ate_options);
    ate_options.given_alignment = source.alignment;
    std::cout << fmt::format("alignment ({}) fitted on {} (its ATE rmse {:.6f} m), applied as is\n",
                             alignment_name(ate_options.alignment),
                             arguments.alignment_source.string(), source.statistics.rmse);
  }
  const AteResult ate = compute_ate(ground_truth, estimate, ate_options);

  RpeOptions rpe_options;
  rpe_options.delta = arguments.rpe_delta;
  rpe_options.unit = parse_delta_unit(arguments.rpe_unit);
  // A monocular estimate's relative motions are in its own scale; compare them in metres.
  rpe_options.scale = ate.alignment.scale();
  const RpeResult rpe = compute_rpe(ground_truth, estimate, rpe_options);

  print_summary(ate, rpe);
  if (!arguments.json_output.empty()) {
    write_file_atomically(arguments.json_output, to_json(ate, rpe).dump(2) + "\n");
  }
  if (!arguments.errors_output.empty()) {
    write_ate_errors(arguments.errors_output, ate);
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto arguments = std::make_shared<EvalArguments>();
  CLI::App* command = app.add_subcommand(
      "eval",
      "ATE and RPE of an estimated trajectory against ground truth, as the TUM RGB-D "
      "benchmark's evaluate_ate.py / evaluate_rpe.py --fixed_delta compute them");
  command->add_option("--gt", arguments->ground_truth, "ground-truth trajectory (TUM format)")
      ->required();
  command->add_option("--est", arguments->estimate, "estimated trajectory (TUM format)")
      ->required();
  command
      ->add_option("--align", arguments->alignment,
                   "ATE alignment: se3 (rigid, TUM), sim3 (with scale, monocular) or none")
      ->check(CLI::IsMember({"se3", "sim3", "none"}))
      ->capture_default_str();
  command->add_option("--align-like", arguments->alignment_source,
                      "fit the --align alignment on this other trajectory (e.g. the run that "
                      "built a map) and apply it unchanged to --est");
  command
      ->add_option("--max-difference", arguments->max_difference,
                   "largest time difference (s) for associating poses in the ATE")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--rpe-delta", arguments->rpe_delta, "RPE pair distance")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command
      ->add_option("--rpe-unit", arguments->rpe_unit,
                   "unit of --rpe-delta: s (seconds) or f (frames of the estimate)")
      ->check(CLI::IsMember({"s", "f"}))
      ->capture_default_str();
  command->add_option("--json", arguments->json_output, "write the figures as JSON to this file");
  command->add_option("--errors", arguments->errors_output,
                      "write the per-frame ATE as 'timestamp error' lines to this file");
  command->callback([arguments] { run_eval(*arguments); });
}

}  // namespace stillslam::cli
