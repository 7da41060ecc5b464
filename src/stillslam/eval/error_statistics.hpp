#pragma once
// Summary statistics of an error series with numpy's semantics, as the TUM tools print them:
// rmse = sqrt(mean(e^2)), median of an even count = mean of the two middle values, std is the
// population standard deviation (ddof = 0).
#include <cstddef>
#include <span>

namespace stillslam {

struct ErrorStatistics {
  std::size_t pairs = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
};

// Throws stillslam::Error for an empty series (numpy would return NaN with a warning).
ErrorStatistics compute_error_statistics(std::span<const double> errors);

// numpy.median: the middle value, the mean of the two middle ones for an even count. Throws
// stillslam::Error for an empty series.
double median_of(std::span<const double> values);

}  // namespace stillslam
