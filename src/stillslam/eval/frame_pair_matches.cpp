#include "stillslam/eval/frame_pair_matches.hpp"

#include <map>
#include <optional>
#include <string>

#include "stillslam/camera/depth_registration.hpp"
#include "stillslam/features/orb_matcher.hpp"
#include "stillslam/tracking/frame_builder.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {

std::vector<FramePairMatches> match_frame_pairs(const RgbdDataset& dataset,
                                                const RgbdImageExpectations& expect,
                                                std::shared_ptr<const CameraRig> rig,
                                                const OrbExtractorSettings& orb,
                                                const FramePairSampling& sampling) {
  if (sampling.gap == 0 || sampling.step == 0) {
    throw Error("frame pairs need a gap and a step of at least 1 frame");
  }
  if (dataset.size() <= sampling.gap) {
    throw Error(dataset.root(), "has " + std::to_string(dataset.size()) +
                                    " frames, too few for pairs " + std::to_string(sampling.gap) +
                                    " frames apart");
  }
  const FrameBuilder builder(rig, orb);
  std::optional<DepthRegistration> registration;
  if (rig->depth_camera) {
    registration.emplace(*rig->depth_camera, rig->camera);
  }
  // Built frames by index; a frame is the second of one pair and the first of a later one.
  std::map<std::size_t, Frame> frames;
  const auto frame_at = [&](std::size_t index) -> const Frame& {
    if (const auto it = frames.find(index); it != frames.end()) {
      return it->second;
    }
    RgbdFrame image = dataset.load(index, expect);
    if (registration) {
      image.depth = registration->register_to_colour(image.depth);
    }
    return frames.emplace(index, builder.build(index, image)).first->second;
  };

  std::vector<FramePairMatches> pairs;
  for (std::size_t first = 0; first + sampling.gap < dataset.size(); first += sampling.step) {
    frames.erase(frames.begin(), frames.lower_bound(first));
    const Frame& a = frame_at(first);
    const Frame& b = frame_at(first + sampling.gap);
    FramePairMatches pair;
    pair.first_timestamp = a.timestamp();
    pair.second_timestamp = b.timestamp();
    for (const cv::DMatch& match : match_brute_force(a.features(), b.features())) {
      const auto i = static_cast<std::size_t>(match.queryIdx);
      const auto j = static_cast<std::size_t>(match.trainIdx);
      if (!a.observations().has_depth(i)) {
        continue;
      }
      const cv::Point2f& pixel_a = a.features().undistorted[i];
      const cv::Point2f& pixel_b = b.features().undistorted[j];
      pair.matches.push_back({rig->camera.unproject(Eigen::Vector2d(pixel_a.x, pixel_a.y),
                                                    static_cast<double>(a.observations().depth[i])),
                              Eigen::Vector2d(pixel_b.x, pixel_b.y)});
    }
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

}  // namespace stillslam
