#pragma once
// RANSAC over samples drawn once and shared: estimators that must see the same minimal samples
// (the two-view initialiser's homography and fundamental matrix, ORB-SLAM sec. IV-A) draw them
// once and each keeps the model of its best-scoring sample.
#include <algorithm>
#include <optional>
#include <utility>
#include <vector>

#include "stillslam/solve/ransac_sampling.hpp"

namespace stillslam::solve {

// `sets` samples of `count` distinct indices in [0, population) each, drawn in order.
inline std::vector<std::vector<std::size_t>> draw_sample_sets(std::mt19937& rng,
                                                              std::size_t population,
                                                              std::size_t count, int sets) {
  std::vector<std::vector<std::size_t>> samples(static_cast<std::size_t>(std::max(sets, 0)));
  for (auto& sample : samples) {
    draw_distinct_indices(rng, population, count, sample);
  }
  return samples;
}

// The model of the best-scoring sample and its score: `fit(sample)` gives an optional model
// (nullopt for a degenerate sample), `score(model)` a value where higher is better; the first
// best wins ties. nullopt when every sample is degenerate.
template <typename Model, typename Fit, typename Score>
std::optional<std::pair<Model, double>> best_model_of_samples(
    const std::vector<std::vector<std::size_t>>& samples, Fit&& fit, Score&& score) {
  std::optional<std::pair<Model, double>> best;
  for (const auto& sample : samples) {
    const std::optional<Model> model = fit(sample);
    if (!model) {
      continue;
    }
    const double value = score(*model);
    if (!best || value > best->second) {
      best.emplace(*model, value);
    }
  }
  return best;
}

}  // namespace stillslam::solve
