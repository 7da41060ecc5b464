#pragma once
// A keyframe: a frame kept in the map, with its landmark observations, its place in the
// covisibility graph (keyframes sharing landmarks, weighted by how many) and in the spanning
// tree (each keyframe's parent is its strongest covisible at insertion), plus loop edges.
// Thread safety: guarded by the owning Map's mutex (see map.hpp).
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include "stillslam/map/by_id.hpp"
#include "stillslam/map/frame.hpp"

namespace stillslam {

class KeyFrame;
// Graph containers ordered by id, never by address: results must not depend on the allocator.
using KeyframeSet = std::set<KeyFrame*, ById<KeyFrame>>;
using KeyframeWeights = std::map<KeyFrame*, int, ById<KeyFrame>>;

class KeyFrame {
 public:
  KeyFrame(std::uint64_t id, const Frame& frame);

  [[nodiscard]] std::uint64_t id() const { return id_; }
  [[nodiscard]] std::uint64_t frame_id() const { return frame_id_; }
  [[nodiscard]] double timestamp() const { return timestamp_; }
  [[nodiscard]] const CameraRig& rig() const { return *rig_; }
  [[nodiscard]] const FeatureObservations& observations() const { return observations_; }
  [[nodiscard]] FeatureObservations& observations() { return observations_; }
  [[nodiscard]] const OrbFeatures& features() const { return observations_.features; }
  [[nodiscard]] std::size_t size() const { return observations_.size(); }
  // Its frame's dynamic-object masks: a dynamic keyframe keeps them (lightweight paper eq. 3).
  [[nodiscard]] const FrameSemantics& semantics() const { return semantics_; }
  // Its frame's lambda_p, lambda_l (Frame::term_weights), which its observations carry into BA.
  [[nodiscard]] const PointLineWeights& term_weights() const { return term_weights_; }

  [[nodiscard]] const SE3& pose() const { return pose_cw_; }  // T_camera_world
  [[nodiscard]] const SE3& pose_inverse() const { return pose_wc_; }
  [[nodiscard]] Eigen::Vector3d camera_centre() const { return pose_wc_.translation(); }
  void set_pose(const SE3& pose_cw);

  // --- landmarks -------------------------------------------------------------------------
  [[nodiscard]] MapPoint* landmark(std::size_t index) const { return landmarks_[index]; }
  [[nodiscard]] const std::vector<MapPoint*>& landmarks() const { return landmarks_; }
  void set_landmark(std::size_t index, MapPoint* point) { landmarks_[index] = point; }
  void erase_landmark(std::size_t index) { landmarks_[index] = nullptr; }
  void erase_landmark(const MapPoint* point);
  // Landmarks that are not bad and have at least `min_observations` keyframes.
  [[nodiscard]] int tracked_landmarks(int min_observations) const;
  [[nodiscard]] std::set<MapPoint*, ById<MapPoint>> landmark_set() const;

  // --- line landmarks (one per line segment of observations().lines) ----------------------
  [[nodiscard]] MapLine* line_landmark(std::size_t index) const { return line_landmarks_[index]; }
  [[nodiscard]] const std::vector<MapLine*>& line_landmarks() const { return line_landmarks_; }
  void set_line_landmark(std::size_t index, MapLine* line) { line_landmarks_[index] = line; }
  void erase_line_landmark(std::size_t index) { line_landmarks_[index] = nullptr; }

  // --- covisibility graph ------------------------------------------------------------------
  // Recomputes this keyframe's edges from its landmarks' observations (weight = shared
  // landmarks of both kinds, kept when >= 15, or the single best when none reaches it, as ORB-SLAM)
  // and updates the other side of each edge. On first call also attaches to the spanning tree.
  void update_connections();
  void add_connection(KeyFrame* other, int weight);
  void erase_connection(KeyFrame* other);
  [[nodiscard]] std::vector<KeyFrame*> covisibles() const { return ordered_covisibles_; }
  [[nodiscard]] std::vector<KeyFrame*> best_covisibles(std::size_t n) const;
  [[nodiscard]] std::vector<KeyFrame*> covisibles_with_weight_at_least(int weight) const;
  [[nodiscard]] int weight(const KeyFrame* other) const;
  [[nodiscard]] const KeyframeWeights& connections() const { return connections_; }

  // --- spanning tree and loop edges ----------------------------------------------------------
  [[nodiscard]] KeyFrame* parent() const { return parent_; }
  [[nodiscard]] const KeyframeSet& children() const { return children_; }
  void change_parent(KeyFrame* parent);
  // A keyframe read from a map file: its place in the spanning tree is the saved one, and
  // update_connections() must not attach it again.
  void restore_parent(KeyFrame* parent);
  void add_loop_edge(KeyFrame* other) { loop_edges_.insert(other); }
  [[nodiscard]] const KeyframeSet& loop_edges() const { return loop_edges_; }

  // --- life cycle ----------------------------------------------------------------------------
  // A map's first keyframe anchors it: it fixes the gauge in bundle adjustment and the pose
  // graph, joins no spanning tree and is never culled. The first keyframe ever (id 0) does so
  // from the start; the first of a map a later session started (map/atlas.hpp) is marked when
  // it is made and released when its map is merged into another.
  [[nodiscard]] bool anchors_map() const { return anchors_map_; }
  void set_anchors_map(bool anchors) { anchors_map_ = anchors; }
  [[nodiscard]] bool is_bad() const { return bad_; }
  // Removes the keyframe from the graph: its landmarks forget it, its children are re-parented
  // to the covisible keyframe linked most strongly to them (ORB-SLAM's SetBadFlag). Keyframes
  // that take part in a loop are not culled (caller's check). The object stays alive (the map
  // owns it) so raw pointers held elsewhere stay valid; they just see is_bad().
  void set_bad();
  // Pose relative to the parent, for the trajectory of frames that referenced a culled keyframe.
  [[nodiscard]] const SE3& pose_relative_to_parent() const { return pose_relative_to_parent_; }

  // Marks for algorithms that walk the graph (local BA window, fuse, loop queries).
  std::uint64_t local_ba_for_keyframe = 0;
  std::uint64_t fixed_ba_for_keyframe = 0;
  std::uint64_t fuse_target_for_keyframe = 0;
  std::uint64_t track_reference_for_frame = 0;
  bool not_erase = false;  // held by loop closing while it uses the keyframe

 private:
  void sort_connections();

  std::uint64_t id_;
  std::uint64_t frame_id_;
  FrameSemantics semantics_;
  PointLineWeights term_weights_;
  double timestamp_;
  std::shared_ptr<const CameraRig> rig_;
  FeatureObservations observations_;
  SE3 pose_cw_;
  SE3 pose_wc_;
  std::vector<MapPoint*> landmarks_;
  std::vector<MapLine*> line_landmarks_;

  KeyframeWeights connections_;
  std::vector<KeyFrame*> ordered_covisibles_;
  std::vector<int> ordered_weights_;
  bool attached_to_tree_ = false;
  KeyFrame* parent_ = nullptr;
  KeyframeSet children_;
  KeyframeSet loop_edges_;
  SE3 pose_relative_to_parent_;
  bool anchors_map_;
  bool bad_ = false;
};

}  // namespace stillslam
