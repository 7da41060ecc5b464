#include "stillslam/synth/synthetic_sequence.hpp"

#include <stdexcept>
#include <string>

#include "stillslam/synth/random.hpp"

namespace stillslam::synth {
namespace {

constexpr std::uint64_t kDepthNoiseStream = 505;
constexpr std::uint64_t kRightDepthNoiseStream = 506;

const SynthSettings& validated(const SynthSettings& settings) {
  settings.validate();
  return settings;
}

void require_frame(std::size_t frame, std::size_t size) {
  if (frame >= size) {
    throw std::out_of_range("synthetic frame " + std::to_string(frame) + " of " +
                            std::to_string(size));
  }
}

}  // namespace

SyntheticSequence::SyntheticSequence(const SynthSettings& settings)
    : settings_(validated(settings)),
      scene_(Scene::build(settings_)),
      path_(settings_, scene_.layout()),
      renderer_(scene_, settings_) {}

double SyntheticSequence::time_of(std::size_t frame) const {
  return static_cast<double>(frame) / settings_.fps;
}

double SyntheticSequence::timestamp(std::size_t frame) const {
  return settings_.start_timestamp + time_of(frame);
}

SE3 SyntheticSequence::pose(std::size_t frame) const {
  return path_.pose_at(time_of(frame));
}

SynthFrame SyntheticSequence::render(std::size_t frame) const {
  require_frame(frame, size());
  return renderer_.render(pose(frame), time_of(frame),
                          derive_key(derive_key(settings_.seed, kDepthNoiseStream), frame));
}

SE3 SyntheticSequence::left_from_right() const {
  return SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(settings_.stereo_baseline, 0, 0));
}

SynthFrame SyntheticSequence::render_right(std::size_t frame) const {
  require_frame(frame, size());
  return renderer_.render(pose(frame) * left_from_right(), time_of(frame),
                          derive_key(derive_key(settings_.seed, kRightDepthNoiseStream), frame));
}

}  // namespace stillslam::synth
