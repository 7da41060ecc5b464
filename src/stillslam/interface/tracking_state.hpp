#pragma once
// Where tracking stands after a frame; in its own header so the public API (stillslam/system.hpp)
// can name it without the tracker interface.
namespace stillslam {

enum class TrackingState { not_initialised, ok, lost };

[[nodiscard]] inline const char* to_string(TrackingState state) {
  switch (state) {
    case TrackingState::not_initialised:
      return "not_initialised";
    case TrackingState::ok:
      return "ok";
    case TrackingState::lost:
      return "lost";
  }
  return "unknown";
}

}  // namespace stillslam
