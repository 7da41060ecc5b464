#include "stillslam/enhance/motion_trust.hpp"

#include <algorithm>
#include <vector>

namespace stillslam {

MotionTrust::MotionTrust(const MotionTrustSettings& settings) : settings_(settings) {}

void MotionTrust::observe(std::optional<int> inliers) {
  if (inliers) {
    reports_inliers_ = true;
  }
  last_two_.push_back(inliers);
  if (last_two_.size() > 2) {
    last_two_.pop_front();
  }
  if (inliers) {
    recent_.push_back(*inliers);
    if (recent_.size() > static_cast<std::size_t>(settings_.history)) {
      recent_.pop_front();
    }
  }
}

bool MotionTrust::trusted() const {
  if (!reports_inliers_ || settings_.min_inlier_share <= 0.0) {
    return true;
  }
  if (last_two_.size() < 2 || !last_two_[0] || !last_two_[1]) {
    return false;
  }
  std::vector<int> sorted(recent_.begin(), recent_.end());
  const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  const double needed = settings_.min_inlier_share * *middle;
  return *last_two_[0] >= needed && *last_two_[1] >= needed;
}

}  // namespace stillslam
