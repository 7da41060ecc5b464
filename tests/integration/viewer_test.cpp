// The viewer in a real browser: Debian's headless Chromium opens the page of a live
// `run --viewer` on a synthetic sequence and of `view` on the finished run. The page writes
// what it drew into <body>'s data attributes; those must match the run's map (the final
// snapshot the server published is map.json's), the frame view must have updated many times,
// and no script error may occur. Screenshots are kept in test_artefacts/ for a person to look at.
#include <signal.h>

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "support/cli_run.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

const std::filesystem::path kChromium = "/usr/bin/chromium";
constexpr int kMinFrameUpdates = 20;

// Waits (polling the log; the run may be slow on a loaded machine) for "viewer: http://..." and
// returns the URL, or "" when the process wrote none before ending.
std::string wait_for_url(const std::filesystem::path& log, pid_t pid) {
  // Plain searches, not <regex>: GCC 12 warns inside std::regex at -O1 with the sanitizers.
  const std::string prefix = "viewer: http://127.0.0.1:";
  for (int attempt = 0; attempt < 1200; ++attempt) {
    const std::string text = test::read_text(log);
    if (const auto start = text.find(prefix); start != std::string::npos) {
      const auto port_start = start + prefix.size();
      const auto port_end = text.find_first_not_of("0123456789", port_start);
      if (port_end != std::string::npos && port_end > port_start && text[port_end] == '/') {
        return text.substr(start + 8, port_end + 1 - (start + 8));  // from "http://"
      }
    }
    if (waitpid(pid, nullptr, WNOHANG) == pid) {
      return "";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return "";
}

std::string chromium(const std::string& extra, const std::string& url) {
  // A profile folder per call: a second Chromium on a busy profile hands its URL to the first
  // and exits. SwiftShader gives headless Chromium WebGL without a GPU.
  static int calls = 0;
  return kChromium.string() +
         " --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader "
         "--use-angle=swiftshader --enable-logging=stderr --window-size=1500,900 "
         "--user-data-dir=/tmp/stillslam-chromium-" +
         std::to_string(getpid()) + "-" + std::to_string(++calls) + " " + extra + " " +
         test::quoted(url);
}

int body_number(const std::string& dom, const std::string& attribute) {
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
std::vector<std::string> console_errors(const std::string& log) {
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

// Loads the page for `budget_ms` of real time and dumps its DOM; then takes a screenshot.
PageCheck open_page(const std::string& url, int budget_ms, const std::filesystem::path& picture) {
  const auto dom = test::run_command(
      chromium("--virtual-time-budget=" + std::to_string(budget_ms) + " --dump-dom", url) +
      " 2>/tmp/stillslam-chromium-" + std::to_string(getpid()) + ".log");
  PageCheck check;
  check.dom = dom.output;
  check.log = test::read_text("/tmp/stillslam-chromium-" + std::to_string(getpid()) + ".log");
  std::filesystem::create_directories(picture.parent_path());
  test::run_command(
      chromium("--virtual-time-budget=4000 --screenshot=" + test::quoted(picture.string()), url));
  return check;
}

class ViewerInBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::exists(kChromium)) {
      return;
    }
    dir_ = new test::TempDir();
    const auto made =
        test::run_command(test::cli() +
                          " synth --quiet --scenario dynamic --frames 300 --width 320 --height 240 "
                          "--seed 3 --out " +
                          test::quoted((*dir_ / "room").string()));
    ASSERT_EQ(made.exit_code, 0) << made.output;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    if (!std::filesystem::exists(kChromium)) {
      GTEST_SKIP() << kChromium << " is missing (Debian's chromium; "
                   << "scripts/install_dependencies.sh installs it): no browser test";
    }
  }

  static std::filesystem::path artefacts() {
    return std::filesystem::current_path() / "test_artefacts";
  }

  static test::TempDir* dir_;
};

test::TempDir* ViewerInBrowser::dir_ = nullptr;

void expect_drawn_map_matches(const std::string& dom, const std::filesystem::path& run) {
  const auto map = test::read_json(run / "map.json");
  EXPECT_GT(map["landmarks"].size(), 0U);
  EXPECT_EQ(body_number(dom, "drawn-landmarks"), static_cast<int>(map["landmarks"].size()));
  EXPECT_EQ(body_number(dom, "drawn-keyframes"), static_cast<int>(map["keyframes"].size()));
}

TEST_F(ViewerInBrowser, LiveRunAndFinishedRun) {
  const auto run = *dir_ / "run";
  const auto log = *dir_ / "run.log";
  // Real-time playback (300 frames at 30 Hz: about 10 s) so the page sees the run go by; the
  // finished run stays served until the test stops it.
  const pid_t pid = test::start_command(
      test::cli() +
          " run --playback-rate 1 --set Dynamics.strategy=none --viewer 0 "
          "--viewer-linger 120 --dataset " +
          test::quoted((*dir_ / "room").string()) + " --out " + test::quoted(run.string()),
      log.string());
  ASSERT_GT(pid, 0);
  const std::string url = wait_for_url(log, pid);
  ASSERT_FALSE(url.empty()) << test::read_text(log);
  // Until the run is over and lingers: the page's last map is then the final one.
  const PageCheck live = open_page(url, 45000, artefacts() / "viewer_live.png");
  const bool finished = test::read_text(log).find("shows the finished run") != std::string::npos;
  kill(pid, SIGTERM);
  const test::ProcessEnd end = test::wait_for(pid);
  EXPECT_EQ(end.exit_code, 0) << test::read_text(log);
  ASSERT_TRUE(finished) << "the run outlasted the page's 45 s: " << test::read_text(log);

  EXPECT_EQ(body_number(live.dom, "errors"), 0) << live.dom;
  EXPECT_TRUE(console_errors(live.log).empty()) << console_errors(live.log).front();
  EXPECT_NE(live.dom.find("data-mode=\"live\""), std::string::npos);
  EXPECT_NE(live.dom.find("data-finished=\"true\""), std::string::npos);
  EXPECT_GE(body_number(live.dom, "frame-updates"), kMinFrameUpdates);
  EXPECT_GE(body_number(live.dom, "image-loads"), 1);
  expect_drawn_map_matches(live.dom, run);
  std::cout << "live page: " << body_number(live.dom, "frame-updates") << " frame updates, "
            << body_number(live.dom, "image-loads") << " images, "
            << body_number(live.dom, "map-updates") << " map updates, "
            << body_number(live.dom, "drawn-landmarks") << " landmarks, "
            << body_number(live.dom, "drawn-keyframes") << " keyframes drawn\n";

  // The same page for the finished run, played through with the slider.
  const auto view_log = *dir_ / "view.log";
  const pid_t view = test::start_command(
      test::cli() + " view --port 0 " + test::quoted(run.string()), view_log.string());
  const std::string view_url = wait_for_url(view_log, view);
  ASSERT_FALSE(view_url.empty()) << test::read_text(view_log);
  const PageCheck recorded = open_page(view_url + "?play", 8000, artefacts() / "viewer_view.png");
  kill(view, SIGTERM);
  EXPECT_EQ(test::wait_for(view).exit_code, 0) << test::read_text(view_log);
  EXPECT_EQ(body_number(recorded.dom, "errors"), 0) << recorded.dom;
  EXPECT_TRUE(console_errors(recorded.log).empty()) << console_errors(recorded.log).front();
  EXPECT_NE(recorded.dom.find("data-mode=\"recorded\""), std::string::npos);
  EXPECT_GE(body_number(recorded.dom, "frame-updates"), kMinFrameUpdates);
  expect_drawn_map_matches(recorded.dom, run);
  std::cout << "recorded page: " << body_number(recorded.dom, "frame-updates")
            << " frame updates; screenshots in " << artefacts() << '\n';
}

}  // namespace
}  // namespace stillslam
