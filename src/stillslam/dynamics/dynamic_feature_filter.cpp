#include "stillslam/dynamics/dynamic_feature_filter.hpp"

#include <algorithm>

#include "stillslam/dynamics/mobility_threshold.hpp"
#include "stillslam/dynamics/region_state.hpp"

namespace stillslam {
namespace {

bool is_dynamic_class(const SemanticRegion& region) {
  return region.motion.category == MotionCategory::dynamic;
}

bool is_potential_class(const SemanticRegion& region) {
  return region.motion.category == MotionCategory::potentially_dynamic;
}

// Which keypoints lie in which region, by box and by mask, computed once per frame.
struct Membership {
  std::vector<std::vector<bool>> in_box;   // [region][keypoint]
  std::vector<std::vector<bool>> in_mask;  // [region][keypoint]
  std::vector<bool> in_movable_box;        // [keypoint]
  std::vector<bool> in_dynamic_mask;       // [keypoint]: in the mask of a dynamic class

  Membership(const OrbFeatures& features, const std::vector<SemanticRegion>& regions,
             int mask_margin, const cv::Mat& depth, double behind_sigmas)
      : in_box(regions.size()),
        in_mask(regions.size()),
        in_movable_box(features.size(), false),
        in_dynamic_mask(features.size(), false) {
    for (std::size_t r = 0; r < regions.size(); ++r) {
      in_box[r].assign(features.size(), false);
      in_mask[r].assign(features.size(), false);
      for (std::size_t i = 0; i < features.size(); ++i) {
        const cv::Point2f pixel = features.keypoints[i].pt;
        if (regions[r].in_box(pixel)) {
          in_box[r][i] = true;
          // Within the margin but on the background behind the outline: not the object.
          in_mask[r][i] = regions[r].in_mask(pixel) ||
                          (regions[r].near_mask(pixel, mask_margin) &&
                           !regions[r].behind_mask(pixel, mask_margin, depth, behind_sigmas));
          in_movable_box[i] = in_movable_box[i] || regions[r].is_movable();
          in_dynamic_mask[i] =
              in_dynamic_mask[i] || (in_mask[r][i] && is_dynamic_class(regions[r]));
        }
      }
    }
  }
};

}  // namespace

int DynamicClassification::dynamic_count() const {
  return static_cast<int>(std::count(dynamic.begin(), dynamic.end(), true));
}

DynamicFeatureFilter::DynamicFeatureFilter(DynamicsSettings settings, PinholeCamera camera)
    : settings_(std::move(settings)), epipolar_(settings_.epipolar, std::move(camera)) {}

DynamicClassification DynamicFeatureFilter::classify(const cv::Mat& grey,
                                                     const OrbFeatures& features,
                                                     const std::vector<SemanticRegion>& regions,
                                                     const cv::Mat& depth) {
  const std::size_t n = features.size();
  DynamicClassification result;
  result.dynamic.assign(n, false);
  result.region_moving.assign(regions.size(), false);
  const DynamicStrategy strategy = settings_.strategy;
  if (strategy == DynamicStrategy::none) {
    return result;
  }
  const Membership membership(features, regions, settings_.mask_margin_px, depth,
                              settings_.margin_behind_sigmas);
  if (strategy == DynamicStrategy::ground_truth) {
    // The masks are the truth: every object moves, every keypoint on one is dynamic.
    result.dynamic_frame = !regions.empty();
    for (std::size_t r = 0; r < regions.size(); ++r) {
      result.region_moving[r] = true;
      for (std::size_t i = 0; i < n; ++i) {
        result.dynamic[i] = result.dynamic[i] || membership.in_mask[r][i];
      }
    }
    return result;
  }

  // The mobility of each keypoint's mask (0 outside every mask): eq. 3 for every strategy.
  std::vector<double> mask_mobility(n, 0.0);
  for (std::size_t r = 0; r < regions.size(); ++r) {
    for (std::size_t i = 0; i < n; ++i) {
      if (membership.in_mask[r][i]) {
        mask_mobility[i] = std::max(mask_mobility[i], regions[r].motion.mobility);
      }
    }
  }
  result.dynamic_frame = is_dynamic_frame(mask_mobility, settings_.mobility);

  // combined leaves out of a potentially dynamic region the keypoints on a person in front of
  // it: they move with the person, whom his own mask rejects, and would make a still chair he
  // walks past "moving" (on the dynaug close composite most of the false positives farther
  // than 30 px from any person were such chairs and tables). ypl counts them, as its paper;
  // combined too unless Dynamics.regionOwnPoints is set.
  const bool own_points_only = strategy == DynamicStrategy::combined && settings_.region_own_points;
  const auto own_point = [&](std::size_t r, std::size_t i) {
    return membership.in_mask[r][i] && !(own_points_only && membership.in_dynamic_mask[i]);
  };
  EpipolarEvidence evidence;
  const bool uses_epipolar = strategy != DynamicStrategy::mobility;
  if (uses_epipolar) {
    std::vector<bool> reference(n);
    for (std::size_t i = 0; i < n; ++i) {
      reference[i] = !membership.in_movable_box[i];
    }
    // combined asks the epipolar test about potentially dynamic regions only, and of those
    // only about the points eq. 4 counts, the ones in the region's mask: the test's cost is
    // its points (Lucas-Kanade there and back), and the rest of the box would not change a
    // decision. Nor would a region with fewer points in its mask than eq. 4 needs: its state
    // stays unknown however many of them the test measures.
    std::vector<bool> judged = membership.in_movable_box;
    if (strategy == DynamicStrategy::combined) {
      std::fill(judged.begin(), judged.end(), false);
      for (std::size_t r = 0; r < regions.size(); ++r) {
        std::vector<bool> own(n);
        for (std::size_t i = 0; i < n; ++i) {
          own[i] = own_point(r, i);
        }
        if (!is_potential_class(regions[r]) ||
            std::count(own.begin(), own.end(), true) < settings_.region_state.min_points) {
          continue;
        }
        for (std::size_t i = 0; i < n; ++i) {
          judged[i] = judged[i] || own[i];
        }
      }
    }
    evidence = epipolar_.measure(grey, features, reference, judged);
  }
  const double epsilon = settings_.epipolar.threshold_px;
  std::vector<bool> outlier(n, false);
  for (std::size_t i = 0; uses_epipolar && i < n; ++i) {
    if (evidence.measured(i)) {
      // A keypoint found at pyramid level l is located to about scale^l pixels (ORB-SLAM's
      // per-level sigma), so ε is measured in its level's pixels.
      const int octave = features.keypoints[i].octave;
      const double level_scale = octave > 0 && octave < features.pyramid.levels()
                                     ? features.pyramid.scales()[octave]
                                     : 1.0;
      outlier[i] = evidence.distance[i] > epsilon * level_scale;
    }
  }
  // Eq. 4 over the keypoints of a potentially dynamic region (its mask; the box without one).
  auto judge_potential_region = [&](std::size_t r) {
    int points = 0;
    int outliers = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (own_point(r, i) && evidence.measured(i)) {
        ++points;
        outliers += outlier[i] ? 1 : 0;
      }
    }
    return potential_region_state(outliers, points, settings_.region_state) == RegionState::moving;
  };

