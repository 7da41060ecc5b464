// Vocabulary training: hierarchical k-medians over binary descriptors, built one level at a time.
//
// Each split seeds k centres with k-means++ (Arthur & Vassilvitskii 2007: the next seed is drawn
// with probability proportional to D(x)^2, the squared Hamming distance to the closest seed; we
// use its greedy form, below), then
// alternates assignment to the closest centre and recomputing every centre as the bitwise
// majority of its members, the Hamming-space median. The tree is built breadth-first: all nodes
// of a level are split in parallel, and their children are appended in parent order, so the
// node layout (and the file) never depends on thread scheduling. Every random draw comes from a
// generator seeded by (settings.seed, node id), and every parallel reduction sums integers.
#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// Below this many members a split runs on one thread: the work is too small to share.
constexpr std::size_t kParallelMembers = 8192;
constexpr std::uint32_t kUnassigned = std::numeric_limits<std::uint32_t>::max();

// SplitMix64 finaliser: decorrelates the per-node seeds derived from one user seed.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t node) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (node + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

struct Cluster {
  BinaryDescriptor centre;
  std::vector<std::uint32_t> members;  // indices into the training descriptors
};

// Per-cluster member counts and per-bit counts of ones, the sufficient statistics of the
// bitwise-majority centre. Integer sums, so merging thread-local copies is order-independent.
class MajorityCounts {
 public:
  explicit MajorityCounts(std::size_t clusters) : sizes_(clusters, 0), ones_(clusters * kBits, 0) {}

  void add(std::size_t cluster, const BinaryDescriptor& descriptor) {
    ++sizes_[cluster];
    std::uint32_t* ones = &ones_[cluster * kBits];
    for (std::size_t word = 0; word < descriptor.words.size(); ++word) {
      const std::uint64_t bits = descriptor.words[word];
      for (std::size_t bit = 0; bit < 64; ++bit) {
        ones[word * 64 + bit] += static_cast<std::uint32_t>((bits >> bit) & 1U);
      }
    }
  }

  void merge(const MajorityCounts& other) {
    for (std::size_t i = 0; i < sizes_.size(); ++i) {
      sizes_[i] += other.sizes_[i];
    }
    for (std::size_t i = 0; i < ones_.size(); ++i) {
      ones_[i] += other.ones_[i];
    }
  }

  [[nodiscard]] std::uint32_t size(std::size_t cluster) const { return sizes_[cluster]; }

  // A bit is set when more than half of the members have it (ties give 0).
  [[nodiscard]] BinaryDescriptor majority(std::size_t cluster) const {
    BinaryDescriptor centre;
    const std::uint32_t* ones = &ones_[cluster * kBits];
    for (std::size_t word = 0; word < centre.words.size(); ++word) {
      for (std::size_t bit = 0; bit < 64; ++bit) {
        if (2 * static_cast<std::uint64_t>(ones[word * 64 + bit]) > sizes_[cluster]) {
          centre.words[word] |= std::uint64_t{1} << bit;
        }
      }
    }
    return centre;
  }

 private:
  static constexpr std::size_t kBits = 8 * kBinaryDescriptorBytes;
  std::vector<std::uint32_t> sizes_;
  std::vector<std::uint32_t> ones_;
};

// Runs body(begin, end) over [0, count), in parallel only when count is large.
template <typename Body>
void for_ranges(std::size_t count, const Body& body) {
  if (count < kParallelMembers) {
    body(std::size_t{0}, count);
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, count, kParallelMembers / 4),
      [&](const tbb::blocked_range<std::size_t>& range) { body(range.begin(), range.end()); });
}

// Sum of value(i) over [0, count); integer addition, so the parallel order does not matter.
template <typename Value>
std::uint64_t sum_over(std::size_t count, const Value& value) {
  const auto add_range = [&](std::size_t begin, std::size_t end, std::uint64_t sum) {
    for (std::size_t i = begin; i < end; ++i) {
      sum += value(i);
    }
    return sum;
  };
  if (count < kParallelMembers) {
    return add_range(0, count, 0);
  }
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, count, kParallelMembers / 4), std::uint64_t{0},
      [&](const tbb::blocked_range<std::size_t>& range, std::uint64_t sum) {
        return add_range(range.begin(), range.end(), sum);
      },
      std::plus<>());
}

