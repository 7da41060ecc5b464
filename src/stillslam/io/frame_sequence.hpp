#pragma once
// A dataset as the run loop sees it: a number of frames, each with a timestamp, decoded on
// demand into an RgbdFrame. TUM-layout RGB-D folders and EuRoC stereo folders both are one.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <utility>

#include "stillslam/camera/stereo_rectification.hpp"
#include "stillslam/io/euroc_dataset.hpp"
#include "stillslam/io/rgbd_dataset.hpp"

namespace stillslam {

class FrameSequence {
 public:
  FrameSequence() = default;
  FrameSequence(const FrameSequence&) = delete;
  FrameSequence& operator=(const FrameSequence&) = delete;
  virtual ~FrameSequence() = default;

  [[nodiscard]] virtual const std::filesystem::path& root() const = 0;
  [[nodiscard]] virtual std::size_t size() const = 0;
  [[nodiscard]] virtual double timestamp(std::size_t index) const = 0;
  // The frame's images, or under BadFramePolicy::skip its BadFrame when an image cannot be
  // used; throws Error naming the file otherwise.
  [[nodiscard]] virtual LoadedFrame load(std::size_t index, BadFramePolicy policy) const = 0;
};

// RGB-D frames of a TUM-layout folder. Keeps a reference: `dataset` must outlive it.
class TumFrameSequence final : public FrameSequence {
 public:
  TumFrameSequence(const RgbdDataset& dataset, const RgbdImageExpectations& expect)
      : dataset_(dataset), expect_(expect) {}

  [[nodiscard]] const std::filesystem::path& root() const override { return dataset_.root(); }
  [[nodiscard]] std::size_t size() const override { return dataset_.size(); }
  [[nodiscard]] double timestamp(std::size_t index) const override {
    return dataset_.record(index).timestamp;
  }
  [[nodiscard]] LoadedFrame load(std::size_t index, BadFramePolicy policy) const override {
    return dataset_.load(index, expect_, policy);
  }

 private:
  const RgbdDataset& dataset_;
  RgbdImageExpectations expect_;
};

// Rectified stereo pairs of a EuRoC folder: grey = rectified cam0, right = rectified cam1,
// colour = grey as BGR (the detector's input), no depth. `dataset` must outlive it.
class EurocStereoSequence final : public FrameSequence {
 public:
  EurocStereoSequence(const EurocDataset& dataset, StereoRectification rectification)
      : dataset_(dataset), rectification_(std::move(rectification)) {}

  [[nodiscard]] const std::filesystem::path& root() const override { return dataset_.root(); }
  [[nodiscard]] std::size_t size() const override { return dataset_.size(); }
  [[nodiscard]] double timestamp(std::size_t index) const override {
    return dataset_.record(index).timestamp;
  }
  [[nodiscard]] LoadedFrame load(std::size_t index, BadFramePolicy policy) const override;

 private:
  const EurocDataset& dataset_;
  StereoRectification rectification_;
};

// A monocular view of another sequence: its colour (left) images only. Depth and right images
// are dropped as each frame is loaded, so nothing downstream can use them (a monocular run on
// an RGB-D or stereo folder).
class ColourOnlySequence final : public FrameSequence {
 public:
  explicit ColourOnlySequence(std::unique_ptr<FrameSequence> inner) : inner_(std::move(inner)) {}

  [[nodiscard]] const std::filesystem::path& root() const override { return inner_->root(); }
  [[nodiscard]] std::size_t size() const override { return inner_->size(); }
  [[nodiscard]] double timestamp(std::size_t index) const override {
    return inner_->timestamp(index);
  }
  [[nodiscard]] LoadedFrame load(std::size_t index, BadFramePolicy policy) const override;

 private:
  std::unique_ptr<FrameSequence> inner_;
};

}  // namespace stillslam
