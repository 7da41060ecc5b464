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

EpipolarEvidence EpipolarCheck::measure(const cv::Mat& grey, const OrbFeatures& features,
                                        const std::vector<bool>& reference,
                                        const std::vector<bool>& judged) {
  EpipolarEvidence evidence;
  evidence.distance.assign(features.size(), std::numeric_limits<double>::quiet_NaN());
  const cv::Size window(settings_.flow_window_px, settings_.flow_window_px);
  std::vector<cv::Mat> pyramid;
  cv::buildOpticalFlowPyramid(grey, pyramid, window, settings_.flow_levels);
  const std::vector<cv::Mat> previous =
      earlier_pyramids_.empty() ? std::vector<cv::Mat>{} : earlier_pyramids_.front();
  earlier_pyramids_.push_back(pyramid);
  while (static_cast<int>(earlier_pyramids_.size()) > std::max(1, settings_.frame_gap)) {
    earlier_pyramids_.pop_front();
  }
  const bool any_judged = std::find(judged.begin(), judged.end(), true) != judged.end();
  if (previous.empty() || !any_judged) {
    return evidence;
  }

  // Which keypoints to follow: every judged one and an evenly strided share of the references.
  std::size_t reference_count = 0;
  for (std::size_t i = 0; i < features.size(); ++i) {
    reference_count += reference[i] ? 1 : 0;
  }
  const std::size_t stride = std::max<std::size_t>(1, reference_count / kMaxReferencePoints);
  std::vector<std::size_t> followed;
  std::vector<bool> followed_as_reference;
  std::vector<cv::Point2f> current_pixels;
  std::size_t seen_reference = 0;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const bool as_reference = reference[i] && (seen_reference++ % stride == 0);
    if (judged[i] || as_reference) {
      followed.push_back(i);
      followed_as_reference.push_back(as_reference);
      current_pixels.push_back(features.keypoints[i].pt);
    }
  }
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  std::vector<cv::Point2f> previous_pixels;
  std::vector<cv::Point2f> round_trip;
  std::vector<unsigned char> found;
  std::vector<unsigned char> found_back;
  std::vector<float> error;
  cv::calcOpticalFlowPyrLK(pyramid, previous, current_pixels, previous_pixels, found, error, window,
                           settings_.flow_levels, criteria);
  round_trip = current_pixels;
  cv::calcOpticalFlowPyrLK(previous, pyramid, previous_pixels, round_trip, found_back, error,
                           window, settings_.flow_levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
  const std::vector<cv::Point2f> previous_undistorted = undistort(previous_pixels);

  std::vector<Eigen::Vector2d> reference_previous;
  std::vector<Eigen::Vector2d> reference_current;
  std::vector<bool> reliable(followed.size(), false);
  const double max_round_trip2 = settings_.max_round_trip_px * settings_.max_round_trip_px;
  for (std::size_t k = 0; k < followed.size(); ++k) {
    const cv::Point2f miss = round_trip[k] - current_pixels[k];
    reliable[k] = found[k] != 0 && found_back[k] != 0 &&
                  static_cast<double>(miss.dot(miss)) <= max_round_trip2 &&
                  camera_.is_inside({previous_pixels[k].x, previous_pixels[k].y});
    const std::size_t i = followed[k];
    if (reliable[k] && followed_as_reference[k]) {
      reference_previous.emplace_back(previous_undistorted[k].x, previous_undistorted[k].y);
      reference_current.emplace_back(features.undistorted[i].x, features.undistorted[i].y);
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
  for (std::size_t k = 0; k < followed.size(); ++k) {
    const std::size_t i = followed[k];
    if (judged[i] && reliable[k]) {
      // Eq. 11: d = |p2^T F p1| / sqrt(X^2 + Y^2), p1 in the previous frame.
      evidence.distance[i] = solve::epipolar_distance(
          fundamental.F, {previous_undistorted[k].x, previous_undistorted[k].y},
          {features.undistorted[i].x, features.undistorted[i].y});
    }
  }
  return evidence;
}

}  // namespace stillslam
