#pragma once
// Timestamp association exactly as TUM's associate.py: every pair (a, b) with
// |a - (b + offset)| < max_difference is a candidate; candidates are taken greedily in order of
// (difference, a, b) and each stamp is used at most once; the matches come out sorted by a.
#include <cstddef>
#include <span>
#include <vector>

namespace stillslam {

struct TimestampMatch {
  std::size_t first = 0;   // index into the first stamp list
  std::size_t second = 0;  // index into the second stamp list
};

struct AssociationOptions {
  double offset = 0.0;           // added to the second list's stamps (s)
  double max_difference = 0.02;  // strict upper bound on |a - (b + offset)| (s)
};

// Both lists must be strictly increasing (the sorted keys of a TUM dict); throws
// stillslam::Error otherwise.
std::vector<TimestampMatch> associate_timestamps(std::span<const double> first,
                                                 std::span<const double> second,
                                                 const AssociationOptions& options);

}  // namespace stillslam
