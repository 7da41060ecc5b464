// The run report: the line-features section appears exactly when the run's stats.json has
// per-frame line counts; the metrics table counts each metric's pairs.
#include <gtest/gtest.h>

#include "stillslam/report/run_report.hpp"

namespace stillslam {
namespace {

RunReportInput input_with_frames(nlohmann::json frames) {
  RunReportInput input;
  input.title = "test";
  input.estimate = {{0.0, SE3()}, {1.0, SE3()}};
  input.stats["frames"] = std::move(frames);
  return input;
}

TEST(RunReport, ShowsLineCountsWhenTheRunHasThem) {
  nlohmann::json frames = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    frames.push_back({{"index", i},
                      {"timings_ms", {{"lines", 5.0}}},
                      {"lines", {{"extracted", 100 + i}, {"matched", 60}, {"inliers", 50}}}});
  }
  const std::string html = render_run_report(input_with_frames(frames));
  EXPECT_NE(html.find("<h2>Line features</h2>"), std::string::npos);
  EXPECT_NE(html.find("Line segments per frame"), std::string::npos);
}

TEST(RunReport, HasNoLineSectionWithoutLineCounts) {
  nlohmann::json frames = nlohmann::json::array();
  frames.push_back({{"index", 0}, {"timings_ms", {{"tracking", 5.0}}}});
  const std::string html = render_run_report(input_with_frames(frames));
  EXPECT_EQ(html.find("Line features"), std::string::npos);
}

TEST(RunReport, MetricsTableCountsTheRpePairsOfTheRpe) {
  RunReportInput input = input_with_frames(nlohmann::json::array());
  const nlohmann::json statistics = {{"rmse", 0.1}, {"mean", 0.1}, {"median", 0.1},
                                     {"std", 0.0},  {"min", 0.1},  {"max", 0.1}};
  nlohmann::json ate = statistics;
  ate["pairs"] = 450;
  input.metrics = nlohmann::json{
      {"ate", ate},
      {"rpe",
       {{"delta", 1.0}, {"pairs", 419}, {"translation", statistics}, {"rotation", statistics}}}};
  const std::string html = render_run_report(input);
  EXPECT_NE(html.find("<td>ATE</td><td>450</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>RPE translation</td><td>419</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>RPE rotation</td><td>419</td>"), std::string::npos);
}

}  // namespace
}  // namespace stillslam
