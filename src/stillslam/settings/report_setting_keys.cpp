// The keys of what a run keeps for its report (report/): the frame thumbnails.
#include <string>

#include "stillslam/settings/setting_key_builders.hpp"

namespace stillslam {

std::vector<SettingKey> report_setting_keys() {
  using namespace setting_keys;  // NOLINT(google-build-using-namespace): the table's vocabulary
  std::vector<SettingKey> keys;
  keys.push_back(int_key(
      "Report.thumbnails",
      "frames drawn with their kept and rejected keypoints for report.html, evenly spaced over "
      "the run, >= 0 (0 = none)",
      kNonNegative, [](auto& s) -> auto& { return s.report.thumbnails; }));
  keys.push_back(int_key(
      "Report.thumbnailWidth",
      "the report's frame pictures are scaled down to this width (px), >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.report.thumbnail_width; }));
  keys.push_back(int_key(
      "Report.thumbnailQuality", "the report's frame pictures' JPEG quality, 1..100", kPercent,
      [](auto& s) -> auto& { return s.report.thumbnail_quality; }));
  return keys;
}

}  // namespace stillslam