class KMediansSplitter {
 public:
  KMediansSplitter(const std::vector<BinaryDescriptor>& descriptors, int branching,
                   int max_iterations)
      : descriptors_(descriptors),
        branching_(static_cast<std::size_t>(branching)),
        max_iterations_(max_iterations) {}

  // Up to k clusters of `members`, in seed order; fewer when the members have fewer than k
  // distinct descriptors. Empty clusters are dropped.
  [[nodiscard]] std::vector<Cluster> split(const std::vector<std::uint32_t>& members,
                                           std::uint64_t seed) const {
    auto centres = seed_centres(members, seed);
    if (centres.size() < 2) {
      return {Cluster{centres.front(), members}};
    }
    std::vector<std::uint32_t> assignment(members.size(), kUnassigned);
    for (int iteration = 0; iteration < max_iterations_; ++iteration) {
      auto [counts, changed] = assign(members, centres, assignment);
      if (!changed) {
        break;  // the centres are already the majorities of this assignment
      }
      for (std::size_t cluster = 0; cluster < centres.size(); ++cluster) {
        if (counts.size(cluster) > 0) {  // an emptied cluster keeps its centre and may refill
          centres[cluster] = counts.majority(cluster);
        }
      }
    }
    std::vector<Cluster> clusters(centres.size());
    for (std::size_t cluster = 0; cluster < centres.size(); ++cluster) {
      clusters[cluster].centre = centres[cluster];
    }
    for (std::size_t i = 0; i < members.size(); ++i) {
      clusters[assignment[i]].members.push_back(members[i]);
    }
    std::erase_if(clusters, [](const Cluster& cluster) { return cluster.members.empty(); });
    return clusters;
  }

 private:
  // Greedy k-means++: each new seed is the best of a few D^2-weighted candidates, the one that
  // lowers the potential sum_x D(x)^2 most. Plain k-means++ often puts two seeds in one
  // well-separated cluster when k equals the number of clusters (the last draw is the riskiest);
  // the local trials make that rare at a small cost (sklearn's default, 2 + ln k trials).
  [[nodiscard]] std::vector<BinaryDescriptor> seed_centres(
      const std::vector<std::uint32_t>& members, std::uint64_t seed) const {
    std::mt19937_64 random(seed);
    // rng() % n rather than std::uniform_int_distribution: the engine's output is fixed by the
    // standard, the distribution's algorithm is not, and the file must not depend on the library.
    std::vector<BinaryDescriptor> centres{descriptors_[members[random() % members.size()]]};
    std::vector<std::uint32_t> squared(members.size());
    for_ranges(members.size(), [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        squared[i] = squared_distance(members[i], centres.front());
      }
    });
    const int trials = 2 + static_cast<int>(std::log(static_cast<double>(branching_)));
    while (centres.size() < branching_) {
      const std::uint64_t total =
          sum_over(members.size(), [&](std::size_t i) { return std::uint64_t{squared[i]}; });
      if (total == 0) {
        break;  // every member equals a seed already
      }
      std::size_t best = 0;
      std::uint64_t best_potential = std::numeric_limits<std::uint64_t>::max();
      for (int trial = 0; trial < trials; ++trial) {
        const std::size_t candidate = draw_weighted(squared, random() % total);
        const auto& centre = descriptors_[members[candidate]];
        const std::uint64_t potential = sum_over(members.size(), [&](std::size_t i) {
          return std::uint64_t{std::min(squared[i], squared_distance(members[i], centre))};
        });
        if (potential < best_potential) {
          best_potential = potential;
          best = candidate;
        }
      }
      centres.push_back(descriptors_[members[best]]);
      const auto& added = centres.back();
      for_ranges(members.size(), [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
          squared[i] = std::min(squared[i], squared_distance(members[i], added));
        }
      });
    }
    return centres;
  }

  [[nodiscard]] std::uint32_t squared_distance(std::uint32_t member,
                                               const BinaryDescriptor& centre) const {
    const auto d = static_cast<std::uint32_t>(hamming_distance(descriptors_[member], centre));
    return d * d;
  }

  // The index whose weight interval [sum of earlier weights, + own weight) holds `target`.
  static std::size_t draw_weighted(const std::vector<std::uint32_t>& weights,
                                   std::uint64_t target) {
    std::uint64_t cumulative = 0;
    std::size_t chosen = 0;
    while (cumulative + weights[chosen] <= target) {
      cumulative += weights[chosen];
      ++chosen;
    }
    return chosen;
  }

  // Assigns every member to its closest centre (ties: the first) and gathers the majority counts.
  [[nodiscard]] std::pair<MajorityCounts, bool> assign(
      const std::vector<std::uint32_t>& members, const std::vector<BinaryDescriptor>& centres,
      std::vector<std::uint32_t>& assignment) const {
    struct Partial {
      MajorityCounts counts;
      bool changed = false;
    };
    auto assign_range = [&](std::size_t begin, std::size_t end, Partial& partial) {
      for (std::size_t i = begin; i < end; ++i) {
        const auto& descriptor = descriptors_[members[i]];
        std::uint32_t best = 0;
        int best_distance = hamming_distance(descriptor, centres[0]);
        for (std::uint32_t cluster = 1; cluster < centres.size(); ++cluster) {
          const int distance = hamming_distance(descriptor, centres[cluster]);
          if (distance < best_distance) {
            best_distance = distance;
            best = cluster;
          }
        }
        if (assignment[i] != best) {
          assignment[i] = best;
          partial.changed = true;
        }
        partial.counts.add(best, descriptor);
      }
    };
    Partial total{MajorityCounts(centres.size()), false};
    if (members.size() < kParallelMembers) {
      assign_range(0, members.size(), total);
      return {std::move(total.counts), total.changed};
    }
    tbb::enumerable_thread_specific<Partial> partials([&] {
      return Partial{MajorityCounts(centres.size()), false};
    });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, members.size(), kParallelMembers / 4),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        assign_range(range.begin(), range.end(), partials.local());
                      });
    for (const auto& partial : partials) {
      total.counts.merge(partial.counts);
      total.changed = total.changed || partial.changed;
    }
    return {std::move(total.counts), total.changed};
  }

  const std::vector<BinaryDescriptor>& descriptors_;
  std::size_t branching_;
  int max_iterations_;
};

