#pragma once
// The machine-readable summary of an evaluation, as `stillslam eval --json` writes it:
// {"ate": {"pairs","rmse","mean","median","std","min","max"},
//  "rpe": {"delta","unit","pairs","translation": {rmse..max}, "rotation": {rmse..max}}}
// with metres for ATE and RPE translation, degrees for RPE rotation, unit "s" or "f".
#include <nlohmann/json.hpp>

#include "stillslam/eval/ate.hpp"
#include "stillslam/eval/rpe.hpp"

namespace stillslam {

nlohmann::json to_json(const AteResult& ate, const RpeResult& rpe);

}  // namespace stillslam
