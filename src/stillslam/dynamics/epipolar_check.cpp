#include "stillslam/dynamics/epipolar_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/video/tracking.hpp>

#include "stillslam/solve/fundamental_ransac.hpp"

namespace stillslam {
namespace {

// F needs a few hundred well-spread correspondences at most; more only costs time.
constexpr std::size_t kMaxReferencePoints = 200;

}  // namespace

EpipolarCheck::EpipolarCheck(EpipolarCheckSettings settings, PinholeCamera camera)
    : settings_(std::move(settings)), camera_(std::move(camera)) {}

std::vector<cv::Point2f> EpipolarCheck::undistort(const std::vector<cv::Point2f>& pixels) const {
  if (pixels.empty() || camera_.distortion().is_zero()) {
    return pixels;
  }
  std::vector<cv::Point2f> undistorted;
  const cv::Mat intrinsics = camera_.intrinsic_matrix();
  cv::undistortPoints(pixels, undistorted, intrinsics, camera_.distortion().as_cv(), cv::noArray(),
                      intrinsics);
  return undistorted;
}

std::vector<cv::Point2f> EpipolarCheck::undistort_found(
    const std::vector<std::optional<cv::Point2f>>& earlier) const {
  std::vector<std::size_t> where;
  std::vector<cv::Point2f> found;
  for (std::size_t k = 0; k < earlier.size(); ++k) {
    if (earlier[k]) {
      where.push_back(k);
      found.push_back(*earlier[k]);
    }
  }
  // cv::undistortPoints solves each point on its own: a subset gets the same answers.
  const std::vector<cv::Point2f> undistorted = undistort(found);
  constexpr float kNone = std::numeric_limits<float>::quiet_NaN();
  std::vector<cv::Point2f> result(earlier.size(), {kNone, kNone});
  for (std::size_t j = 0; j < where.size(); ++j) {
    result[where[j]] = undistorted[j];
  }
  return result;
}

const std::vector<cv::Mat>& EpipolarCheck::pyramid_of(FlowImage& image) const {
  if (image.pyramid.empty()) {
    const cv::Size window(settings_.flow_window_px, settings_.flow_window_px);
    cv::buildOpticalFlowPyramid(image.grey, image.pyramid, window, settings_.flow_levels);
  }
  return image.pyramid;
}

std::vector<std::optional<cv::Point2f>> EpipolarCheck::follow_back(
    const std::vector<cv::Mat>& current, const std::vector<cv::Mat>& previous,
    const std::vector<cv::Point2f>& pixels) const {
  std::vector<std::optional<cv::Point2f>> earlier(pixels.size());
  if (pixels.empty()) {
    return earlier;
  }
  const cv::Size window(settings_.flow_window_px, settings_.flow_window_px);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  // No error output: OpenCV computes it after the iterations, it moves no point.
  std::vector<cv::Point2f> previous_pixels;
  std::vector<unsigned char> found;
  cv::calcOpticalFlowPyrLK(current, previous, pixels, previous_pixels, found, cv::noArray(), window,
                           settings_.flow_levels, criteria);
  // Back again only from where the forward leg arrived inside the image: the others are
  // unreliable whatever the way back does.
  std::vector<std::size_t> arrived;
  std::vector<cv::Point2f> arrivals;
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    if (found[k] != 0 && camera_.is_inside({previous_pixels[k].x, previous_pixels[k].y})) {
      arrived.push_back(k);
      arrivals.push_back(previous_pixels[k]);
    }
  }
  if (arrived.empty()) {
    return earlier;
  }
  std::vector<cv::Point2f> round_trip(arrived.size());
  for (std::size_t j = 0; j < arrived.size(); ++j) {
    round_trip[j] = pixels[arrived[j]];
  }
  std::vector<unsigned char> found_back;
  cv::calcOpticalFlowPyrLK(previous, current, arrivals, round_trip, found_back, cv::noArray(),
                           window, settings_.flow_levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
  const double max_round_trip2 = settings_.max_round_trip_px * settings_.max_round_trip_px;
  for (std::size_t j = 0; j < arrived.size(); ++j) {
    const std::size_t k = arrived[j];
    const cv::Point2f miss = round_trip[j] - pixels[k];
    if (found_back[j] != 0 && static_cast<double>(miss.dot(miss)) <= max_round_trip2) {
      earlier[k] = previous_pixels[k];
    }
  }
  return earlier;
}

EpipolarEvidence EpipolarCheck::measure(const cv::Mat& grey, const OrbFeatures& features,
                                        const std::vector<bool>& reference,
                                        const std::vector<bool>& judged) {
  // A copy: the image is followed into again frame_gap frames later, when the caller's buffer
  // may hold another frame.
  const bool has_previous = !earlier_.empty();
  earlier_.push_back({grey.clone(), {}});
  const bool any_judged = std::find(judged.begin(), judged.end(), true) != judged.end();
  EpipolarEvidence evidence;
  if (has_previous && any_judged) {
    evidence = compare(earlier_.back(), earlier_.front(), features, reference, judged);
  } else {
    evidence.distance.assign(features.size(), std::numeric_limits<double>::quiet_NaN());
  }
  while (static_cast<int>(earlier_.size()) > std::max(1, settings_.frame_gap)) {
    earlier_.pop_front();
  }
  return evidence;
}

EpipolarEvidence EpipolarCheck::compare(FlowImage& current, FlowImage& previous,
                                        const OrbFeatures& features,
                                        const std::vector<bool>& reference,
                                        const std::vector<bool>& judged) const {
  EpipolarEvidence evidence;
  evidence.distance.assign(features.size(), std::numeric_limits<double>::quiet_NaN());
  const std::vector<cv::Mat>& current_pyramid = pyramid_of(current);
  const std::vector<cv::Mat>& previous_pyramid = pyramid_of(previous);

  // F from an evenly strided share of the references first: without an F the judged points
  // need not be followed at all.
  std::size_t reference_count = 0;
  for (std::size_t i = 0; i < features.size(); ++i) {
    reference_count += reference[i] ? 1 : 0;
  }
  const std::size_t stride = std::max<std::size_t>(1, reference_count / kMaxReferencePoints);
  std::vector<std::size_t> references;
  std::vector<cv::Point2f> reference_pixels;
  std::size_t seen_reference = 0;
  for (std::size_t i = 0; i < features.size(); ++i) {
    if (reference[i] && (seen_reference++ % stride == 0)) {
      references.push_back(i);
      reference_pixels.push_back(features.keypoints[i].pt);
    }
  }
  const std::vector<cv::Point2f> reference_earlier =
      undistort_found(follow_back(current_pyramid, previous_pyramid, reference_pixels));
  std::vector<Eigen::Vector2d> reference_previous;
  std::vector<Eigen::Vector2d> reference_current;
  for (std::size_t k = 0; k < references.size(); ++k) {
    if (std::isfinite(reference_earlier[k].x)) {
      const cv::Point2f& now = features.undistorted[references[k]];
      reference_previous.emplace_back(reference_earlier[k].x, reference_earlier[k].y);
      reference_current.emplace_back(now.x, now.y);
    }
  }
  evidence.reference_pairs = static_cast<int>(reference_previous.size());
  const solve::FundamentalResult fundamental = solve::estimate_fundamental_ransac(
      reference_previous, reference_current, settings_.fundamental);
  if (!fundamental) {
    return evidence;
  }
  evidence.fundamental = fundamental.F;
  evidence.fundamental_inliers = fundamental.inlier_count;

  std::vector<std::size_t> judged_points;
  std::vector<cv::Point2f> judged_pixels;
  for (std::size_t i = 0; i < features.size(); ++i) {
    if (judged[i]) {
      judged_points.push_back(i);
      judged_pixels.push_back(features.keypoints[i].pt);
    }
  }
  const std::vector<cv::Point2f> judged_earlier =
      undistort_found(follow_back(current_pyramid, previous_pyramid, judged_pixels));
  for (std::size_t k = 0; k < judged_points.size(); ++k) {
    if (std::isfinite(judged_earlier[k].x)) {
      const std::size_t i = judged_points[k];
      // Eq. 11: d = |p2^T F p1| / sqrt(X^2 + Y^2), p1 in the previous frame.
      evidence.distance[i] =
          solve::epipolar_distance(fundamental.F, {judged_earlier[k].x, judged_earlier[k].y},
                                   {features.undistorted[i].x, features.undistorted[i].y});
    }
  }
  return evidence;
}

}  // namespace stillslam
