// The Semantics.portrait* keys: the portrait segmenter that gives people their masks on frames
// without depth (monocular, stereo), where eq. 4 of the lightweight substation paper then picks
// its mask or the box.
#include <cstdint>
#include <optional>
#include <string>

#include "stillslam/settings/setting_key_builders.hpp"

namespace stillslam {

std::vector<SettingKey> portrait_setting_keys() {
  using namespace setting_keys;  // NOLINT(google-build-using-namespace): the table's vocabulary
  std::vector<SettingKey> keys;
  keys.push_back({"Semantics.portraitMasks",
                  {},
                  "frames without depth (mono, stereo): people's masks from the portrait "
                  "segmenter on their box crops, eq. 4 then keeps the mask or the box; auto "
                  "(default) = when the model file is in the models folder (else boxes, with a "
                  "warning), 1 = always (a missing model is an error), 0 = boxes",
                  false,
                  [](Settings& s, const SettingValue& v) {
                    // 0 and 1 may come as YAML integers, auto as a string.
                    const std::string text = v.kind == SettingValue::Kind::integer
                                                 ? std::to_string(v.integer)
                                                 : v.as_string();
                    const std::optional<PortraitMaskUse> use = parse_portrait_mask_use(text);
                    if (!use) {
                      throw SettingValueProblem("must be auto, 1 or 0, got '" + text + "'");
                    }
                    s.portrait.use = *use;
                  },
                  [](const Settings& s) { return std::string(to_string(s.portrait.use)); }});
  keys.push_back(
      {"Semantics.portraitModel",
       {},
       "person segmenter model for Semantics.portraitMasks (default sinet_portrait), "
       "read from Semantics.modelsDir",
       false,
       [](Settings& s, const SettingValue& v) { s.portrait.segmenter.model = v.as_string(); },
       [](const Settings& s) { return s.portrait.segmenter.model; }});
  keys.push_back(
      {"Semantics.portraitInputSize",
       {},
       "the segmenter's square input side (px); 0 = the model's own "
       "(sinet_portrait takes only 320), >= 0",
       false,
       [](Settings& s, const SettingValue& v) {
         const std::int64_t side = v.as_integer();
         check(kNonNegative, side);
         s.portrait.segmenter.input_size = cv::Size(to_int(side), to_int(side));
       },
       [](const Settings& s) { return std::to_string(s.portrait.segmenter.input_size.width); }});
  keys.push_back(real_key(
      "Semantics.portraitThreshold", {},
      "a crop pixel is the person's when the segmenter's person probability exceeds this, "
      "in (0, 1)",
      kOpenUnitInterval, [](auto& s) -> auto& { return s.portrait.segmenter.person_probability; }));
  keys.push_back(real_key(
      "Semantics.portraitMargin", {},
      "the segmenter sees the box grown by this share of its size on every side, >= 0",
      kNonNegativeReal, [](auto& s) -> auto& { return s.portrait.segmenter.margin; }));
  return keys;
}

}  // namespace stillslam
