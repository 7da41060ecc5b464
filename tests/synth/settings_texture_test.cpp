#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/synth/procedural_texture.hpp"
#include "stillslam/synth/synth_settings.hpp"
#include "stillslam/synth/texture.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam::synth {
namespace {

TEST(SynthSettings, ScenarioNamesRoundTripAndUnknownNamesAreErrors) {
  for (const auto scenario :
       {SynthScenario::static_scene, SynthScenario::dynamic, SynthScenario::loop,
        SynthScenario::weak_texture, SynthScenario::crowd}) {
    EXPECT_EQ(parse_scenario(to_string(scenario)), scenario);
  }
  EXPECT_THROW(parse_scenario("sideways"), Error);
}

TEST(SynthSettings, DefaultsAreTumFr1LikeAndValid) {
  const SynthSettings settings;
  EXPECT_NO_THROW(settings.validate());
  EXPECT_EQ(settings.frames, 900);
  EXPECT_EQ(settings.width, 640);
  EXPECT_DOUBLE_EQ(settings.fx, 525.0);
  EXPECT_DOUBLE_EQ(settings.cx, 319.5);
  EXPECT_DOUBLE_EQ(settings.depth_factor, 5000.0);
  EXPECT_FALSE(settings.depth_noise.enabled);
  EXPECT_DOUBLE_EQ(settings.loop_revisit, 0.0);
}

TEST(SynthSettings, InvalidFieldsAreNamedInTheError) {
  const auto message = [](auto mutate) {
    SynthSettings settings;
    mutate(settings);
    try {
      settings.validate();
    } catch (const Error& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_NE(message([](SynthSettings& s) { s.frames = 0; }).find("frames"), std::string::npos);
  EXPECT_NE(message([](SynthSettings& s) { s.fps = -1; }).find("fps"), std::string::npos);
  EXPECT_NE(message([](SynthSettings& s) { s.max_depth = 20.0; }).find("max_depth"),
            std::string::npos);
  EXPECT_NE(message([](SynthSettings& s) { s.moving_objects = 4; }).find("moving_objects"),
            std::string::npos);
  EXPECT_NE(message([](SynthSettings& s) { s.loop_revisit = 1.5; }).find("loop_revisit"),
            std::string::npos);
}

TEST(SynthSettings, ResizingKeepsTheFieldOfView) {
  const SynthSettings half = SynthSettings{}.with_image_size(320, 240);
  EXPECT_DOUBLE_EQ(half.fx, 262.5);
  EXPECT_DOUBLE_EQ(half.cx, 159.5);
  EXPECT_DOUBLE_EQ(half.cy, 119.5);
  // The image corner's ray is unchanged: (-0.5 - cx) / fx.
  const SynthSettings full;
  EXPECT_DOUBLE_EQ((-0.5 - half.cx) / half.fx, (-0.5 - full.cx) / full.fx);
}

TEST(ProceduralTexture, IsDeterministicPerKeyAndDiffersAcrossKeys) {
  const ProceduralTextureSpec spec{0.6, 0.4, 0.003, 42};
  const cv::Mat a = generate_procedural_texture(spec);
  const cv::Mat b = generate_procedural_texture(spec);
  ProceduralTextureSpec other = spec;
  other.key = 43;
  const cv::Mat c = generate_procedural_texture(other);
  EXPECT_EQ(a.size(), cv::Size(201, 135));
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1) / a.total(), 20.0);
}

TEST(ProceduralTexture, HasContrastAtFineAndCoarseScales) {
  const cv::Mat texture = generate_procedural_texture({1.0, 1.0, 0.003, 7});
  cv::Mat grey;
  cv::cvtColor(texture, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean;
  cv::Scalar deviation;
  cv::meanStdDev(grey, mean, deviation);
  EXPECT_GT(deviation[0], 30.0);
  // Fine detail: neighbouring texels differ noticeably on average.
  cv::Mat shifted_difference;
  cv::absdiff(grey(cv::Rect(0, 0, grey.cols - 2, grey.rows)),
              grey(cv::Rect(2, 0, grey.cols - 2, grey.rows)), shifted_difference);
  EXPECT_GT(cv::mean(shifted_difference)[0], 4.0);
}

std::size_t fast_corners(const cv::Mat& texture) {
  cv::Mat grey;
  cv::cvtColor(texture, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::KeyPoint> corners;
  cv::FAST(grey, corners, 7, true);  // ORB-SLAM's lowest FAST threshold (minThFAST)
  return corners.size();
}

TEST(PlainTexture, HasFewCornersButStrongStraightEdges) {
  const ProceduralTextureSpec spec{1.0, 1.0, 0.003, 7};
  const cv::Mat plain = generate_plain_texture(spec);
  EXPECT_EQ(plain.size(), generate_procedural_texture(spec).size());
  EXPECT_EQ(cv::norm(plain, generate_plain_texture(spec), cv::NORM_INF), 0.0);
  // Corners only where the bands cross or meet the border: a handful per square metre, against
  // thousands on the rich texture.
  const std::size_t plain_corners = fast_corners(plain);
  EXPECT_LT(plain_corners * 50, fast_corners(generate_procedural_texture(spec)));
  EXPECT_LT(plain_corners, 100u);
  // The bands: rows (or columns) that are dark across the whole texture.
  cv::Mat grey;
  cv::cvtColor(plain, grey, cv::COLOR_BGR2GRAY);
  cv::Mat row_max;
  cv::Mat column_max;
  cv::reduce(grey, row_max, 1, cv::REDUCE_MAX);
  cv::reduce(grey, column_max, 0, cv::REDUCE_MAX);
  double background = 0.0;
  cv::minMaxLoc(grey, nullptr, &background);
  double darkest_row = 0.0;
  double darkest_column = 0.0;
  cv::minMaxLoc(row_max, &darkest_row);
  cv::minMaxLoc(column_max, &darkest_column);
  EXPECT_LT(darkest_row, 0.75 * background);
  EXPECT_LT(darkest_column, 0.75 * background);
}

TEST(MipmappedTexture, LargeFootprintsAverageAndSmallOnesInterpolate) {
  cv::Mat checker(64, 64, CV_8UC3);
  for (int r = 0; r < 64; ++r) {
    for (int c = 0; c < 64; ++c) {
      checker.at<cv::Vec3b>(r, c) =
          ((r + c) % 2 == 0) ? cv::Vec3b(255, 255, 255) : cv::Vec3b(0, 0, 0);
    }
  }
  const MipmappedTexture texture(checker, 0.01);
  EXPECT_GT(texture.levels(), 4);
  // At the texel centre with a tiny footprint: the texel itself.
  EXPECT_NEAR(texture.sample({0.20, 0.20}, 0.001)[0], 255.0F, 1e-3);
  EXPECT_NEAR(texture.sample({0.21, 0.20}, 0.001)[0], 0.0F, 1e-3);
  // A footprint of 8 texels sees the checker's mean instead of aliasing to black or white.
  for (const double x : {0.2, 0.213, 0.227}) {
    EXPECT_NEAR(texture.sample({x, 0.3}, 0.08)[0], 127.5F, 10.0F);
  }
}

}  // namespace
}  // namespace stillslam::synth
