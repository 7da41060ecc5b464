#include "stillslam/util/opencv_yaml.hpp"

#include <string>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr std::string_view kBlank = " \t\r";

// True when `rest` holds nothing but blanks and perhaps a comment.
bool blank_or_comment(std::string_view rest) {
  const auto first = rest.find_first_not_of(kBlank);
  return first == std::string_view::npos || rest[first] == '#';
}

std::string quoted_start(std::string_view line) {
  return "'" + std::string(line.substr(0, 40)) + "'";
}

// OpenCV's parser recurses once per nesting level, with no limit: far deeper than any settings
// file, far below a stack overflow.
constexpr int kMaxFlowDepth = 64;

// Flow collections opened on `line` and still open, outside quotes and comments; OpenCV's quoted
// strings do not span lines, so a line-by-line count follows its parser.
int flow_depth_after(std::string_view line, int depth) {
  char quote = 0;
  for (const char c : line) {
    if (quote != 0) {
      quote = c == quote ? 0 : quote;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '#') {
      break;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
    if (depth > kMaxFlowDepth) {
      return depth;
    }
  }
  return depth;
}

}  // namespace

void check_yaml_for_opencv(const std::filesystem::path& file, std::string_view text) {
  // Where OpenCV's document loop stands: before a document's first line, inside it, or after its
  // "..." end marker (line `document_end`).
  enum class Place {
    before_document,
    in_document,
    after_document_end
  } place = Place::before_document;
  std::size_t document_end = 0;
  std::size_t line = 0;
  int flow_depth = 0;
  while (!text.empty()) {
    ++line;
    const auto end = text.find('\n');
    const std::string_view current = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    const auto indent = current.find_first_not_of(kBlank);
    const std::string_view content =
        indent == std::string_view::npos ? std::string_view() : current.substr(indent);
    const auto refuse = [&](std::string_view why) {
      throw Error(file, "line " + std::to_string(line) + ": " + quoted_start(content) + " " +
                            std::string(why));
    };
    // OpenCV's base64 reader (the binary tag, in any of the spellings its parser accepts) loops
    // for ever on some payloads; settings and calibration files hold numbers and words only.
    for (const std::string_view tag : {"!!binary", "!^binary", "2002:binary>"}) {
      if (current.find(tag) != std::string_view::npos) {
        refuse(
            "uses the YAML binary (base64) type, which settings and calibration files do not "
            "support");
      }
    }
    flow_depth = flow_depth_after(current, flow_depth);
    if (flow_depth > kMaxFlowDepth) {
      refuse("nests collections more than " + std::to_string(kMaxFlowDepth) + " deep");
    }
    if (blank_or_comment(content)) {
      continue;
    }
    // OpenCV takes any line starting with "---" as a document marker, "----" included.
    if (current.starts_with("---")) {
      if (!blank_or_comment(current.substr(3))) {
        refuse("puts a value on a YAML document marker's line; write '---' alone on its line");
      }
      place = Place::before_document;
      continue;
    }
    if (content.starts_with("...")) {
      if (!blank_or_comment(content.substr(3))) {
        refuse("puts a value on a YAML document end marker's line; write '...' alone on its line");
      }
      place = Place::after_document_end;
      document_end = line;
      continue;
    }
    if (content.starts_with('%') && place != Place::in_document) {
      continue;  // a directive (%YAML:1.0)
    }
    // Once a document has ended, OpenCV skips three characters and expects the next "---"; a '-'
    // there that does not start one keeps it looping for ever. A block collection that starts
    // at column 0 ends only at "..." or the end of the text, so after it only "---" can come.
    if (place == Place::after_document_end) {
      refuse("follows the YAML document end marker '...' of line " + std::to_string(document_end) +
             "; only a new document ('---') may come after it");
    }
    if (place == Place::before_document) {
      if (indent != 0 || content.starts_with('[') || content.starts_with('{')) {
        refuse(
            "starts a YAML document; a settings or calibration file starts each document with "
            "a key at column 0 (a block mapping)");
      }
      place = Place::in_document;
    }
  }
}

}  // namespace stillslam
