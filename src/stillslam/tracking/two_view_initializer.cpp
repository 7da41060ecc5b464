#include "stillslam/tracking/two_view_initializer.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "stillslam/optimize/bundle_adjuster.hpp"
#include "stillslam/tracking/frame_bow.hpp"

namespace stillslam {
namespace {

Eigen::Vector2d undistorted(const OrbFeatures& features, std::size_t i) {
  return {features.undistorted[i].x, features.undistorted[i].y};
}

KeypointMeasurement measurement_of(const OrbFeatures& features, std::size_t i) {
  KeypointMeasurement measurement;
  measurement.pixel = undistorted(features, i);
  measurement.inv_sigma2 = features.pyramid.inverse_sigma2(features.keypoints[i].octave);
  return measurement;
}

}  // namespace

std::vector<InitialMatch> match_for_initialisation(const OrbFeatures& reference,
                                                   const OrbFeatures& current,
                                                   const std::vector<cv::Point2f>& centres,
                                                   float radius, float ratio,
                                                   const OrbMatcherSettings& matcher) {
  std::vector<ProjectionQuery> queries;
  std::vector<std::size_t> query_keypoint;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    // Every octave, each searched at its own and the neighbouring ones: ORB-SLAM2 searches level
    // 0 alone but extracts twice the features for it; level 0 holds only a sixth of ours.
    const int octave = reference.keypoints[i].octave;
    ProjectionQuery query;
    query.descriptor = reference.descriptors.row(static_cast<int>(i));
    query.pixel = centres[i];
    query.radius = radius;
    query.min_level = std::max(0, octave - 1);
    query.max_level = octave + 1;
    queries.push_back(std::move(query));
    query_keypoint.push_back(i);
  }
  // Appearance alone decides here (no pose predicts the match): ORB-SLAM's TH_LOW.
  OrbMatcherSettings strict = matcher;
  strict.th_high = matcher.th_low;
  strict.nn_ratio = ratio;
  const std::vector<int> found = match_by_projection(current, queries, strict);

  std::vector<InitialMatch> matches;
  for (std::size_t q = 0; q < found.size(); ++q) {
    if (found[q] >= 0) {
      matches.push_back({query_keypoint[q], static_cast<std::size_t>(found[q])});
    }
  }
  if (!matcher.check_orientation) {
    return matches;
  }
  RotationHistogram histogram(matcher.orientation_bins);
  for (std::size_t m = 0; m < matches.size(); ++m) {
    histogram.add(m, reference.keypoints[matches[m].reference].angle,
                  current.keypoints[matches[m].current].angle);
  }
  std::vector<InitialMatch> consistent;
  for (const std::size_t m :
       histogram.consistent(matcher.orientation_kept_bins, matcher.orientation_min_bin_fraction)) {
    consistent.push_back(matches[m]);
  }
  return consistent;
}

TwoViewInitializer::TwoViewInitializer(Map& map, const Vocabulary& vocabulary,
                                       MonocularInitializerSettings settings,
                                       OrbMatcherSettings matcher)
    : map_(map), vocabulary_(vocabulary), settings_(std::move(settings)), matcher_(matcher) {}

void TwoViewInitializer::take_as_reference(const Frame& frame) {
  reference_.reset();
  centres_.clear();
  if (frame.size() <= static_cast<std::size_t>(settings_.min_features)) {
    return;
  }
  reference_.emplace(frame);
  centres_ = frame.features().undistorted;
}

std::vector<KeyFrame*> TwoViewInitializer::initialise(Frame& frame) {
  if (!reference_ || frame.size() <= static_cast<std::size_t>(settings_.min_features)) {
    take_as_reference(frame);
    return {};
  }
  const auto matches =
      match_for_initialisation(reference_->features(), frame.features(), centres_,
                               settings_.search_radius_px, settings_.match_ratio, matcher_);
  if (matches.size() < static_cast<std::size_t>(settings_.min_matches)) {
    // Too far from the reference to match it: start again from this frame (ORB-SLAM2 starts
    // from the next one).
    take_as_reference(frame);
    return {};
  }
  std::vector<Eigen::Vector2d> pixels1;
  std::vector<Eigen::Vector2d> pixels2;
  for (const InitialMatch& match : matches) {
    centres_[match.reference] = frame.features().undistorted[match.current];
    pixels1.push_back(undistorted(reference_->features(), match.reference));
    pixels2.push_back(undistorted(frame.features(), match.current));
  }
  last_attempt_ =
      solve::reconstruct_two_view(pixels1, pixels2, frame.rig().camera, settings_.two_view);
  const solve::TwoViewReconstruction& attempt = *last_attempt_;
  spdlog::debug("two-view initialisation, frames {} and {}: {} matches, R_H {:.3f}, {}: {}",
                reference_->id(), frame.id(), matches.size(), attempt.homography_ratio,
                attempt.model == solve::TwoViewModel::homography ? "homography" : "fundamental",
                solve::failure_name(attempt.failure));
  if (!attempt.success()) {
    return {};  // keep the reference: a later frame may have more parallax
  }
  auto keyframes = build_map(frame, matches, attempt);
  if (keyframes.empty()) {
    take_as_reference(frame);
  }
  return keyframes;
}

