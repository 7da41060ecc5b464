#pragma once
// report.html's 3-D view: the run's scene (viewer/run_scene.hpp) embedded in the page as JSON
// and drawn by the viewer's own map_scene.js, inlined with it, so the page needs no server and
// no network: only three.js, which write_run_report copies beside it (REPORT_DIR/three.min.js).
#include <optional>
#include <string>

#include "stillslam/viewer/run_scene.hpp"

namespace stillslam {

struct ReportThreeJs {
  static constexpr const char* file = "three.min.js";  // beside report.html
};

// The section's HTML: the view, its controls and legend, the embedded scene; or a note saying
// why there is no view (no map.json, or no three.js when the report was written).
[[nodiscard]] std::string scene_section(const std::optional<RunScene>& scene, bool three_js);

// The scripts at the end of the page: page_probe.js (inlined), then with a view three.js
// (beside the page), map_scene.js and report.js (inlined).
[[nodiscard]] std::string report_scripts(bool with_scene);

// `json` for a <script type="application/json"> element: "</" written "<\/", so no string in
// it can close the element. Coordinates rounded to 0.1 mm (the page draws no finer).
[[nodiscard]] std::string script_json(const nlohmann::json& json);

}  // namespace stillslam
