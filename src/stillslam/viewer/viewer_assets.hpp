#pragma once
// The viewer's page (assets/) and report.html's scripts, compiled into the binary by
// cmake/EmbedAssets.cmake.
#include <string_view>

namespace stillslam::viewer_assets {

extern const std::string_view index_html;
extern const std::string_view viewer_css;
// Counts what a page drew and its script errors into <body>'s data attributes (both pages).
extern const std::string_view page_probe_js;
extern const std::string_view viewer_js;
// The 3-D map scene (three.js) and its orbit control; report.html embeds it too.
extern const std::string_view map_scene_js;
// report.html's own script: its 3-D view from the scene embedded in the page, the thumbnails'
// larger view.
extern const std::string_view report_js;

}  // namespace stillslam::viewer_assets
