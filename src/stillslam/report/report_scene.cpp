#include "stillslam/report/report_scene.hpp"

#include <fmt/format.h>

#include <cmath>

#include "stillslam/viewer/viewer_assets.hpp"

namespace stillslam {
namespace {

// 0.1 mm, far below what a view resolves. Dividing by the (exact) count gives the double
// nearest to the decimal, which JSON then writes in few digits.
constexpr double kStepsPerMetre = 1e4;

// Floats to 1 / kStepsPerMetre; integers (ids, weights) stay as they are.
nlohmann::json rounded(const nlohmann::json& json) {
  if (json.is_number_float()) {
    return std::round(json.get<double>() * kStepsPerMetre) / kStepsPerMetre;
  }
  if (json.is_array() || json.is_object()) {
    nlohmann::json copy = json;
    for (auto& value : copy) {
      value = rounded(value);
    }
    return copy;
  }
  return json;
}

// A script inlined in the page: "</script" inside it would end the element early.
std::string inline_script(std::string_view code) {
  std::string text(code);
  for (auto at = text.find("</script"); at != std::string::npos; at = text.find("</script", at)) {
    text.replace(at, 2, "<\\/");
  }
  return "<script>\n" + text + "</script>\n";
}

}  // namespace

std::string script_json(const nlohmann::json& json) {
  std::string text = rounded(json).dump();
  for (auto at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) {
    text.replace(at, 2, "<\\/");
  }
  return text;
}

std::string scene_section(const std::optional<RunScene>& scene, bool three_js) {
  std::string html = "<h2>Map and trajectory (3-D)</h2>\n";
  if (!scene) {
    return html +
           "<p class=\"note\">This run has no map.json (its tracker builds no map): no 3-D "
           "view.</p>\n";
  }
  if (!three_js) {
    return html +
           "<p class=\"note\">three.js (Debian's libjs-three) was not installed when this report "
           "was written: no 3-D view. Install it and run <code>stillslam report</code> "
           "again.</p>\n";
  }
  const nlohmann::json data = {{"map", scene->map}, {"ground_truth", scene->ground_truth}};
  html += fmt::format(
      "<p>{} landmarks, {} keyframes (blue frusta), the estimated trajectory (magenta){}, in the "
      "first camera's frame.</p>\n",
      scene->map["landmarks"].size(), scene->map["keyframes"].size(),
      scene->ground_truth.empty() ? "" : " and the ground truth started at its first pose (green)");
  html +=
      "<div id=\"map-view\" class=\"map-view\"></div>\n"
      "<div class=\"map-controls\"><label><input id=\"show-covisibility\" type=\"checkbox\"> "
      "covisibility</label> <label><input id=\"show-ground-truth\" type=\"checkbox\" checked> "
      "ground truth</label> <span class=\"hint\">drag: orbit · shift/right-drag: pan · wheel: "
      "zoom</span></div>\n"
      "<p class=\"legend\"><span class=\"swatch points\"></span>landmarks "
      "<span class=\"swatch keyframes\"></span>keyframes "
      "<span class=\"swatch trajectory\"></span>trajectory "
      "<span class=\"swatch truth\"></span>ground truth</p>\n";
  html +=
      "<script type=\"application/json\" id=\"report-scene\">" + script_json(data) + "</script>\n";
  return html;
}

std::string report_scripts(bool with_scene) {
  std::string html = inline_script(viewer_assets::page_probe_js);
  if (with_scene) {
    html += fmt::format("<script src=\"{}\"></script>\n", ReportThreeJs::file);
    html += inline_script(viewer_assets::map_scene_js);
  }
  return html + inline_script(viewer_assets::report_js);
}

}  // namespace stillslam
