// End-to-end: `stillslam eval` on one shared pair must print and write the TUM tools' figures.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

constexpr double kCommandTolerance = 1e-6;
const char* const kEstimate = "est/bonn_crowd_f000-399__drift.txt";
const char* const kGroundTruth = "gt/bonn_crowd_f000-399-groundtruth.txt";

std::string quoted(const std::filesystem::path& path) {
  return "'" + path.string() + "'";
}

// Runs the CLI with `arguments`, stdout and stderr to files in `dir`; returns the exit status.
int run_cli(const std::string& arguments, const test::TempDir& dir) {
  const std::string command = quoted(test::cli_path()) + " " + arguments + " >" +
                              quoted(dir / "stdout.txt") + " 2>" + quoted(dir / "stderr.txt");
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void expect_figures(const nlohmann::json& figures, const std::array<double, 6>& expected) {
  const char* const names[] = {"rmse", "mean", "median", "std", "min", "max"};
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(figures.at(names[k]).get<double>(), expected[k], kCommandTolerance) << names[k];
  }
}

TEST(EvalCommand, WritesTheTumFiguresAsJsonAndPerFrameErrors) {
  STILLSLAM_REQUIRE_SHARED(eval_dir, "eval");
  const test::TempDir dir;
  const auto json_file = dir / "eval.json";
  const auto errors_file = dir / "ate_errors.txt";
  ASSERT_EQ(run_cli("eval --gt " + quoted(eval_dir / kGroundTruth) + " --est " +
                        quoted(eval_dir / kEstimate) + " --rpe-unit s --json " + quoted(json_file) +
                        " --errors " + quoted(errors_file),
                    dir),
            0)
      << read_text(dir / "stderr.txt");

  // Figures of this pair in shared/eval/expected.tsv.
  const auto json = nlohmann::json::parse(read_text(json_file));
  EXPECT_EQ(json.at("ate").at("pairs").get<int>(), 431);
  expect_figures(json.at("ate"), {0.090739, 0.080390, 0.078176, 0.042083, 0.006029, 0.164990});
  const auto& rpe = json.at("rpe");
  EXPECT_EQ(rpe.at("unit"), "s");
  EXPECT_EQ(rpe.at("delta").get<double>(), 1.0);
  EXPECT_EQ(rpe.at("pairs").get<int>(), 400);
  expect_figures(rpe.at("translation"),
                 {0.024012, 0.023671, 0.023474, 0.004035, 0.012347, 0.041565});
  // The table's rotational median went through "%f" in radians (see tum_reference_test.cpp):
  // 1.687819 deg is 0.029458 rad printed, so compare the median at that resolution.
  const auto& rotation = rpe.at("rotation");
  EXPECT_NEAR(rotation.at("rmse").get<double>(), 2.273018, kCommandTolerance);
  EXPECT_NEAR(rotation.at("mean").get<double>(), 1.913560, kCommandTolerance);
  EXPECT_NEAR(rotation.at("std").get<double>(), 1.226743, kCommandTolerance);
  EXPECT_NEAR(rotation.at("min").get<double>(), 0.150634, kCommandTolerance);
  EXPECT_NEAR(rotation.at("max").get<double>(), 5.186437, kCommandTolerance);
  EXPECT_EQ(fmt::format("{:.6f}", rotation.at("median").get<double>() * std::numbers::pi / 180.0),
            "0.029458");
  // The schema has exactly these keys.
  EXPECT_EQ(json.size(), 2U);
  EXPECT_EQ(json.at("ate").size(), 9U);  // figures, pairs, alignment, scale
  EXPECT_EQ(rpe.size(), 5U);
  EXPECT_EQ(rpe.at("translation").size(), 6U);

  // One "timestamp error" line per associated pair, whose squares average to the RMSE.
  std::ifstream errors(errors_file);
  std::string line;
  int lines = 0;
  double sum_of_squares = 0.0;
  while (std::getline(errors, line)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::istringstream fields(line);
    double stamp = 0.0;
    double error = 0.0;
    ASSERT_TRUE(fields >> stamp >> error) << line;
    EXPECT_GT(stamp, 1.5e9);
    sum_of_squares += error * error;
    ++lines;
  }
  EXPECT_EQ(lines, 431);
  EXPECT_NEAR(std::sqrt(sum_of_squares / lines), 0.090739, kCommandTolerance);

  const std::string printed = read_text(dir / "stdout.txt");
  EXPECT_NE(printed.find("rmse 0.090739 m"), std::string::npos) << printed;
  EXPECT_NE(printed.find("rmse 2.273018 deg"), std::string::npos) << printed;
}

TEST(EvalCommand, PerFrameRpeMatchesTheTable) {
  STILLSLAM_REQUIRE_SHARED(eval_dir, "eval");
  const test::TempDir dir;
  const auto json_file = dir / "eval.json";
  ASSERT_EQ(run_cli("eval --gt " + quoted(eval_dir / kGroundTruth) + " --est " +
                        quoted(eval_dir / kEstimate) + " --rpe-delta 1 --rpe-unit f --json " +
                        quoted(json_file),
                    dir),
            0)
      << read_text(dir / "stderr.txt");
  const auto rpe = nlohmann::json::parse(read_text(json_file)).at("rpe");
  EXPECT_EQ(rpe.at("unit"), "f");
  EXPECT_EQ(rpe.at("pairs").get<int>(), 429);
  expect_figures(rpe.at("translation"),
                 {0.007198, 0.006607, 0.006448, 0.002855, 0.000431, 0.017151});
}

TEST(EvalCommand, MalformedTrajectoryExitsWithStatus2NamingTheFileAndLine) {
  STILLSLAM_REQUIRE_SHARED(eval_dir, "eval");
  const test::TempDir dir;
  const auto broken = dir / "broken.txt";
  {
    std::ofstream out(broken);
    out << "# timestamp tx ty tz qx qy qz qw\n1.0 0 0 0 0 0 0 1\n2.0 0 0 zero 0 0 0 1\n";
  }
  const auto json_file = dir / "never.json";
  EXPECT_EQ(run_cli("eval --gt " + quoted(eval_dir / kGroundTruth) + " --est " + quoted(broken) +
                        " --json " + quoted(json_file),
                    dir),
            2);
  const std::string message = read_text(dir / "stderr.txt");
  EXPECT_NE(message.find(broken.string() + ":3"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(json_file));
}

TEST(EvalCommand, MissingFileExitsWithStatus2) {
  const test::TempDir dir;
  const auto missing = dir / "missing.txt";
  EXPECT_EQ(run_cli("eval --gt " + quoted(missing) + " --est " + quoted(missing), dir), 2);
  EXPECT_NE(read_text(dir / "stderr.txt").find(missing.string()), std::string::npos);
}

}  // namespace
}  // namespace stillslam
