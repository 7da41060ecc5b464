#include "stillslam/features/orb_matcher.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

namespace stillslam {

namespace {

constexpr int kNoMatch = -1;

void require_descriptors(const cv::Mat& descriptors) {
  CV_Assert(descriptors.empty() ||
            (descriptors.type() == CV_8UC1 && descriptors.cols == kOrbDescriptorBytes));
}

}  // namespace

int hamming_distance(const std::uint8_t* a, const std::uint8_t* b) {
  int distance = 0;
  for (int word = 0; word < kOrbDescriptorBytes / 8; ++word) {
    std::uint64_t wa = 0;
    std::uint64_t wb = 0;
    // memcpy: descriptor rows need not be 8-byte aligned; compilers turn this into one load.
    std::memcpy(&wa, a + word * 8, sizeof wa);
    std::memcpy(&wb, b + word * 8, sizeof wb);
    distance += std::popcount(wa ^ wb);
  }
  return distance;
}

int hamming_distance(const cv::Mat& a, const cv::Mat& b) {
  CV_Assert(a.type() == CV_8UC1 && b.type() == CV_8UC1 && a.total() >= kOrbDescriptorBytes &&
            b.total() >= kOrbDescriptorBytes && a.isContinuous() && b.isContinuous());
  return hamming_distance(a.ptr<std::uint8_t>(), b.ptr<std::uint8_t>());
}

RotationHistogram::RotationHistogram(int bins)
    : bins_(static_cast<std::size_t>(std::max(1, bins))) {}

void RotationHistogram::add(std::size_t match_index, float angle_from_degrees,
                            float angle_to_degrees) {
  float rotation = std::fmod(angle_to_degrees - angle_from_degrees, 360.0F);
  if (rotation < 0.0F) {
    rotation += 360.0F;
  }
  const auto bin_count = static_cast<int>(bins_.size());
  int bin = static_cast<int>(std::lround(rotation * static_cast<float>(bin_count) / 360.0F));
  bin %= bin_count;  // 360° (rounded up) wraps to bin 0
  bins_[static_cast<std::size_t>(bin)].push_back(match_index);
}

std::vector<std::size_t> RotationHistogram::consistent(int kept_bins, float min_fraction) const {
  std::vector<std::size_t> order(bins_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return bins_[a].size() > bins_[b].size(); });
  std::vector<std::size_t> kept;
  if (order.empty() || bins_[order[0]].empty()) {
    return kept;
  }
  const auto dominant = static_cast<float>(bins_[order[0]].size());
  const int bins_to_keep = std::min(kept_bins, static_cast<int>(order.size()));
  for (int rank = 0; rank < bins_to_keep; ++rank) {
    const std::vector<std::size_t>& bin = bins_[order[rank]];
    if (bin.empty() || (rank > 0 && static_cast<float>(bin.size()) < min_fraction * dominant)) {
      break;
    }
    kept.insert(kept.end(), bin.begin(), bin.end());
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

std::vector<cv::DMatch> match_descriptors(const cv::Mat& query, const cv::Mat& train,
                                          int max_distance, float nn_ratio) {
  require_descriptors(query);
  require_descriptors(train);
  // train row -> (query row, distance) of the closest query that chose it
  std::vector<int> owner(static_cast<std::size_t>(train.rows), kNoMatch);
  std::vector<int> owner_distance(static_cast<std::size_t>(train.rows),
                                  std::numeric_limits<int>::max());
  for (int q = 0; q < query.rows; ++q) {
    const std::uint8_t* descriptor = query.ptr<std::uint8_t>(q);
    BestTwo best;
    for (int t = 0; t < train.rows; ++t) {
      best.offer(hamming_distance(descriptor, train.ptr<std::uint8_t>(t)), t);
    }
    if (best.best_index == kNoMatch || best.best_distance > max_distance ||
        !best.passes_ratio(nn_ratio)) {
      continue;
    }
    const auto t = static_cast<std::size_t>(best.best_index);
    if (best.best_distance < owner_distance[t]) {
      owner[t] = q;
      owner_distance[t] = best.best_distance;
    }
  }
  std::vector<cv::DMatch> matches;
  for (std::size_t t = 0; t < owner.size(); ++t) {
    if (owner[t] != kNoMatch) {
      matches.emplace_back(owner[t], static_cast<int>(t), static_cast<float>(owner_distance[t]));
    }
  }
  std::sort(matches.begin(), matches.end(),
            [](const cv::DMatch& a, const cv::DMatch& b) { return a.queryIdx < b.queryIdx; });
  return matches;
}

std::vector<cv::DMatch> match_brute_force(const OrbFeatures& query, const OrbFeatures& train,
                                          const OrbMatcherSettings& settings) {
  std::vector<cv::DMatch> matches =
      match_descriptors(query.descriptors, train.descriptors, settings.th_low, settings.nn_ratio);
  if (!settings.check_orientation || matches.empty()) {
    return matches;
  }
  RotationHistogram histogram(settings.orientation_bins);
  for (std::size_t i = 0; i < matches.size(); ++i) {
    histogram.add(i, query.keypoints[static_cast<std::size_t>(matches[i].queryIdx)].angle,
                  train.keypoints[static_cast<std::size_t>(matches[i].trainIdx)].angle);
  }
  std::vector<cv::DMatch> kept;
  for (const std::size_t i : histogram.consistent(settings.orientation_kept_bins,
                                                  settings.orientation_min_bin_fraction)) {
    kept.push_back(matches[i]);
  }
  return kept;
}

std::vector<int> match_by_projection(const OrbFeatures& frame,
                                     std::span<const ProjectionQuery> queries,
                                     const OrbMatcherSettings& settings) {
  std::vector<int> result(queries.size(), kNoMatch);
  std::vector<int> owner(frame.size(), kNoMatch);
  std::vector<int> owner_distance(frame.size(), std::numeric_limits<int>::max());
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const ProjectionQuery& query = queries[q];
    CV_Assert(query.descriptor.type() == CV_8UC1 && query.descriptor.isContinuous() &&
              query.descriptor.total() >= kOrbDescriptorBytes);
    const std::uint8_t* descriptor = query.descriptor.ptr<std::uint8_t>();
    BestTwo best;
    for (const std::size_t index : frame.grid.features_in_area(
             query.pixel.x, query.pixel.y, query.radius, query.min_level, query.max_level)) {
      best.offer(hamming_distance(descriptor, frame.descriptor(index)), static_cast<int>(index),
                 frame.keypoints[index].octave);
    }
    if (best.best_index == kNoMatch || best.best_distance > settings.th_high) {
      continue;
    }
    if (best.best_level == best.second_level && !best.passes_ratio(settings.nn_ratio)) {
      continue;
    }
    const auto index = static_cast<std::size_t>(best.best_index);
    if (best.best_distance < owner_distance[index]) {
      if (owner[index] != kNoMatch) {
        result[static_cast<std::size_t>(owner[index])] = kNoMatch;
      }
      owner[index] = static_cast<int>(q);
      owner_distance[index] = best.best_distance;
      result[q] = best.best_index;
    }
  }
  return result;
}

}  // namespace stillslam