std::vector<KeyFrame*> TwoViewInitializer::build_map(
    Frame& frame, const std::vector<InitialMatch>& matches,
    const solve::TwoViewReconstruction& reconstruction) {
  // Global BA of the two views (ORB-SLAM2: 20 iterations), on a problem of its own so that a
  // failed initialisation leaves nothing in the map.
  BundleProblem problem;
  problem.camera = frame.rig().camera;
  problem.keyframes = {{0, SE3(), true}, {1, reconstruction.T_second_first, false}};
  std::vector<std::size_t> match_of_point;
  for (std::size_t m = 0; m < matches.size(); ++m) {
    if (!reconstruction.points[m]) {
      continue;
    }
    const std::size_t point = problem.points.size();
    problem.points.push_back({point, *reconstruction.points[m], false});
    problem.observations.push_back(
        {0, point, measurement_of(reference_->features(), matches[m].reference)});
    problem.observations.push_back(
        {1, point, measurement_of(frame.features(), matches[m].current)});
    match_of_point.push_back(m);
  }
  BundleAdjustmentOptions options;
  options.first_pass_iterations = settings_.bundle_iterations;
  options.second_pass = false;
  const BundleAdjustmentResult adjusted = global_bundle_adjust(problem, options);
  std::vector<bool> keep(problem.points.size(), true);
  for (const std::size_t outlier : adjusted.outlier_observations) {
    keep[problem.observations[outlier].point_index] = false;
  }

  // Scale: the first keyframe's median scene depth becomes 1 (CreateInitialMapMonocular).
  std::vector<double> depths;
  for (std::size_t p = 0; p < problem.points.size(); ++p) {
    if (keep[p]) {
      depths.push_back(problem.points[p].position_world.z());
    }
  }
  if (depths.size() < static_cast<std::size_t>(settings_.min_landmarks)) {
    return {};
  }
  std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2),
                   depths.end());
  const double median_depth = depths[depths.size() / 2];
  if (!(median_depth > 0.0)) {
    return {};
  }
  const double scale = 1.0 / median_depth;
  const SE3& second = problem.keyframes[1].T_camera_world;

  reference_->set_pose(SE3());
  frame.set_pose(SE3(second.rotation(), second.translation() * scale));
  compute_bow(vocabulary_, *reference_);
  compute_bow(vocabulary_, frame);
  reference_->clear_landmarks();
  frame.clear_landmarks();
  const auto lock = map_.write_lock();
  KeyFrame* first_keyframe = map_.create_keyframe(*reference_);
  KeyFrame* second_keyframe = map_.create_keyframe(frame);
  for (std::size_t p = 0; p < problem.points.size(); ++p) {
    if (!keep[p]) {
      continue;
    }
    const InitialMatch& match = matches[match_of_point[p]];
    // The first keyframe makes the landmark; the second sees it at its keypoint and starts
    // observing it when local mapping takes that keyframe in (mapping/keyframe_integration),
    // as every keyframe does with the landmarks tracking matched.
    MapPoint* point = map_.create_point(problem.points[p].position_world * scale, first_keyframe,
                                        reference_->id());
    point->add_observation(first_keyframe, match.reference);
    first_keyframe->set_landmark(match.reference, point);
    second_keyframe->set_landmark(match.current, point);
    point->compute_distinctive_descriptor();
    point->update_normal_and_depth();
    frame.landmarks[match.current] = point;
  }
  frame.reference_keyframe = second_keyframe;
  spdlog::info("monocular map initialised from frames {} and {}: {} landmarks, parallax {:.2f} deg",
               reference_->id(), frame.id(), depths.size(), reconstruction.parallax_deg);
  reference_.reset();
  centres_.clear();
  return {first_keyframe, second_keyframe};
}

}  // namespace stillslam
