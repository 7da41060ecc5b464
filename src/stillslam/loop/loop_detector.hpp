#pragma once
// Loop candidate detection (ORB-SLAM2's DetectLoop): keyframes that look like the new one more
// than its own neighbours do, and that keep doing so for several consecutive keyframes
// (consistency of covisibility groups), so one look-alike view does not close a loop.
#include <set>
#include <vector>

#include "stillslam/loop/keyframe_database.hpp"
#include "stillslam/loop/loop_settings.hpp"
#include "stillslam/map/by_id.hpp"

namespace stillslam {

class LoopDetector {
 public:
  explicit LoopDetector(const LoopSettings& settings) : settings_(settings) {}

  // The caller holds the map's read lock.
  std::vector<KeyFrame*> detect(const KeyFrame& keyframe, const KeyframeDatabase& database);

 private:
  struct ConsistentGroup {
    std::set<KeyFrame*, ById<KeyFrame>> keyframes;
    int consistency = 0;
  };

  const LoopSettings& settings_;
  std::vector<ConsistentGroup> groups_;
};

}  // namespace stillslam
