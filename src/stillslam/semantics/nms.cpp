#include "stillslam/semantics/nms.hpp"

#include <algorithm>
#include <map>
#include <opencv2/dnn.hpp>

namespace stillslam {

std::vector<Candidate> suppress_non_maxima(std::vector<Candidate> candidates, float iou_threshold,
                                           int max_detections) {
  std::map<int, std::vector<int>> by_class;
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
    by_class[candidates[static_cast<size_t>(i)].class_id].push_back(i);
  }
  std::vector<Candidate> kept;
  for (const auto& [class_id, members] : by_class) {
    std::vector<cv::Rect2d> boxes;
    std::vector<float> scores;
    boxes.reserve(members.size());
    scores.reserve(members.size());
    for (const int index : members) {
      const Candidate& candidate = candidates[static_cast<size_t>(index)];
      boxes.emplace_back(candidate.box.x, candidate.box.y, candidate.box.width,
                         candidate.box.height);
      scores.push_back(candidate.score);
    }
    std::vector<int> survivors;
    // Candidates were already thresholded by score; 0 keeps every one of them for the IoU test.
    cv::dnn::NMSBoxes(boxes, scores, 0.0f, iou_threshold, survivors);
    for (const int survivor : survivors) {
      kept.push_back(
          std::move(candidates[static_cast<size_t>(members[static_cast<size_t>(survivor)])]));
    }
  }
  std::stable_sort(kept.begin(), kept.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  if (max_detections > 0 && static_cast<int>(kept.size()) > max_detections) {
    kept.resize(static_cast<size_t>(max_detections));
  }
  return kept;
}

}  // namespace stillslam
