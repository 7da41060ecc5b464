#include "stillslam/system/progress_display.hpp"

#include <unistd.h>

namespace stillslam {

ProgressDisplay::ProgressDisplay(std::FILE* stream)
    : stream_(stream), enabled_(isatty(fileno(stream)) == 1) {}

ProgressDisplay::~ProgressDisplay() {
  if (drew_) {
    std::fputc('\n', stream_);
    std::fflush(stream_);
  }
}

void ProgressDisplay::update(std::size_t done, std::size_t total) {
  if (!enabled_) {
    return;
  }
  const double now_ms = clock_.elapsed_ms();
  // Redraw at most ten times a second, and always for the last frame.
  if (done != total && now_ms - last_draw_ms_ < 100.0) {
    return;
  }
  last_draw_ms_ = now_ms;
  const double seconds = now_ms / 1000.0;
  const double fps = seconds > 0.0 ? static_cast<double>(done) / seconds : 0.0;
  const double eta = fps > 0.0 ? static_cast<double>(total - done) / fps : 0.0;
  std::fprintf(stream_, "\r  frame %zu/%zu  %.1f fps  ETA %.0f s   ", done, total, fps, eta);
  std::fflush(stream_);
  drew_ = true;
}

}  // namespace stillslam