struct TrainingSet {
  std::vector<BinaryDescriptor> descriptors;
  std::vector<std::size_t> image_starts;  // image i owns [image_starts[i], image_starts[i + 1])
  std::uint64_t images_with_descriptors = 0;
};

TrainingSet flatten(const std::vector<cv::Mat>& per_image_descriptors) {
  TrainingSet set;
  set.image_starts.push_back(0);
  for (std::size_t image = 0; image < per_image_descriptors.size(); ++image) {
    std::vector<BinaryDescriptor> rows;
    try {
      rows = descriptors_from_mat(per_image_descriptors[image]);
    } catch (const Error& error) {
      throw Error("vocabulary training: image " + std::to_string(image) + ": " + error.what());
    }
    set.descriptors.insert(set.descriptors.end(), rows.begin(), rows.end());
    set.image_starts.push_back(set.descriptors.size());
    set.images_with_descriptors += rows.empty() ? 0 : 1;
  }
  if (set.descriptors.empty()) {
    throw Error("vocabulary training: no descriptors in " +
                std::to_string(per_image_descriptors.size()) + " images");
  }
  if (set.descriptors.size() >= kUnassigned) {
    throw Error("vocabulary training: " + std::to_string(set.descriptors.size()) +
                " descriptors is more than this trainer indexes (2^32 - 1)");
  }
  return set;
}

