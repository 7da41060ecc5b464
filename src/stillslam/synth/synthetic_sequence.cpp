#include "stillslam/synth/synthetic_sequence.hpp"

#include <opencv2/imgproc.hpp>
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

SynthFrame SyntheticSequence::render_view(double time, const std::function<SE3(double)>& camera_at,
                                          std::uint64_t noise_key) const {
  SynthFrame view = renderer_.render(camera_at(time), time, noise_key);
  const ExposureSettings& exposure = settings_.exposure;
  if (exposure.exposure_s <= 0.0) {
    return view;
  }
  // A box shutter: the sensor integrates the light of every instant of the exposure alike.
  cv::Mat light = cv::Mat::zeros(view.colour.size(), CV_32FC3);
  cv::Mat covered = view.mask.clone();
  for (int k = 0; k < exposure.samples; ++k) {
    const double instant = time + ((k + 0.5) / exposure.samples - 0.5) * exposure.exposure_s;
    const SynthFrame sample = renderer_.render(camera_at(instant), instant, noise_key);
    cv::accumulate(sample.colour, light);
    cv::bitwise_or(covered, sample.mask, covered);
  }
  light.convertTo(view.colour, CV_8UC3, 1.0 / exposure.samples);
  view.mask = covered;
  return view;
}

SynthFrame SyntheticSequence::render(std::size_t frame) const {
  require_frame(frame, size());
  return render_view(
      time_of(frame), [this](double time) { return path_.pose_at(time); },
      derive_key(derive_key(settings_.seed, kDepthNoiseStream), frame));
}

SE3 SyntheticSequence::left_from_right() const {
  return SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(settings_.stereo_baseline, 0, 0));
}

SynthFrame SyntheticSequence::render_right(std::size_t frame) const {
  require_frame(frame, size());
  const SE3 left_from_right_camera = left_from_right();
  return render_view(
      time_of(frame),
      [this, &left_from_right_camera](double time) {
        return path_.pose_at(time) * left_from_right_camera;
      },
      derive_key(derive_key(settings_.seed, kRightDepthNoiseStream), frame));
}

}  // namespace stillslam::synth
