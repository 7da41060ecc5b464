#include "stillslam/report/thumbnail_strip.hpp"

#include <fmt/format.h>

#include "stillslam/report/frame_thumbnails.hpp"
#include "stillslam/report/html_text.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/json_file.hpp"

namespace stillslam {
namespace {

constexpr int kStripWidth = 170;  // px on the page; a click shows the picture's own size

// "thumbnails/NNNNNN.jpg": inside the run's folder of pictures, so a copied run folder keeps
// every picture its report shows.
bool is_picture_name(const std::string& name) {
  const std::string prefix = std::string(ThumbnailFiles::folder) + "/";
  if (name.rfind(prefix, 0) != 0 || name.size() <= prefix.size() + 4) {
    return false;
  }
  const std::string stem = name.substr(prefix.size(), name.size() - prefix.size() - 4);
  return name.ends_with(".jpg") && stem.find_first_not_of("0123456789") == std::string::npos;
}

void check_entry(const nlohmann::json& entry, const std::filesystem::path& file) {
  if (!entry.is_object() || !entry.contains("file") || !entry["file"].is_string() ||
      !is_picture_name(entry["file"].get<std::string>())) {
    throw Error(file, "an entry without a \"file\" of the form thumbnails/NNNNNN.jpg");
  }
  for (const char* key : {"index", "width", "height"}) {
    if (!entry.contains(key) || !entry[key].is_number_unsigned()) {
      throw Error(file, fmt::format("{}: \"{}\" must be a non-negative integer",
                                    entry["file"].get<std::string>(), key));
    }
  }
  if (!entry.contains("timestamp") || !entry["timestamp"].is_number()) {
    throw Error(file, entry["file"].get<std::string>() + ": \"timestamp\" must be a number");
  }
}

std::string picture_html(const nlohmann::json& entry) {
  const std::string file = html_escape(entry["file"].get<std::string>());
  const auto index = entry["index"].get<std::size_t>();
  const double timestamp = entry["timestamp"].get<double>();
  const auto width = entry["width"].get<int>();
  const auto height = entry["height"].get<int>();
  std::string under;  // under the picture: short
  std::string rejection;
  if (entry.contains("rejected") && entry["rejected"].is_number()) {
    const int rejected = entry["rejected"].get<int>();
    under = fmt::format("<span class=\"rejected\">{} rejected</span>", rejected);
    rejection = fmt::format("{} keypoints rejected, {} kept", rejected, entry.value("kept", 0));
  } else {
    under = "no rejection";
    rejection = "no keypoint rejection (the tracker has none)";
  }
  const bool dynamic = entry.value("dynamic_frame", false);
  if (dynamic) {
    under += " · dynamic";
  }
  const std::string caption = html_escape(
      fmt::format("frame {} · t = {:.3f} s · {} · tracking {}{}", index, timestamp, rejection,
                  entry.value("state", std::string("?")), dynamic ? " · dynamic frame" : ""));
  const int shown_height = width > 0 ? height * kStripWidth / width : 0;
  return fmt::format(
      "<figure><a href=\"{0}\" data-caption=\"{1}\"><img src=\"{0}\" width=\"{2}\" "
      "height=\"{3}\" alt=\"{1}\"></a><figcaption>frame <b>{4}</b><br>t = {5:.3f} s<br>{6}"
      "</figcaption></figure>\n",
      file, caption, kStripWidth, shown_height, index, timestamp, under);
}

}  // namespace

std::optional<ThumbnailList> read_thumbnail_list(const std::filesystem::path& run_dir) {
  const auto file = run_dir / ThumbnailFiles::index;
  if (!std::filesystem::exists(file)) {
    return std::nullopt;
  }
  const nlohmann::json index = read_json_file(file);
  if (!index.is_object() || !index.contains("thumbnails") || !index["thumbnails"].is_array()) {
    throw Error(file, "has no \"thumbnails\" list: not a thumbnails.json of stillslam run");
  }
  ThumbnailList list;
  for (const auto& entry : index["thumbnails"]) {
    check_entry(entry, file);
    if (std::filesystem::is_regular_file(run_dir / entry["file"].get<std::string>())) {
      list.pictures.push_back(entry);
    } else {
      ++list.missing;
    }
  }
  return list;
}

std::string thumbnail_section(const std::optional<ThumbnailList>& thumbnails) {
  std::string html = "<h2>Frames</h2>\n";
  if (!thumbnails) {
    return html +
           "<p class=\"note\">No frame pictures: this run has no thumbnails.json (it was made "
           "before runs kept them).</p>\n";
  }
  if (thumbnails->missing > 0) {
    html += fmt::format(
        "<p class=\"note\">{} of the pictures thumbnails.json lists are missing from "
        "thumbnails/ (copied without them?) and left out.</p>\n",
        thumbnails->missing);
  }
  if (thumbnails->pictures.empty()) {
    return html +
           "<p class=\"note\">No frame pictures: the run kept none (Report.thumbnails = 0, or "
           "no frame was tracked).</p>\n";
  }
  html += fmt::format(
      "<p>{} frames evenly spaced over the run (Report.thumbnails); a click shows one larger.</p>\n"
      "<div class=\"thumbnails\">\n",
      thumbnails->pictures.size());
  for (const auto& entry : thumbnails->pictures) {
    html += picture_html(entry);
  }
  html +=
      "</div>\n<p class=\"legend\"><span class=\"dot kept\"></span>kept keypoint "
      "<span class=\"dot rejected\"></span>rejected keypoint "
      "<span class=\"swatch mask\"></span>moving-object mask "
      "<span class=\"swatch box\"></span>detected object</p>\n"
      "<div id=\"lightbox\" class=\"lightbox hidden\"><figure><img id=\"lightbox-image\" "
      "alt=\"the frame at full size\"><figcaption id=\"lightbox-caption\"></figcaption>"
      "</figure></div>\n";
  return html;
}

}  // namespace stillslam
