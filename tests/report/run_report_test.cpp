// The run report: the line-features section appears exactly when the run's stats.json has
// per-frame line counts.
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

}  // namespace
}  // namespace stillslam
