#pragma once
// A small map built by hand for the map-file tests: four keyframes with keypoints (with and
// without depth, several octaves) and line segments, point and line landmarks observed by
// several keyframes, the covisibility graph, the spanning tree and one loop edge; plus a tiny
// vocabulary trained on its descriptors.
#include <memory>
#include <random>

#include "loop/synthetic_descriptors.hpp"
#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/map/map.hpp"
#include "stillslam/persistence/map_encoding.hpp"

namespace stillslam::test {

constexpr std::size_t kKeypointsPerKeyframe = 60;
constexpr std::size_t kSegmentsPerKeyframe = 3;

inline std::shared_ptr<const CameraRig> synthetic_rig() {
  auto rig = std::make_shared<CameraRig>();
  rig->camera = PinholeCamera(525.0, 525.0, 319.5, 239.5, 640, 480, {0.01, -0.02, 0.0, 0.0, 0.0});
  rig->bf = 40.0;
  return rig;
}

inline Frame synthetic_frame(std::uint64_t id, const std::shared_ptr<const CameraRig>& rig,
                             std::mt19937_64& random) {
  FeatureObservations observations;
  OrbFeatures& features = observations.features;
  std::uniform_real_distribution<float> u(20.0F, 600.0F);
  std::uniform_real_distribution<float> v(20.0F, 460.0F);
  for (std::size_t i = 0; i < kKeypointsPerKeyframe; ++i) {
    cv::KeyPoint keypoint(u(random), v(random), 31.0F, static_cast<float>(i), 0.5F,
                          static_cast<int>(i % 4));
    features.keypoints.push_back(keypoint);
    features.undistorted.push_back(keypoint.pt + cv::Point2f(0.25F, -0.25F));
    const bool has_depth = i % 5 != 0;
    observations.depth.push_back(has_depth ? 1.0F + static_cast<float>(i) * 0.03F : -1.0F);
    observations.u_right.push_back(has_depth ? keypoint.pt.x - 20.0F : -1.0F);
  }
  features.descriptors = random_descriptor_mat(static_cast<int>(kKeypointsPerKeyframe), random);
  std::vector<int> octaves;
  for (const auto& keypoint : features.keypoints) {
    octaves.push_back(keypoint.octave);
  }
  features.grid = FeatureGrid({0.0F, 640.0F, 0.0F, 480.0F}, features.undistorted, octaves);
  features.global_fast_threshold = 20.0;
  LineObservations& lines = observations.lines;
  lines.features.keylines.resize(kSegmentsPerKeyframe);
  for (std::size_t i = 0; i < kSegmentsPerKeyframe; ++i) {
    auto& keyline = lines.features.keylines[i];
    keyline = cv::line_descriptor::KeyLine();
    keyline.octave = 0;
    keyline.class_id = static_cast<int>(i);
    keyline.startPointX = 10.0F;
    keyline.endPointX = 300.0F;
    keyline.startPointY = keyline.endPointY = 50.0F + 40.0F * static_cast<float>(i);
    keyline.lineLength = 290.0F;
    keyline.numOfPixels = 290;
    lines.features.segments.push_back({{10.0, keyline.startPointY}, {300.0, keyline.startPointY}});
    lines.from_depth.push_back(
        i == 1 ? std::nullopt : std::optional(LineSegment3d{{-0.5, 0.1, 2.0}, {0.5, 0.1, 2.0}}));
  }
  lines.features.descriptors =
      random_descriptor_mat(static_cast<int>(kSegmentsPerKeyframe), random);
  Frame frame(10 * id + 3, 0.5 * static_cast<double>(id), rig, std::move(observations));
  frame.set_pose(
      SE3(Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * static_cast<double>(id),
                                               Eigen::Vector3d(0.2, 1.0, 0.1).normalized())),
          Eigen::Vector3d(0.1 * static_cast<double>(id), -0.05, 0.02)));
  return frame;
}

inline Vocabulary synthetic_vocabulary() {
  std::mt19937_64 random(99);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 8; ++i) {
    images.push_back(random_descriptor_mat(100, random));
  }
  VocabularySettings settings;
  settings.branching = 4;
  settings.depth = 3;
  return Vocabulary::train(images, settings);
}

// Builds the map into `map` (empty) with keyframes of `rig`; BoW vectors from `vocabulary`.
inline void build_synthetic_map(Map& map, const std::shared_ptr<const CameraRig>& rig,
                                const Vocabulary& vocabulary) {
  std::mt19937_64 random(7);
  std::vector<KeyFrame*> keyframes;
  for (std::uint64_t k = 0; k < 4; ++k) {
    Frame frame = synthetic_frame(k, rig, random);
    BowTransform bow =
        vocabulary.transform(frame.features().descriptors, Vocabulary::kDefaultLevelsUp);
    frame.observations().bow = std::move(bow.bow);
    frame.observations().feature_vector = std::move(bow.features);
    keyframes.push_back(map.create_keyframe(frame));
  }
  // Points: point p is seen by keyframes p % 4 and (p + 1) % 4 (and p + 2 for every third).
  for (std::size_t p = 0; p < 40; ++p) {
    KeyFrame* first = keyframes[p % 4];
    MapPoint* point = map.create_point(
        Eigen::Vector3d(0.01 * static_cast<double>(p), -0.3, 2.0 + 0.02 * static_cast<double>(p)),
        first, first->frame_id());
    const std::size_t index = p + 10;
    for (std::size_t j = 0; j < (p % 3 == 0 ? 3U : 2U); ++j) {
      KeyFrame* keyframe = keyframes[(p + j) % 4];
      point->add_observation(keyframe, index);
      keyframe->set_landmark(index, point);
    }
    point->compute_distinctive_descriptor();
    point->update_normal_and_depth();
    point->increase_visible(static_cast<int>(p));
    point->increase_found(static_cast<int>(p / 2));
  }
  for (std::size_t l = 0; l < 2; ++l) {
    MapLine* line = map.create_line(
        {{-0.5, 0.1 * static_cast<double>(l), 2.0}, {0.5, 0.1 * static_cast<double>(l), 2.2}},
        keyframes[l], keyframes[l]->frame_id());
    for (std::size_t j = 0; j < 2; ++j) {
      line->add_observation(keyframes[l + j], l);
      keyframes[l + j]->set_line_landmark(l, line);
    }
    line->compute_distinctive_descriptor();
  }
  for (KeyFrame* keyframe : keyframes) {
    keyframe->update_connections();
  }
  keyframes[3]->add_loop_edge(keyframes[0]);
  keyframes[0]->add_loop_edge(keyframes[3]);
}

inline MapIdentity synthetic_identity(const CameraRig& rig, const Vocabulary& vocabulary) {
  MapIdentity identity;
  identity.rig = rig;
  identity.vocabulary_sha256 = std::string(64, 'a');
  identity.vocabulary_words = vocabulary.word_count();
  return identity;
}

}  // namespace stillslam::test