VocabularyTree build_tree(const std::vector<BinaryDescriptor>& descriptors,
                          const VocabularySettings& settings) {
  struct Pending {
    NodeId node;
    std::vector<std::uint32_t> members;
  };
  VocabularyTree tree;
  tree.branching = settings.branching;
  tree.depth = settings.depth;
  tree.centres.emplace_back();
  tree.child_counts.push_back(0);
  std::vector<Pending> level(1);
  level[0].node = 0;
  level[0].members.resize(descriptors.size());
  for (std::uint32_t i = 0; i < descriptors.size(); ++i) {
    level[0].members[i] = i;
  }
  const KMediansSplitter splitter(descriptors, settings.branching, settings.max_iterations);
  for (int depth = 0; depth < settings.depth && !level.empty(); ++depth) {
    std::vector<std::vector<Cluster>> splits(level.size());
    tbb::parallel_for(std::size_t{0}, level.size(), [&](std::size_t i) {
      splits[i] = splitter.split(level[i].members, mix_seed(settings.seed, level[i].node));
      level[i].members = {};  // the children own them now
    });
    std::vector<Pending> next;
    for (std::size_t i = 0; i < level.size(); ++i) {
      if (splits[i].size() < 2) {
        continue;  // a single distinct descriptor: the node stays a leaf
      }
      tree.child_counts[level[i].node] = static_cast<std::uint32_t>(splits[i].size());
      for (auto& cluster : splits[i]) {
        const auto child = static_cast<NodeId>(tree.centres.size());
        tree.centres.push_back(cluster.centre);
        tree.child_counts.push_back(0);
        next.push_back({child, std::move(cluster.members)});
      }
    }
    level = std::move(next);
  }
  return tree;
}

// IDF weights log(N / n_i) (Galvez-Lopez & Tardos 2012, eq. 1 with tf-idf), n_i the number of
// training images in which word i occurs. A word no training descriptor reaches (possible, since
// centres move after the last assignment) is weighted as if it occurred in one image.
std::vector<double> idf_weights(const Vocabulary& unweighted, const TrainingSet& set) {
  const std::size_t images = set.image_starts.size() - 1;
  std::vector<std::vector<WordId>> image_words(images);
  tbb::parallel_for(std::size_t{0}, images, [&](std::size_t image) {
    auto& words = image_words[image];
    for (std::size_t i = set.image_starts[image]; i < set.image_starts[image + 1]; ++i) {
      words.push_back(unweighted.word_of(set.descriptors[i]));
    }
    std::sort(words.begin(), words.end());
    words.erase(std::unique(words.begin(), words.end()), words.end());
  });
  std::vector<std::uint64_t> documents(unweighted.word_count(), 0);
  for (const auto& words : image_words) {
    for (const WordId word : words) {
      ++documents[word];
    }
  }
  const auto n = static_cast<double>(set.images_with_descriptors);
  std::vector<double> weights(documents.size());
  for (std::size_t word = 0; word < documents.size(); ++word) {
    weights[word] = std::log(n / static_cast<double>(std::max<std::uint64_t>(documents[word], 1)));
  }
  return weights;
}

}  // namespace

void validate(const VocabularySettings& settings) {
  auto fail = [](const std::string& key, const std::string& value, const std::string& rule) {
    throw Error("vocabulary setting " + key + " = " + value + ": " + rule);
  };
  if (settings.branching < 2 || settings.branching > 1024) {
    fail("branching", std::to_string(settings.branching), "must be in [2, 1024]");
  }
  if (settings.depth < 1 || settings.depth > 16) {
    fail("depth", std::to_string(settings.depth), "must be in [1, 16]");
  }
  if (settings.depth * std::log2(static_cast<double>(settings.branching)) >= 32.0) {
    fail("depth", std::to_string(settings.depth),
         "branching^depth must stay below 2^32 words (branching " +
             std::to_string(settings.branching) + ")");
  }
  if (settings.max_iterations < 1) {
    fail("max_iterations", std::to_string(settings.max_iterations), "must be at least 1");
  }
}

Vocabulary Vocabulary::train(const std::vector<cv::Mat>& per_image_descriptors,
                             const VocabularySettings& settings) {
  validate(settings);
  const TrainingSet set = flatten(per_image_descriptors);
  VocabularyTree tree = build_tree(set.descriptors, settings);
  const std::size_t leaves =
      static_cast<std::size_t>(std::count(tree.child_counts.begin(), tree.child_counts.end(), 0U));
  const Vocabulary unweighted(tree, std::vector<double>(leaves, 1.0), set.images_with_descriptors);
  auto weights = idf_weights(unweighted, set);
  return Vocabulary(std::move(tree), std::move(weights), set.images_with_descriptors);
}

}  // namespace stillslam
