#pragma once
// Frame count, fps and ETA on one terminal line; silent when stdout is not a terminal.
#include <cstddef>
#include <cstdio>

#include "stillslam/util/stopwatch.hpp"

namespace stillslam {

class ProgressDisplay {
 public:
  explicit ProgressDisplay(std::FILE* stream = stdout);
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;
  ~ProgressDisplay();

  void update(std::size_t done, std::size_t total);
  [[nodiscard]] bool enabled() const { return enabled_; }

 private:
  std::FILE* stream_;
  bool enabled_;
  bool drew_ = false;
  Stopwatch clock_;
  double last_draw_ms_ = -1e9;
};

}  // namespace stillslam
