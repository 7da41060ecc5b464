#include "stillslam/eval/evaluation_json.hpp"

#include <gtest/gtest.h>

namespace stillslam {
namespace {

ErrorStatistics statistics(std::size_t pairs, double base) {
  // Binary fractions, so the expected literals below are exact.
  return {pairs, base + 0.125, base + 0.25, base + 0.375, base + 0.5, base + 0.625, base + 0.75};
}

TEST(EvaluationJson, HasExactlyTheDocumentedSchema) {
  AteResult ate;
  ate.statistics = statistics(431, 0.0);
  RpeResult rpe;
  rpe.options.delta = 2.0;
  rpe.options.unit = DeltaUnit::frames;
  rpe.translation = statistics(400, 1.0);
  rpe.rotation_degrees = statistics(400, 2.0);

  const nlohmann::json json = to_json(ate, rpe);
  const nlohmann::json expected = {{"ate",
                                    {{"pairs", 431},
                                     {"alignment", "se3"},
                                     {"scale", 1.0},
                                     {"rmse", 0.125},
                                     {"mean", 0.25},
                                     {"median", 0.375},
                                     {"std", 0.5},
                                     {"min", 0.625},
                                     {"max", 0.75}}},
                                   {"rpe",
                                    {{"delta", 2.0},
                                     {"unit", "f"},
                                     {"pairs", 400},
                                     {"translation",
                                      {{"rmse", 1.125},
                                       {"mean", 1.25},
                                       {"median", 1.375},
                                       {"std", 1.5},
                                       {"min", 1.625},
                                       {"max", 1.75}}},
                                     {"rotation",
                                      {{"rmse", 2.125},
                                       {"mean", 2.25},
                                       {"median", 2.375},
                                       {"std", 2.5},
                                       {"min", 2.625},
                                       {"max", 2.75}}}}}};
  EXPECT_EQ(json, expected) << json.dump(2);
  EXPECT_EQ(to_json(ate, RpeResult{}).at("rpe").at("unit"), "s");
}

}  // namespace
}  // namespace stillslam
