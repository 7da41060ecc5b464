// `stillslam detect` end to end on the shared test images.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "support/process.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

std::string detect_command(const std::filesystem::path& input, const std::filesystem::path& out,
                           const std::string& extra = "") {
  return test::quoted(test::cli_path().string()) + " detect " + test::quoted(input.string()) +
         " --out " + test::quoted(out.string()) + " --models-dir " +
         test::quoted((test::shared_dir() / "models").string()) + " " + extra;
}

TEST(DetectCommand, WritesAnnotatedPngsAndDetectionsJson) {
  STILLSLAM_REQUIRE_SHARED(zidane, "models/test_images/zidane.jpg");
  test::TempDir dir;
  // A folder of two images: zidane.jpg and a copy of the TUM walking_xyz frame.
  std::filesystem::create_directories(dir / "in");
  std::filesystem::copy_file(zidane, dir / "in" / "zidane.jpg");
  STILLSLAM_REQUIRE_SHARED(
      tum, "data/tum/rgbd_dataset_freiburg3_walking_xyz_1frame/rgb/1341846313.592026.png");
  std::filesystem::copy_file(tum, dir / "in" / "tum.png");
  std::filesystem::create_directories(dir / "in" / "ignored_subfolder");

  const auto result = test::run_command(detect_command(dir / "in", dir / "out"));
  ASSERT_EQ(result.exit_code, 0) << result.output;

  std::ifstream stream(dir / "out" / "detections.json");
  const nlohmann::json report = nlohmann::json::parse(stream);
  EXPECT_EQ(report.at("model"), "yolox_nano");
  ASSERT_EQ(report.at("images").size(), 2u);
  EXPECT_EQ(report["images"][0].at("image"), "tum.png");  // sorted by name
  EXPECT_EQ(report["images"][1].at("image"), "zidane.jpg");
  for (const auto& image : report["images"]) {
    int people = 0;
    for (const auto& detection : image.at("detections")) {
      ASSERT_EQ(detection.size(), 4u) << detection.dump();
      const auto& box = detection.at("box");
      ASSERT_EQ(box.size(), 4u);
      // No masks from yolox: mask_area is the box area, rounded to whole pixels; the JSON box
      // is rounded to 0.01 px, which moves w·h by at most 0.005·(w + h).
      const double width = box[2].get<double>();
      const double height = box[3].get<double>();
      EXPECT_NEAR(detection.at("mask_area").get<double>(), width * height,
                  0.5 + 0.005 * (width + height) + 1e-6);
      const double score = detection.at("score").get<double>();
      EXPECT_GT(score, 0.0);
      EXPECT_LE(score, 1.0);
      people += detection.at("class") == "person" ? 1 : 0;
    }
    EXPECT_EQ(people, 2) << image.dump();
  }
  const cv::Mat annotated = cv::imread((dir / "out" / "zidane.png").string());
  EXPECT_EQ(annotated.size(), cv::Size(1280, 720));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "tum.png"));
}

TEST(DetectCommand, ModelChoiceAndErrors) {
  STILLSLAM_REQUIRE_SHARED(bus, "models/test_images/bus.jpg");
  test::TempDir dir;
  auto result =
      test::run_command(detect_command(bus, dir / "out", "--model yolo_fastest_1.1_body"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::ifstream stream(dir / "out" / "detections.json");
  const nlohmann::json report = nlohmann::json::parse(stream);
  EXPECT_EQ(report.at("model"), "yolo_fastest_1.1_body");
  ASSERT_EQ(report.at("images").size(), 1u);
  EXPECT_GE(report["images"][0].at("detections").size(), 3u);
  EXPECT_EQ(report["images"][0]["detections"][0].at("class"), "body");

  result = test::run_command(detect_command(dir / "absent.jpg", dir / "out"));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.output.find("absent.jpg"), std::string::npos) << result.output;

  result = test::run_command(detect_command(bus, dir / "out", "--model nonesuch"));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.output.find("yolox_nano"), std::string::npos) << result.output;

  // A models dir without the model: the error names the missing file.
  result = test::run_command(test::quoted(test::cli_path().string()) + " detect " +
                             test::quoted(bus.string()) + " --out " +
                             test::quoted((dir / "out2").string()) + " --models-dir " +
                             test::quoted(dir.path().string()));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.output.find("yolox_nano.onnx"), std::string::npos) << result.output;
}

}  // namespace
}  // namespace stillslam
