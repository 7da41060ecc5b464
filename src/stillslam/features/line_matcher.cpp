#include "stillslam/features/line_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "stillslam/features/orb_matcher.hpp"

namespace stillslam {
namespace {

constexpr int kNoMatch = -1;
constexpr int kMaxDistance = std::numeric_limits<int>::max();
constexpr double kDegreesToRadians = std::numbers::pi / 180.0;

}  // namespace

double line_angle_difference(const Segment2d& a, const Segment2d& b) {
  const Eigen::Vector2d da = (a.end - a.start).normalized();
  const Eigen::Vector2d db = (b.end - b.start).normalized();
  const double cosine = std::min(1.0, std::abs(da.dot(db)));
  return std::acos(cosine);
}

double line_overlap(const Segment2d& a, const Segment2d& b) {
  const double length_a = a.length();
  const double shorter = std::min(length_a, b.length());
  if (shorter <= 0.0) {
    return 0.0;
  }
  const Eigen::Vector2d direction = (a.end - a.start) / length_a;
  const double t_start = (b.start - a.start).dot(direction);
  const double t_end = (b.end - a.start).dot(direction);
  const double overlap =
      std::min(length_a, std::max(t_start, t_end)) - std::max(0.0, std::min(t_start, t_end));
  return std::max(0.0, overlap) / shorter;
}

bool line_geometry_agrees(const Segment2d& a, const Segment2d& b,
                          const LineMatcherSettings& settings) {
  if (line_angle_difference(a, b) > settings.max_angle_difference_deg * kDegreesToRadians) {
    return false;
  }
  if (settings.max_line_distance > 0.0) {
    const Eigen::Vector2d midpoint = b.midpoint();
    const double distance =
        std::abs(a.line().dot(Eigen::Vector3d(midpoint.x(), midpoint.y(), 1.0)));
    if (distance > settings.max_line_distance) {
      return false;
    }
  }
  return line_overlap(a, b) >= settings.min_overlap;
}

std::vector<cv::DMatch> match_lines(const LineFeatures& query, const LineFeatures& train,
                                    const LineMatcherSettings& settings) {
  std::vector<int> train_owner(train.size(), kNoMatch);
  std::vector<int> train_owner_distance(train.size(), kMaxDistance);
  std::vector<int> match_of_query(query.size(), kNoMatch);
  for (std::size_t i = 0; i < query.size(); ++i) {
    BestTwo candidates;
    for (std::size_t j = 0; j < train.size(); ++j) {
      if (!line_geometry_agrees(query.segments[i], train.segments[j], settings)) {
        continue;
      }
      candidates.offer(hamming_distance(query.descriptor(i), train.descriptor(j)),
                       static_cast<int>(j), train.keylines[j].octave);
    }
    if (candidates.best_index == kNoMatch || candidates.best_distance > settings.max_distance) {
      continue;
    }
    if (candidates.best_level == candidates.second_level &&
        !candidates.passes_ratio(settings.nn_ratio)) {
      continue;
    }
    const auto j = static_cast<std::size_t>(candidates.best_index);
    if (candidates.best_distance >= train_owner_distance[j]) {
      continue;  // an earlier query matched this segment more closely
    }
    if (train_owner[j] != kNoMatch) {
      match_of_query[static_cast<std::size_t>(train_owner[j])] = kNoMatch;
    }
    train_owner[j] = static_cast<int>(i);
    train_owner_distance[j] = candidates.best_distance;
    match_of_query[i] = candidates.best_index;
  }
  std::vector<cv::DMatch> matches;
  for (std::size_t i = 0; i < query.size(); ++i) {
    const int j = match_of_query[i];
    if (j != kNoMatch) {
      matches.emplace_back(static_cast<int>(i), j,
                           static_cast<float>(train_owner_distance[static_cast<std::size_t>(j)]));
    }
  }
  return matches;
}

}  // namespace stillslam
