#pragma once
// Text placed in the report's HTML and SVG: escaped so a title, label or file name can never
// end an element or an attribute.
#include <string>
#include <string_view>

namespace stillslam {

// <, >, & and " as entities.
[[nodiscard]] std::string html_escape(std::string_view text);

}  // namespace stillslam