  switch (strategy) {
    case DynamicStrategy::none:
    case DynamicStrategy::ground_truth:  // decided above
      break;
    case DynamicStrategy::yolov7_epipolar:
      for (std::size_t r = 0; r < regions.size(); ++r) {
        result.region_moving[r] = is_dynamic_class(regions[r]);
      }
      for (std::size_t i = 0; i < n; ++i) {
        bool in_dynamic_box = false;
        for (std::size_t r = 0; r < regions.size(); ++r) {
          in_dynamic_box =
              in_dynamic_box || (membership.in_box[r][i] && is_dynamic_class(regions[r]));
        }
        result.dynamic[i] = membership.in_movable_box[i] &&
                            (outlier[i] || (in_dynamic_box && !evidence.measured(i)));
      }
      break;
    case DynamicStrategy::ypl:
      for (std::size_t r = 0; r < regions.size(); ++r) {
        if (is_dynamic_class(regions[r])) {
          result.region_moving[r] = true;
          for (std::size_t i = 0; i < n; ++i) {
            if (membership.in_box[r][i] && (outlier[i] || !evidence.measured(i))) {
              result.dynamic[i] = true;
            }
          }
        } else if (is_potential_class(regions[r]) && judge_potential_region(r)) {
          result.region_moving[r] = true;
          for (std::size_t i = 0; i < n; ++i) {
            result.dynamic[i] = result.dynamic[i] || membership.in_box[r][i];
          }
        }
      }
      break;
    case DynamicStrategy::mobility: {
      const MobilityDecision decision = decide_by_mobility(mask_mobility, settings_.mobility);
      result.dynamic = decision.dynamic;
      result.filtering_abandoned = decision.abandoned;
      for (std::size_t r = 0; r < regions.size(); ++r) {
        result.region_moving[r] =
            !decision.abandoned && regions[r].motion.mobility > decision.threshold;
      }
      break;
    }
    case DynamicStrategy::combined: {
      std::vector<double> mobility(n, 0.0);
      for (std::size_t r = 0; r < regions.size(); ++r) {
        const bool moving = is_dynamic_class(regions[r]) ||
                            (is_potential_class(regions[r]) && judge_potential_region(r));
        result.region_moving[r] = moving;
        for (std::size_t i = 0; moving && i < n; ++i) {
          if (membership.in_mask[r][i]) {
            mobility[i] = std::max(mobility[i], regions[r].motion.mobility);
          }
        }
      }
      const MobilityDecision decision = decide_by_mobility(mobility, settings_.mobility);
      result.filtering_abandoned = decision.abandoned;
      if (decision.abandoned) {
        std::fill(result.region_moving.begin(), result.region_moving.end(), false);
        break;
      }
      result.dynamic = decision.dynamic;
      break;
    }
  }
  return result;
}

}  // namespace stillslam
