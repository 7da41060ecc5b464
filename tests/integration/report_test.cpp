// report.html in a real browser, from file:// with no server and no network: Debian's headless
// Chromium opens the report of a run on a synthetic sequence after the run folder was moved
// elsewhere. The page must load without script errors, its 3-D view must draw map.json's
// landmark and keyframe counts (the page records them in <body>'s data attributes) and every
// thumbnail must load. The screenshot is kept in test_artefacts/report.png for a person.
#include <gtest/gtest.h>

#include <iostream>

#include "stillslam/viewer/three_js.hpp"
#include "support/cli_run.hpp"
#include "support/headless_chromium.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

namespace fs = std::filesystem;

TEST(ReportInBrowser, OpensFromFileWithItsMapAndThumbnails) {
  if (!fs::exists(test::kChromium)) {
    GTEST_SKIP() << test::kChromium << " is missing (Debian's chromium; "
                 << "scripts/install_dependencies.sh installs it): no browser test";
  }
  if (!fs::exists(three_js_file())) {
    GTEST_SKIP() << "Debian's libjs-three is missing: the report has no 3-D view to test";
  }
  const test::TempDir dir;
  const auto made = test::render_synthetic(
      "--scenario dynamic --frames 120 --width 320 --height 240 --seed 5", dir / "room");
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const auto ran = test::run_without_detector(dir / "room", dir / "run");
  ASSERT_EQ(ran.exit_code, 0) << ran.output;
  const auto reported =
      test::run_command(test::cli() + " report " + test::quoted((dir / "run").string()));
  ASSERT_EQ(reported.exit_code, 0) << reported.output;
  // Moved: the page may refer to nothing outside its folder.
  const auto moved = dir / "elsewhere" / "run";
  fs::create_directories(moved.parent_path());
  fs::rename(dir / "run", moved);

  const auto page = moved / "report.html";
  const auto artefacts = fs::current_path() / "test_artefacts";
  const test::PageCheck check =
      test::open_page("file://" + page.string(), 6000, artefacts / "report.png", "1280,1900");
  EXPECT_EQ(test::body_number(check.dom, "errors"), 0) << check.dom;
  const auto console = test::console_errors(check.log);
  EXPECT_TRUE(console.empty()) << console.front();

  const auto map = test::read_json(moved / "map.json");
  ASSERT_GT(map["landmarks"].size(), 0U);
  EXPECT_EQ(test::body_number(check.dom, "drawn-landmarks"),
            static_cast<int>(map["landmarks"].size()));
  EXPECT_EQ(test::body_number(check.dom, "drawn-keyframes"),
            static_cast<int>(map["keyframes"].size()));
  const auto thumbnails = test::read_json(moved / "thumbnails.json")["thumbnails"];
  EXPECT_EQ(thumbnails.size(), 12U);  // Report.thumbnails' default over 120 frames
  EXPECT_EQ(test::body_number(check.dom, "thumbnails"), static_cast<int>(thumbnails.size()));
  EXPECT_EQ(test::body_number(check.dom, "thumbnail-loads"), static_cast<int>(thumbnails.size()));
  std::cout << "report page: " << test::body_number(check.dom, "drawn-landmarks") << " landmarks, "
            << test::body_number(check.dom, "drawn-keyframes") << " keyframes drawn, "
            << test::body_number(check.dom, "thumbnail-loads") << " thumbnails loaded; report.html "
            << fs::file_size(page) << " bytes; screenshot " << (artefacts / "report.png") << '\n';
}

}  // namespace
}  // namespace stillslam
