#include "stillslam/system/run_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace stillslam {
namespace {

double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto lower = static_cast<std::size_t>(std::floor(position));
  const auto upper = std::min(lower + 1, sorted.size() - 1);
  const double fraction = position - static_cast<double>(lower);
  return sorted[lower] + fraction * (sorted[upper] - sorted[lower]);
}

nlohmann::json to_json(const TimingSummary& summary) {
  return {{"count", summary.count},
          {"mean", summary.mean},
          {"median", summary.median},
          {"p95", summary.p95},
          {"max", summary.max}};
}

}  // namespace

TimingSummary summarise(std::vector<double> values) {
  TimingSummary summary;
  if (values.empty()) {
    return summary;
  }
  std::sort(values.begin(), values.end());
  summary.count = values.size();
  summary.mean =
      std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  summary.median = quantile_of_sorted(values, 0.5);
  summary.p95 = quantile_of_sorted(values, 0.95);
  summary.max = values.back();
  return summary;
}

std::size_t RunStatistics::count(TrackingState state) const {
  return static_cast<std::size_t>(std::count_if(
      frames_.begin(), frames_.end(), [state](const FrameRecord& r) { return r.state == state; }));
}

std::map<std::string, TimingSummary> RunStatistics::stage_summaries() const {
  std::map<std::string, std::vector<double>> by_stage;
  for (const auto& frame : frames_) {
    for (const auto& stage : frame.stage_times) {
      by_stage[stage.stage].push_back(stage.ms);
    }
  }
  std::map<std::string, TimingSummary> summaries;
  for (auto& [stage, values] : by_stage) {
    summaries[stage] = summarise(std::move(values));
  }
  return summaries;
}

namespace {

nlohmann::json to_json(const KeypointConfusion& confusion) {
  nlohmann::json json = {{"true_positive", confusion.true_positive},
                         {"false_positive", confusion.false_positive},
                         {"false_negative", confusion.false_negative},
                         {"true_negative", confusion.true_negative},
                         {"precision", nullptr},
                         {"recall", nullptr}};
  if (const auto precision = confusion.precision()) {
    json["precision"] = *precision;
  }
  if (const auto recall = confusion.recall()) {
    json["recall"] = *recall;
  }
  return json;
}

nlohmann::json to_json(const KeypointErrors& errors) {
  return {{"false_positive",
           {{"at_feet", errors.at_feet},
            {"rim_3px", errors.rim_3px},
            {"rim_10px", errors.rim_10px},
            {"rim_30px", errors.rim_30px},
            {"farther", errors.farther}}},
          {"false_negative",
           {{"undetected", errors.undetected},
            {"outside_box", errors.outside_box},
            {"outside_mask", errors.outside_mask},
            {"judged_static", errors.judged_static},
            {"inside_mask", errors.inside_mask}}}};
}

}  // namespace

nlohmann::json stage_times_json(const std::vector<StageTime>& stage_times) {
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& stage : stage_times) {
    timings[stage.stage] = stage.ms;
  }
  return timings;
}

nlohmann::json frame_record_json(const FrameRecord& frame) {
  nlohmann::json entry = {{"index", frame.index},
                          {"timestamp", frame.timestamp},
                          {"state", to_string(frame.state)},
                          {"keyframe", frame.is_keyframe},
                          {"features", frame.features},
                          {"timings_ms", stage_times_json(frame.stage_times)}};
  if (frame.inliers) {
    entry["inliers"] = *frame.inliers;
  }
  if (frame.enhancement) {
    entry["enhance"] = {{"blur", frame.enhancement->blur},
                        {"blur_horizontal", frame.enhancement->blur_horizontal},
                        {"blur_vertical", frame.enhancement->blur_vertical},
                        {"enhanced", frame.enhancement->enhanced},
                        {"kernel_px", frame.enhancement->kernel_px}};
  }
  if (frame.rejected_keypoints) {
    entry["dynamics"] = {{"rejected_keypoints", *frame.rejected_keypoints},
                         {"regions", frame.regions},
                         {"dynamic_frame", frame.dynamic_frame}};
    if (frame.confusion) {
      entry["dynamics"]["confusion"] = to_json(*frame.confusion);
    }
    if (frame.errors) {
      entry["dynamics"]["errors"] = to_json(*frame.errors);
    }
  }
  if (frame.lines) {
    entry["lines"] = {{"extracted", frame.lines->extracted},
                      {"matched", frame.lines->matched},
                      {"inliers", frame.lines->inliers}};
  }
  return entry;
}

