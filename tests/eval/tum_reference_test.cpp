// Every row of shared/eval/expected.tsv (what TUM's evaluate_ate.py / evaluate_rpe.py print
// for real ground truth and perturbed estimates) must be reproduced: the pair count exactly and
// each figure to 1e-6 (the tools print 6 decimals).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "stillslam/eval/ate.hpp"
#include "stillslam/eval/rpe.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "support/shared_data.hpp"

namespace stillslam {
namespace {

constexpr double kTolerance = 1e-6;

// evaluate_rpe.py prints the rotational median in radians with "%f" (a quirk of the script) and
// expected.tsv holds that printed value converted to degrees, so the table knows this one
// figure only to 1e-6 rad (5.7e-5 deg). Comparing like with like, our median goes through the
// same printing before the conversion; the other five figures are compared directly.
double as_table_prints_rotational_median(double median_degrees) {
  const double radians = median_degrees * std::numbers::pi / 180.0;
  return std::stod(fmt::format("{:.6f}", radians)) * 180.0 / std::numbers::pi;
}

struct ReferenceRow {
  std::string estimate;
  std::string ground_truth;
  std::string metric;  // ATE, RPE-trans, RPE-rot
  std::map<std::string, std::string> options;
  std::size_t pairs = 0;
  std::array<double, 6> figures{};  // rmse mean median std min max
};

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, separator)) {
    parts.push_back(part);
  }
  return parts;
}

// "--fixed_delta --delta 1 --delta_unit s" -> {fixed_delta: "", delta: "1", delta_unit: "s"}
std::map<std::string, std::string> parse_options(const std::string& text) {
  std::map<std::string, std::string> options;
  const auto words = split(text, ' ');
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (words[i].rfind("--", 0) == 0) {
      const bool has_value = i + 1 < words.size() && words[i + 1].rfind("--", 0) != 0;
      options[words[i].substr(2)] = has_value ? words[i + 1] : "";
    }
  }
  return options;
}

std::vector<ReferenceRow> read_reference(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  EXPECT_EQ(
      line,
      "estimate\tground_truth\tmetric\toptions\tpairs\trmse\tmean\tmedian\tstd\tmin\tmax\tunit");
  std::vector<ReferenceRow> rows;
  while (std::getline(in, line)) {
    if (line.empty()) {
      continue;
    }
    const auto cells = split(line, '\t');
    EXPECT_EQ(cells.size(), 12U) << line;
    if (cells.size() != 12U) {
      continue;
    }
    ReferenceRow row;
    row.estimate = cells[0];
    row.ground_truth = cells[1];
    row.metric = cells[2];
    row.options = parse_options(cells[3]);
    row.pairs = std::stoul(cells[4]);
    for (std::size_t k = 0; k < 6; ++k) {
      row.figures[k] = std::stod(cells[5 + k]);
    }
    rows.push_back(row);
  }
  return rows;
}

std::array<double, 6> figures_of(const ErrorStatistics& s) {
  return {s.rmse, s.mean, s.median, s.std, s.min, s.max};
}

TEST(TumReference, EveryRowOfExpectedTsvIsReproduced) {
  STILLSLAM_REQUIRE_SHARED(eval_dir, "eval");
  const auto rows = read_reference(eval_dir / "expected.tsv");
  ASSERT_GE(rows.size(), 45U);

  std::map<std::string, Trajectory> cache;
  const auto trajectory = [&](const std::string& relative) -> const Trajectory& {
    auto it = cache.find(relative);
    if (it == cache.end()) {
      it = cache.emplace(relative, read_tum_trajectory(eval_dir / relative)).first;
    }
    return it->second;
  };

  double max_deviation = 0.0;                     // all figures as compared
  double max_unquantised_median_deviation = 0.0;  // rotational median before the %f step
  std::map<std::string, int> rows_per_metric;
  for (const auto& row : rows) {
    SCOPED_TRACE(row.metric + " " + row.estimate + " vs " + row.ground_truth);
    const Trajectory& gt = trajectory(row.ground_truth);
    const Trajectory& est = trajectory(row.estimate);
    ErrorStatistics statistics;
    if (row.metric == "ATE") {
      AteOptions options;
      options.max_difference = std::stod(row.options.at("max_difference"));
      statistics = compute_ate(gt, est, options).statistics;
    } else {
      ASSERT_TRUE(row.options.count("fixed_delta"));
      RpeOptions options;
      options.delta = std::stod(row.options.at("delta"));
      options.unit = parse_delta_unit(row.options.at("delta_unit"));
      const RpeResult rpe = compute_rpe(gt, est, options);
      ASSERT_TRUE(row.metric == "RPE-trans" || row.metric == "RPE-rot");
      statistics = row.metric == "RPE-trans" ? rpe.translation : rpe.rotation_degrees;
      rows_per_metric[row.metric + " " + row.options.at("delta_unit")]++;
    }
    rows_per_metric[row.metric]++;
    EXPECT_EQ(statistics.pairs, row.pairs);
    auto ours = figures_of(statistics);
    if (row.metric == "RPE-rot") {
      max_unquantised_median_deviation =
          std::max(max_unquantised_median_deviation, std::abs(ours[2] - row.figures[2]));
      ours[2] = as_table_prints_rotational_median(ours[2]);
    }
    static const char* const kNames[] = {"rmse", "mean", "median", "std", "min", "max"};
    for (std::size_t k = 0; k < 6; ++k) {
      EXPECT_NEAR(ours[k], row.figures[k], kTolerance) << kNames[k];
      max_deviation = std::max(max_deviation, std::abs(ours[k] - row.figures[k]));
    }
  }
  // The table covers ATE and both RPE units for every pair.
  EXPECT_EQ(rows_per_metric["ATE"], 9);
  EXPECT_EQ(rows_per_metric["RPE-trans s"], 9);
  EXPECT_EQ(rows_per_metric["RPE-rot f"], 9);
  RecordProperty("max_abs_deviation", std::to_string(max_deviation));
  RecordProperty("max_unquantised_rotational_median_deviation_deg",
                 std::to_string(max_unquantised_median_deviation));
  std::cout << "max abs deviation over " << rows.size() << " rows: " << max_deviation
            << " (rotational median before the table's 1e-6 rad printing: "
            << max_unquantised_median_deviation << " deg)\n";
}

}  // namespace
}  // namespace stillslam
