#include "stillslam/map/frame.hpp"

#include <algorithm>

namespace stillslam {

Frame::Frame(std::uint64_t id, double timestamp, std::shared_ptr<const CameraRig> rig,
             FeatureObservations observations)
    : landmarks(observations.size(), nullptr),
      outliers(observations.size(), false),
      line_landmarks(observations.lines.size(), nullptr),
      line_outliers(observations.lines.size(), false),
      id_(id),
      timestamp_(timestamp),
      rig_(std::move(rig)),
      observations_(std::move(observations)) {}

std::size_t Frame::matched_landmarks() const {
  return static_cast<std::size_t>(std::count_if(landmarks.begin(), landmarks.end(),
                                                [](const MapPoint* p) { return p != nullptr; }));
}

std::size_t Frame::matched_lines() const {
  return static_cast<std::size_t>(std::count_if(line_landmarks.begin(), line_landmarks.end(),
                                                [](const MapLine* l) { return l != nullptr; }));
}

void Frame::clear_landmarks() {
  std::fill(landmarks.begin(), landmarks.end(), nullptr);
  std::fill(outliers.begin(), outliers.end(), false);
  std::fill(line_landmarks.begin(), line_landmarks.end(), nullptr);
  std::fill(line_outliers.begin(), line_outliers.end(), false);
}

}  // namespace stillslam