nlohmann::json RunStatistics::frames_json() const {
  auto frames = nlohmann::json::array();
  for (const auto& frame : frames_) {
    frames.push_back(frame_record_json(frame));
  }
  return frames;
}

nlohmann::json RunStatistics::skipped_json() const {
  auto skipped = nlohmann::json::array();
  for (const auto& frame : skipped_) {
    skipped.push_back({{"index", frame.index},
                       {"timestamp", frame.timestamp},
                       {"file", frame.file.string()},
                       {"problem", frame.problem}});
  }
  return skipped;
}

nlohmann::json RunStatistics::dynamics_json() const {
  KeypointConfusion total;
  KeypointErrors errors;
  bool scored = false;
  long rejected = 0;
  long dynamic_frames = 0;
  bool any = false;
  for (const auto& frame : frames_) {
    if (!frame.rejected_keypoints) {
      continue;
    }
    any = true;
    rejected += *frame.rejected_keypoints;
    dynamic_frames += frame.dynamic_frame ? 1 : 0;
    if (frame.confusion) {
      total += *frame.confusion;
      scored = true;
    }
    if (frame.errors) {
      errors += *frame.errors;
    }
  }
  if (!any) {
    return nullptr;
  }
  nlohmann::json summary = {{"rejected_keypoints", rejected}, {"dynamic_frames", dynamic_frames}};
  if (scored) {
    summary["ground_truth"] = to_json(total);
    summary["ground_truth"]["errors"] = to_json(errors);
  }
  return summary;
}

nlohmann::json RunStatistics::enhancement_json() const {
  std::vector<double> blur;
  long enhanced = 0;
  for (const auto& frame : frames_) {
    if (frame.enhancement) {
      blur.push_back(frame.enhancement->blur);
      enhanced += frame.enhancement->enhanced ? 1 : 0;
    }
  }
  if (blur.empty()) {
    return nullptr;
  }
  return {{"frames_enhanced", enhanced}, {"blur", to_json(summarise(std::move(blur)))}};
}

nlohmann::json RunStatistics::inliers_json() const {
  std::vector<double> inliers;
  for (const auto& frame : frames_) {
    if (frame.inliers && frame.state == TrackingState::ok) {
      inliers.push_back(*frame.inliers);
    }
  }
  if (inliers.empty()) {
    return nullptr;
  }
  const double fewest = *std::min_element(inliers.begin(), inliers.end());
  const TimingSummary summary = summarise(std::move(inliers));
  return {{"frames", summary.count},
          {"mean", summary.mean},
          {"median", summary.median},
          {"min", fewest}};
}

nlohmann::json RunStatistics::summary_json() const {
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [stage, summary] : stage_summaries()) {
    stages[stage] = to_json(summary);
  }
  const double fps =
      wall_seconds_ > 0.0 ? static_cast<double>(frames_.size()) / wall_seconds_ : 0.0;
  return {{"frames", frames_.size()},
          {"tracked", count(TrackingState::ok)},
          {"lost", count(TrackingState::lost)},
          {"not_initialised", count(TrackingState::not_initialised)},
          {"dropped", dropped_frames_},
          {"skipped", skipped_.size()},
          {"interrupted", interrupted_},
          {"wall_s", wall_seconds_},
          {"fps", fps},
          {"stage_ms", stages},
          {"inliers", inliers_json()},
          {"dynamics", dynamics_json()},
          {"enhance", enhancement_json()}};
}

}  // namespace stillslam
