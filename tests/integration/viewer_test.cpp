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
#include "support/headless_chromium.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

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

class ViewerInBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::exists(test::kChromium)) {
      return;
    }
    dir_ = new test::TempDir();
    const auto made = test::render_synthetic(
        "--scenario dynamic --frames 300 --width 320 --height 240 --seed 3", *dir_ / "room");
    ASSERT_EQ(made.exit_code, 0) << made.output;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    if (!std::filesystem::exists(test::kChromium)) {
      GTEST_SKIP() << test::kChromium << " is missing (Debian's chromium; "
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
  EXPECT_EQ(test::body_number(dom, "drawn-landmarks"), static_cast<int>(map["landmarks"].size()));
  EXPECT_EQ(test::body_number(dom, "drawn-keyframes"), static_cast<int>(map["keyframes"].size()));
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
  const test::PageCheck live = test::open_page(url, 45000, artefacts() / "viewer_live.png");
  const bool finished = test::read_text(log).find("shows the finished run") != std::string::npos;
  kill(pid, SIGTERM);
  const test::ProcessEnd end = test::wait_for(pid);
  EXPECT_EQ(end.exit_code, 0) << test::read_text(log);
  ASSERT_TRUE(finished) << "the run outlasted the page's 45 s: " << test::read_text(log);

  EXPECT_EQ(test::body_number(live.dom, "errors"), 0) << live.dom;
  EXPECT_TRUE(test::console_errors(live.log).empty()) << test::console_errors(live.log).front();
  EXPECT_NE(live.dom.find("data-mode=\"live\""), std::string::npos);
  EXPECT_NE(live.dom.find("data-finished=\"true\""), std::string::npos);
  EXPECT_GE(test::body_number(live.dom, "frame-updates"), kMinFrameUpdates);
  EXPECT_GE(test::body_number(live.dom, "image-loads"), 1);
  expect_drawn_map_matches(live.dom, run);
  std::cout << "live page: " << test::body_number(live.dom, "frame-updates") << " frame updates, "
            << test::body_number(live.dom, "image-loads") << " images, "
            << test::body_number(live.dom, "map-updates") << " map updates, "
            << test::body_number(live.dom, "drawn-landmarks") << " landmarks, "
            << test::body_number(live.dom, "drawn-keyframes") << " keyframes drawn\n";

  // The same page for the finished run, played through with the slider.
  const auto view_log = *dir_ / "view.log";
  const pid_t view = test::start_command(
      test::cli() + " view --port 0 " + test::quoted(run.string()), view_log.string());
  const std::string view_url = wait_for_url(view_log, view);
  ASSERT_FALSE(view_url.empty()) << test::read_text(view_log);
  const test::PageCheck recorded =
      test::open_page(view_url + "?play", 8000, artefacts() / "viewer_view.png");
  kill(view, SIGTERM);
  EXPECT_EQ(test::wait_for(view).exit_code, 0) << test::read_text(view_log);
  EXPECT_EQ(test::body_number(recorded.dom, "errors"), 0) << recorded.dom;
  EXPECT_TRUE(test::console_errors(recorded.log).empty())
      << test::console_errors(recorded.log).front();
  EXPECT_NE(recorded.dom.find("data-mode=\"recorded\""), std::string::npos);
  EXPECT_GE(test::body_number(recorded.dom, "frame-updates"), kMinFrameUpdates);
  expect_drawn_map_matches(recorded.dom, run);
  std::cout << "recorded page: " << test::body_number(recorded.dom, "frame-updates")
            << " frame updates; screenshots in " << artefacts() << '\n';
}

}  // namespace
}  // namespace stillslam
