// What `stillslam report` writes for a run folder: report.html referring to the run's thumbnails
// and to three.min.js copied beside it, with the run's scene embedded for the 3-D view; and for
// a run without pictures or map, a page that says so. A thumbnails.json naming a file outside
// thumbnails/ is an error naming it.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "stillslam/io/map_files.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/report/frame_thumbnails.hpp"
#include "stillslam/report/report_scene.hpp"
#include "stillslam/report/run_report.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/json_file.hpp"
#include "stillslam/viewer/three_js.hpp"
#include "support/cli_run.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

constexpr std::size_t kLandmarks = 57;

// trajectory.txt (a line along x) and stats.json: what every run folder has.
void write_minimal_run(const std::filesystem::path& dir) {
  Trajectory trajectory;
  for (int i = 0; i < 5; ++i) {
    trajectory.push_back({1.0 + i, SE3(Eigen::Quaterniond::Identity(), {0.1 * i, 0.0, 0.0})});
  }
  write_tum_trajectory(dir / "trajectory.txt", trajectory);
  write_file_atomically(dir / "stats.json",
                        nlohmann::json{{"frames", nlohmann::json::array()}}.dump());
}

void write_map(const std::filesystem::path& dir) {
  MapView map;
  for (std::size_t i = 0; i < kLandmarks; ++i) {
    map.landmarks.emplace_back(0.01F * static_cast<float>(i), 0.5F, 2.0F);
  }
  map.keyframes.push_back({0, 1.0, SE3()});
  map.keyframes.push_back({3, 3.0, SE3(Eigen::Quaterniond::Identity(), {0.2, 0.0, 0.0})});
  map.covisibility.push_back({0, 3, 40});
  write_map_files(dir, map);
}

// Three thumbnails of 640 x 480 frames at Report.thumbnailWidth 240.
void write_thumbnails(const std::filesystem::path& dir) {
  FrameThumbnails thumbnails(dir, ReportSettings{3, 240, 85});
  thumbnails.run_started({0, 5});
  class NoTracker final : public RgbdTracker {
   public:
    [[nodiscard]] std::string name() const override { return "none"; }
    TrackingResult track(const RgbdFrame& /*frame*/) override { return {}; }
    [[nodiscard]] Trajectory keyframe_trajectory() const override { return {}; }
  } tracker;
  for (std::size_t index = 0; index < 5; ++index) {
    RgbdFrame frame;
    frame.index = index;
    frame.timestamp = 1.0 + static_cast<double>(index);
    frame.colour = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 120, 150));
    TrackingResult result;
    result.rejection.emplace();
    result.rejection->rejected.assign(index + 1, cv::Point2f(320.0F, 240.0F));
    thumbnails.frame_tracked(frame, result, FrameRecord{}, tracker);
  }
}

// The JSON embedded in the page for the 3-D view.
nlohmann::json embedded_scene(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"report-scene\">";
  const auto start = html.find(open);
  if (start == std::string::npos) {
    return nullptr;
  }
  const auto from = start + open.size();
  return nlohmann::json::parse(html.substr(from, html.find("</script>", from) - from));
}

TEST(ReportFiles, PageRefersToTheThumbnailsAndThreeJsBesideIt) {
  const test::TempDir dir;
  write_minimal_run(dir.path());
  write_map(dir.path());
  write_thumbnails(dir.path());
  const auto page = write_run_report(dir.path());
  EXPECT_EQ(page, dir.path() / "report.html");
  const std::string html = test::read_text(page);

  const auto list = read_json_file(dir / ThumbnailFiles::index)["thumbnails"];
  ASSERT_EQ(list.size(), 3U);  // frames 0, 2, 4
  EXPECT_NE(html.find("data-thumbnails=\"3\""), std::string::npos);
  for (const auto& entry : list) {
    const std::string file = entry["file"];
    const cv::Mat picture = cv::imread((dir.path() / file).string());
    ASSERT_FALSE(picture.empty()) << file;
    EXPECT_EQ(picture.cols, 240);
    EXPECT_EQ(picture.rows, 180);
    EXPECT_NE(html.find("<img src=\"" + file + "\""), std::string::npos) << file;
    EXPECT_NE(html.find("<a href=\"" + file + "\""), std::string::npos) << file;
    EXPECT_NE(html.find(fmt::format("frame <b>{}</b>", entry["index"].get<int>())),
              std::string::npos);
    EXPECT_NE(html.find(fmt::format("{} rejected", entry["rejected"].get<int>())),
              std::string::npos);
  }

  const nlohmann::json scene = embedded_scene(html);
  ASSERT_FALSE(scene.is_null()) << "no embedded scene";
  EXPECT_EQ(scene["map"]["landmarks"].size(), kLandmarks);
  EXPECT_EQ(scene["map"]["keyframes"].size(), 2U);
  EXPECT_EQ(scene["map"]["trajectory"].size(), 5U * 3U);                  // x, y, z of each pose
  EXPECT_DOUBLE_EQ(scene["map"]["landmarks"][3][0].get<double>(), 0.03);  // 0.1 mm steps

  if (!std::filesystem::exists(three_js_file())) {
    GTEST_SKIP() << three_js_file() << " is missing (Debian's libjs-three): no 3-D view to check";
  }
  EXPECT_EQ(std::filesystem::file_size(dir / ReportThreeJs::file),
            std::filesystem::file_size(three_js_file()));
  EXPECT_NE(html.find("<script src=\"three.min.js\"></script>"), std::string::npos);
  // The viewer's own scene code, inlined: the page needs nothing but three.js beside it.
  EXPECT_NE(html.find("window.StillslamMapScene = MapScene;"), std::string::npos);
  EXPECT_NE(html.find("id=\"map-view\""), std::string::npos);
  std::cout << "report.html: " << std::filesystem::file_size(page) << " bytes\n";
}

TEST(ReportFiles, PageWithoutPicturesOrMapSaysWhy) {
  const test::TempDir dir;
  write_minimal_run(dir.path());
  const std::string html = test::read_text(write_run_report(dir.path()));
  EXPECT_NE(html.find("No frame pictures: this run has no thumbnails.json"), std::string::npos);
  EXPECT_NE(html.find("This run has no map.json"), std::string::npos);
  EXPECT_EQ(html.find("id=\"report-scene\""), std::string::npos);
  EXPECT_EQ(html.find("three.min.js"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / ReportThreeJs::file));
}

TEST(ReportFiles, MissingPicturesAreLeftOutWithANote) {
  const test::TempDir dir;
  write_minimal_run(dir.path());
  write_thumbnails(dir.path());
  std::filesystem::remove(dir / "thumbnails/000002.jpg");
  const std::string html = test::read_text(write_run_report(dir.path()));
  EXPECT_NE(html.find("data-thumbnails=\"2\""), std::string::npos);
  EXPECT_NE(html.find("1 of the pictures thumbnails.json lists are missing"), std::string::npos);
  EXPECT_EQ(html.find("thumbnails/000002.jpg"), std::string::npos);
}

TEST(ReportFiles, AThumbnailListNamingAFileElsewhereIsAnError) {
  const test::TempDir dir;
  write_minimal_run(dir.path());
  write_file_atomically(dir / ThumbnailFiles::index,
                        R"({"thumbnails": [{"file": "../../etc/passwd", "index": 0,
                            "timestamp": 1.0, "width": 1, "height": 1}]})");
  try {
    (void)write_run_report(dir.path());
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(ThumbnailFiles::index), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("thumbnails/NNNNNN.jpg"), std::string::npos)
        << error.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "report.html"));
}

}  // namespace
}  // namespace stillslam
