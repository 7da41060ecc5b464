#include "stillslam/semantics/portrait_mask_settings.hpp"

namespace stillslam {

std::string_view to_string(PortraitMaskUse use) {
  switch (use) {
    case PortraitMaskUse::off:
      return "0";
    case PortraitMaskUse::when_present:
      return "auto";
    case PortraitMaskUse::required:
      return "1";
  }
  return "auto";
}

std::optional<PortraitMaskUse> parse_portrait_mask_use(std::string_view text) {
  if (text == "0") {
    return PortraitMaskUse::off;
  }
  if (text == "auto") {
    return PortraitMaskUse::when_present;
  }
  if (text == "1") {
    return PortraitMaskUse::required;
  }
  return std::nullopt;
}

}  // namespace stillslam
