#include "stillslam/eval/error_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "stillslam/util/error.hpp"

namespace stillslam {

ErrorStatistics compute_error_statistics(std::span<const double> errors) {
  if (errors.empty()) {
    throw Error("error statistics: no error values to summarise");
  }
  const auto count = static_cast<double>(errors.size());
  double sum = 0.0;
  double sum_of_squares = 0.0;
  for (const double e : errors) {
    sum += e;
    sum_of_squares += e * e;
  }
  const double mean = sum / count;
  double squared_deviation = 0.0;
  for (const double e : errors) {
    squared_deviation += (e - mean) * (e - mean);
  }

  const auto [min, max] = std::minmax_element(errors.begin(), errors.end());
  ErrorStatistics statistics;
  statistics.pairs = errors.size();
  statistics.rmse = std::sqrt(sum_of_squares / count);
  statistics.mean = mean;
  statistics.median = median_of(errors);
  statistics.std = std::sqrt(squared_deviation / count);
  statistics.min = *min;
  statistics.max = *max;
  return statistics;
}

double median_of(std::span<const double> values) {
  if (values.empty()) {
    throw Error("median: no values");
  }
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t half = sorted.size() / 2;
  return sorted.size() % 2 == 1 ? sorted[half] : 0.5 * (sorted[half - 1] + sorted[half]);
}

}  // namespace stillslam
