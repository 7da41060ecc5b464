#pragma once
// The settings of the portrait segmenter (portrait_segmenter.hpp) and of where its person masks
// are used, apart from the network so that the settings table need not see cv::dnn.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

namespace stillslam {

struct PortraitSegmenterSettings {
  std::string model = "sinet_portrait";  // a name from segmenter_registry()
  std::filesystem::path models_dir{};    // empty = default_models_dir()
  bool verify_checksums = true;          // sha256 of the network before loading
  // The crop grows by this share of the box's width and height on every side (clipped to the
  // image): the portrait model wants some background around the person to tell them apart.
  // On walking_xyz 0.1 cut too tight (IoU 0.66 / 0.79), 0.2 to 0.35 did alike (0.70-0.80 /
  // 0.85-0.92); 0.25 is the middle of that range, not its best single value.
  double margin = 0.25;
  // A pixel is the person's when softmax(logits)[person] exceeds this.
  double person_probability = 0.5;
  // The network's input; 0x0 = the model's own. An export with a fixed input takes only that.
  cv::Size input_size{};
};

// Where the portrait segmenter's masks are used (Semantics.portraitMasks): on frames without a
// depth image (monocular, stereo), for people, as eq. 4's segmentation.
enum class PortraitMaskUse {
  off,           // 0: people keep their boxes there
  when_present,  // auto (default): on when the model file is in the models dir, else boxes
  required,      // 1: on; a missing model file is an error
};
[[nodiscard]] std::string_view to_string(PortraitMaskUse use);
[[nodiscard]] std::optional<PortraitMaskUse> parse_portrait_mask_use(std::string_view text);

struct PortraitMaskSettings {
  PortraitMaskUse use = PortraitMaskUse::when_present;
  PortraitSegmenterSettings segmenter;
};

}  // namespace stillslam
