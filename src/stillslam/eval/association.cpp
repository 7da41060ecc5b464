#include "stillslam/eval/association.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

struct Candidate {
  double difference;
  double first_stamp;
  double second_stamp;
  std::size_t first;
  std::size_t second;
};

void require_strictly_increasing(std::span<const double> stamps, const char* which) {
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    if (!(stamps[i - 1] < stamps[i])) {
      throw Error(std::string("associate_timestamps: the ") + which +
                  " stamp list is not strictly increasing at index " + std::to_string(i));
    }
  }
}

}  // namespace

std::vector<TimestampMatch> associate_timestamps(std::span<const double> first,
                                                 std::span<const double> second,
                                                 const AssociationOptions& options) {
  require_strictly_increasing(first, "first");
  require_strictly_increasing(second, "second");
  const double offset = options.offset;
  const double max_difference = options.max_difference;

  // associate.py compares every pair; g(b) = a - (b + offset) is monotone in b even in floating
  // point, so the b with |g(b)| < max_difference form one contiguous run of the sorted list and
  // two binary searches find exactly the same candidates.
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < first.size(); ++i) {
    const double a = first[i];
    const auto begin = std::partition_point(
        second.begin(), second.end(), [&](double b) { return a - (b + offset) >= max_difference; });
    const auto end = std::partition_point(
        begin, second.end(), [&](double b) { return a - (b + offset) > -max_difference; });
    for (auto it = begin; it != end; ++it) {
      const double difference = std::abs(a - (*it + offset));
      if (difference < max_difference) {
        candidates.push_back(
            {difference, a, *it, i, static_cast<std::size_t>(it - second.begin())});
      }
    }
  }
  // Python sorts the tuples (difference, a, b): ties in difference go to the smaller a, then b.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return std::tie(x.difference, x.first_stamp, x.second_stamp) <
           std::tie(y.difference, y.first_stamp, y.second_stamp);
  });

  std::vector<bool> first_used(first.size(), false);
  std::vector<bool> second_used(second.size(), false);
  std::vector<TimestampMatch> matches;
  for (const auto& candidate : candidates) {
    if (!first_used[candidate.first] && !second_used[candidate.second]) {
      first_used[candidate.first] = true;
      second_used[candidate.second] = true;
      matches.push_back({candidate.first, candidate.second});
    }
  }
  std::sort(matches.begin(), matches.end(),
            [](const TimestampMatch& x, const TimestampMatch& y) { return x.first < y.first; });
  return matches;
}

}  // namespace stillslam
