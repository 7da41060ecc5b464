#pragma once
// The viewer's page (assets/), compiled into the binary by cmake/EmbedAssets.cmake.
#include <string_view>

namespace stillslam::viewer_assets {

extern const std::string_view index_html;
extern const std::string_view viewer_css;
extern const std::string_view viewer_js;
// The 3-D map scene (three.js) and its orbit control; report.html embeds it too.
extern const std::string_view map_scene_js;

}  // namespace stillslam::viewer_assets
