#pragma once
// Parameters of vocabulary training. The defaults give ORB-SLAM's ORBvoc shape at one level less
// (k = 10, L = 5: at most 10^5 words, a file of about 5 MB) instead of 10^6 words and ~45 MB.
#include <cstdint>

namespace stillslam {

struct VocabularySettings {
  int branching = 10;       // k: children per node (k-medians clusters per split)
  int depth = 5;            // L: levels below the root; words are the leaves, at most k^L of them
  int max_iterations = 15;  // k-medians refinement rounds per split (stops earlier on convergence)
  std::uint64_t seed = 0x5717115ULL;  // k-means++ seeding; the same seed gives the same file
};

// Throws stillslam::Error naming the setting when a value is out of range.
void validate(const VocabularySettings& settings);

}  // namespace stillslam
