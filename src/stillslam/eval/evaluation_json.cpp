#include "stillslam/eval/evaluation_json.hpp"

#include <string>

namespace stillslam {
namespace {

nlohmann::json figures(const ErrorStatistics& statistics) {
  return {{"rmse", statistics.rmse}, {"mean", statistics.mean}, {"median", statistics.median},
          {"std", statistics.std},   {"min", statistics.min},   {"max", statistics.max}};
}

}  // namespace

nlohmann::json to_json(const AteResult& ate, const RpeResult& rpe) {
  nlohmann::json ate_json = figures(ate.statistics);
  ate_json["pairs"] = ate.statistics.pairs;
  // How the estimate was aligned, and the scale a Sim(3) alignment found (1 otherwise).
  ate_json["alignment"] = std::string(alignment_name(ate.options.alignment));
  ate_json["scale"] = ate.alignment.scale();
  return {{"ate", ate_json},
          {"rpe",
           {{"delta", rpe.options.delta},
            {"unit", std::string(delta_unit_name(rpe.options.unit))},
            {"pairs", rpe.translation.pairs},
            {"translation", figures(rpe.translation)},
            {"rotation", figures(rpe.rotation_degrees)}}}};
}

}  // namespace stillslam
