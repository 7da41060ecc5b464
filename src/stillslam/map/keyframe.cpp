#include "stillslam/map/keyframe.hpp"

#include <algorithm>
#include <limits>

#include "stillslam/map/map_line.hpp"
#include "stillslam/map/map_point.hpp"

namespace stillslam {
namespace {
// ORB-SLAM keeps covisibility edges between keyframes sharing at least 15 landmarks.
constexpr int kMinCovisibilityWeight = 15;

// Adds one vote per landmark shared with each other keyframe; any landmark kind.
template <typename Landmark>
void count_shared(const KeyFrame* self, const std::vector<Landmark*>& landmarks,
                  KeyframeWeights& counts) {
  for (const Landmark* landmark : landmarks) {
    if (landmark == nullptr || landmark->is_bad()) {
      continue;
    }
    for (const auto& [other, index] : landmark->observations()) {
      if (other != self && !other->is_bad()) {
        ++counts[other];
      }
    }
  }
}

// The keyframe is gone: its landmarks (any kind) forget it.
template <typename Landmark>
void forget_keyframe(KeyFrame* self, std::vector<Landmark*>& landmarks) {
  for (Landmark*& landmark : landmarks) {
    if (landmark != nullptr) {
      landmark->erase_observation(self);
      landmark = nullptr;
    }
  }
}
}  // namespace

KeyFrame::KeyFrame(std::uint64_t id, const Frame& frame)
    : id_(id),
      frame_id_(frame.id()),
      semantics_(frame.semantics),
      term_weights_(frame.term_weights),
      timestamp_(frame.timestamp()),
      rig_(frame.rig_ptr()),
      observations_(frame.observations()),
      landmarks_(frame.landmarks),
      line_landmarks_(frame.line_landmarks),
      anchors_map_(id == 0) {
  set_pose(*frame.pose());
}

void KeyFrame::set_pose(const SE3& pose_cw) {
  pose_cw_ = pose_cw;
  pose_wc_ = pose_cw.inverse();
}

void KeyFrame::erase_landmark(const MapPoint* point) {
  if (const auto index = point->index_in(this)) {
    landmarks_[*index] = nullptr;
  }
}

int KeyFrame::tracked_landmarks(int min_observations) const {
  int count = 0;
  for (const MapPoint* point : landmarks_) {
    if (point != nullptr && !point->is_bad() && point->observation_count() >= min_observations) {
      ++count;
    }
  }
  return count;
}

std::set<MapPoint*, ById<MapPoint>> KeyFrame::landmark_set() const {
  std::set<MapPoint*, ById<MapPoint>> set;
  for (MapPoint* point : landmarks_) {
    if (point != nullptr && !point->is_bad()) {
      set.insert(point);
    }
  }
  return set;
}

void KeyFrame::update_connections() {
  KeyframeWeights counts;
  count_shared(this, landmarks_, counts);
  count_shared(this, line_landmarks_, counts);
  if (counts.empty()) {
    return;
  }
  KeyFrame* best = nullptr;
  int best_weight = 0;
  KeyframeWeights kept;
  for (const auto& [other, weight] : counts) {
    // Ties broken by the lower id so the graph does not depend on pointer order.
    if (weight > best_weight ||
        (weight == best_weight && best != nullptr && other->id() < best->id())) {
      best = other;
      best_weight = weight;
    }
    if (weight >= kMinCovisibilityWeight) {
      kept[other] = weight;
      other->add_connection(this, weight);
    }
  }
  if (kept.empty()) {
    kept[best] = best_weight;
    best->add_connection(this, best_weight);
  }
  connections_ = std::move(kept);
  sort_connections();

  if (!attached_to_tree_ && !anchors_map_) {
    // The strongest covisible at insertion becomes the parent in the spanning tree.
    change_parent(ordered_covisibles_.front());
    attached_to_tree_ = true;
  }
}

void KeyFrame::add_connection(KeyFrame* other, int weight) {
  connections_[other] = weight;
  sort_connections();
}

void KeyFrame::erase_connection(KeyFrame* other) {
  if (connections_.erase(other) > 0) {
    sort_connections();
  }
}

void KeyFrame::sort_connections() {
  std::vector<std::pair<int, KeyFrame*>> by_weight;
  by_weight.reserve(connections_.size());
  for (const auto& [other, weight] : connections_) {
    by_weight.emplace_back(weight, other);
  }
  std::sort(by_weight.begin(), by_weight.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second->id() < b.second->id();
  });
  ordered_covisibles_.clear();
  ordered_weights_.clear();
  for (const auto& [weight, other] : by_weight) {
    ordered_covisibles_.push_back(other);
    ordered_weights_.push_back(weight);
  }
}

std::vector<KeyFrame*> KeyFrame::best_covisibles(std::size_t n) const {
  const auto count = std::min(n, ordered_covisibles_.size());
  return {ordered_covisibles_.begin(), ordered_covisibles_.begin() + static_cast<long>(count)};
}

std::vector<KeyFrame*> KeyFrame::covisibles_with_weight_at_least(int weight) const {
  std::vector<KeyFrame*> result;
  for (std::size_t i = 0; i < ordered_covisibles_.size() && ordered_weights_[i] >= weight; ++i) {
    result.push_back(ordered_covisibles_[i]);
  }
  return result;
}

int KeyFrame::weight(const KeyFrame* other) const {
  const auto it = connections_.find(const_cast<KeyFrame*>(other));
  return it == connections_.end() ? 0 : it->second;
}

void KeyFrame::change_parent(KeyFrame* parent) {
  if (parent_ != nullptr) {
    parent_->children_.erase(this);
  }
  parent_ = parent;
  if (parent_ != nullptr) {
    parent_->children_.insert(this);
  }
}

void KeyFrame::restore_parent(KeyFrame* parent) {
  change_parent(parent);
  attached_to_tree_ = true;
}

void KeyFrame::set_bad() {
  if (anchors_map_ || bad_) {
    return;  // the origin anchors the map
  }
  for (auto& [other, weight] : connections_) {
    other->erase_connection(this);
  }
  forget_keyframe(this, landmarks_);
  forget_keyframe(this, line_landmarks_);
  connections_.clear();
  ordered_covisibles_.clear();
  ordered_weights_.clear();

  // Re-parent each child to the candidate (our parent or an already re-parented child) it is
  // most covisible with, repeatedly, as ORB-SLAM's SetBadFlag does.
  KeyframeSet parent_candidates;
  if (parent_ != nullptr) {
    parent_candidates.insert(parent_);
  }
  KeyframeSet orphans = children_;
  while (!orphans.empty()) {
    KeyFrame* best_child = nullptr;
    KeyFrame* best_parent = nullptr;
    int best_weight = -1;
    for (KeyFrame* child : orphans) {
      if (child->is_bad()) {
        continue;
      }
      for (KeyFrame* candidate : parent_candidates) {
        const int w = child->weight(candidate);
        if (w > best_weight) {
          best_weight = w;
          best_child = child;
          best_parent = candidate;
        }
      }
    }
    if (best_child == nullptr || best_weight <= 0) {
      break;
    }
    best_child->change_parent(best_parent);
    parent_candidates.insert(best_child);
    orphans.erase(best_child);
  }
  for (KeyFrame* child : orphans) {
    child->change_parent(parent_);  // no covisibility left: fall back to our parent
  }
  if (parent_ != nullptr) {
    pose_relative_to_parent_ = pose_cw_ * parent_->pose_inverse();
    parent_->children_.erase(this);
  }
  children_.clear();
  bad_ = true;
}

}  // namespace stillslam
