#pragma once
// Debian's headless Chromium for the browser tests (the viewer's page, report.html): a page
// loaded for a budget of time, its DOM dumped, the console errors Chromium logged, a
// screenshot. Pages record what they drew in <body>'s data attributes (page_probe.js).
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_run.hpp"
#include "support/process.hpp"

namespace stillslam::test {

inline const std::filesystem::path kChromium = "/usr/bin/chromium";

inline std::string chromium(const std::string& extra, const std::string& url,
                            const std::string& window = "1500,900") {
  // A profile folder per call: a second Chromium on a busy profile hands its URL to the first
  // and exits. SwiftShader gives headless Chromium WebGL without a GPU.
  static int calls = 0;
  return kChromium.string() +
         " --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader "
         "--use-angle=swiftshader --enable-logging=stderr --window-size=" +
         window + " --user-data-dir=/tmp/stillslam-chromium-" + std::to_string(getpid()) + "-" +
         std::to_string(++calls) + " " + extra + " " + quoted(url);
}

// <body data-NAME="N">'s N, or -1 when absent or not a number.
inline int body_number(const std::string& dom, const std::string& attribute) {
  const std::string key = "data-" + attribute + "=\"";
  const auto start = dom.find(key);
  if (start == std::string::npos) {
    return -1;
  }
  const auto digits = start + key.size();
  const auto end = dom.find_first_not_of("0123456789", digits);
  if (end == std::string::npos || end == digits || dom[end] != '"') {
    return -1;
  }
  return std::stoi(dom.substr(digits, end - digits));
}

// Console errors Chromium logged for the page (uncaught exceptions, console.error).
inline std::vector<std::string> console_errors(const std::string& log) {
  std::vector<std::string> errors;
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("CONSOLE") != std::string::npos &&
        (line.find("Uncaught") != std::string::npos || line.find("Error") != std::string::npos)) {
      errors.push_back(line);
    }
  }
  return errors;
}

struct PageCheck {
  std::string dom;
  std::string log;
};

// Loads the page for `budget_ms` of virtual time and dumps its DOM; then takes a screenshot of
// `window` ("1500,900") into `picture`.
inline PageCheck open_page(const std::string& url, int budget_ms,
                           const std::filesystem::path& picture,
                           const std::string& window = "1500,900") {
  const std::string log_file = "/tmp/stillslam-chromium-" + std::to_string(getpid()) + ".log";
  const auto dom = run_command(
      chromium("--virtual-time-budget=" + std::to_string(budget_ms) + " --dump-dom", url) + " 2>" +
      log_file);
  PageCheck check;
  check.dom = dom.output;
  check.log = read_text(log_file);
  std::filesystem::create_directories(picture.parent_path());
  run_command(
      chromium("--virtual-time-budget=4000 --screenshot=" + quoted(picture.string()), url, window));
  return check;
}

}  // namespace stillslam::test
