#include "stillslam/dynamics/dynamics_settings.hpp"

#include <array>
#include <utility>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr std::array<std::pair<DynamicStrategy, std::string_view>, 6> kStrategies{{
    {DynamicStrategy::none, "none"},
    {DynamicStrategy::yolov7_epipolar, "yolov7_epipolar"},
    {DynamicStrategy::ypl, "ypl"},
    {DynamicStrategy::mobility, "mobility"},
    {DynamicStrategy::combined, "combined"},
    {DynamicStrategy::ground_truth, "ground_truth"},
}};

}  // namespace

std::string_view to_string(DynamicStrategy strategy) {
  for (const auto& [value, name] : kStrategies) {
    if (value == strategy) {
      return name;
    }
  }
  return "unknown";
}

DynamicStrategy parse_dynamic_strategy(std::string_view name) {
  for (const auto& [value, text] : kStrategies) {
    if (text == name) {
      return value;
    }
  }
  throw Error("unknown dynamic strategy '" + std::string(name) +
              "': use none, yolov7_epipolar, ypl, mobility, combined or ground_truth");
}

}  // namespace stillslam
