#pragma once
// What every landmark kind (MapPoint, MapLine) keeps the same way: its id, the keyframes that
// observe it and with which feature, its reference keyframe, its most representative descriptor,
// the visibility statistics tracking feeds and the bad flag. The kinds add their geometry and
// how an observation counts. Thread safety: the owning Map's mutex (the statistics are atomic).
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/map/by_id.hpp"
#include "stillslam/map/landmark_visibility.hpp"

namespace stillslam {

class KeyFrame;

// Ordered by keyframe id, so every walk over a landmark's observations is reproducible.
using KeyframeObservations = std::map<KeyFrame*, std::size_t, ById<KeyFrame>>;

class Landmark : public LandmarkVisibility {
 public:
  [[nodiscard]] std::uint64_t id() const { return id_; }

  // Keyframe -> index of the feature (keypoint or segment) it observes this landmark with.
  [[nodiscard]] const KeyframeObservations& observations() const { return observations_; }
  [[nodiscard]] bool is_observed_by(const KeyFrame* keyframe) const;
  [[nodiscard]] std::optional<std::size_t> index_in(const KeyFrame* keyframe) const;
  [[nodiscard]] KeyFrame* reference_keyframe() const { return reference_; }

  [[nodiscard]] const cv::Mat& descriptor() const { return descriptor_; }  // 1 x 32 CV_8U
  // For landmarks that have no keyframe observation yet (a frame's temporary depth landmarks).
  void set_descriptor(const cv::Mat& descriptor) { descriptor_ = descriptor.clone(); }

  [[nodiscard]] bool is_bad() const { return bad_; }
  [[nodiscard]] std::uint64_t first_keyframe_id() const { return first_keyframe_id_; }
  // A landmark read from a map file: its first keyframe may be gone (culled) by now.
  void restore_first_keyframe_id(std::uint64_t id) { first_keyframe_id_ = id; }
  [[nodiscard]] std::uint64_t created_in_frame() const { return created_in_frame_; }

  // Marks for algorithms that walk the map.
  std::uint64_t track_reference_for_frame = 0;
  std::uint64_t last_frame_seen = 0;
  std::uint64_t local_ba_for_keyframe = 0;

 protected:
  Landmark(std::uint64_t id, KeyFrame* reference, std::uint64_t created_in_frame);

  // False when the keyframe observes this landmark already (the first observation stays).
  bool insert_observation(KeyFrame* keyframe, std::size_t index);
  // The index the keyframe had, nullopt when it had none; the reference moves to the first
  // remaining observer.
  std::optional<std::size_t> remove_observation(KeyFrame* keyframe);
  // The observed descriptors' most representative (distinctive_descriptor.hpp); `descriptors`
  // empty leaves the descriptor as it is.
  void choose_descriptor(const std::vector<const std::uint8_t*>& descriptors);

  KeyframeObservations observations_;
  bool bad_ = false;

 private:
  std::uint64_t id_;
  KeyFrame* reference_;
  std::uint64_t first_keyframe_id_;
  std::uint64_t created_in_frame_;
  cv::Mat descriptor_;
};

}  // namespace stillslam
