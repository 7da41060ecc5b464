// The plane a person stands on, in a synthetic 100 x 200 px box: an upright person at 2 m in
// the middle columns, the floor rising away from the camera in the lowest 80 rows.
#include "stillslam/semantics/support_plane.hpp"

#include <gtest/gtest.h>

namespace stillslam {
namespace {

constexpr int kWidth = 100;
constexpr int kHeight = 200;

// Inverse depth of the floor: 1.9 m at the box bottom, 2.4 m 80 rows up.
double floor_inverse_depth(int v) {
  return 1.0 / 2.4 + (v - 120) * (1.0 / 1.9 - 1.0 / 2.4) / 79.0;
}

struct Scene {
  cv::Mat depth = cv::Mat(kHeight, kWidth, CV_32F, cv::Scalar(4.0F));  // the wall behind
  cv::Mat mask = cv::Mat::zeros(kHeight, kWidth, CV_8U);               // the depth layer
};

Scene person_on_floor() {
  Scene scene;
  for (int v = 120; v < kHeight; ++v) {
    scene.depth.row(v).setTo(static_cast<float>(1.0 / floor_inverse_depth(v)));
  }
  scene.depth(cv::Rect(25, 0, 51, 185)).setTo(2.0F);  // the person, feet at row 184
  scene.mask.setTo(255, scene.depth < 2.45F);
  return scene;
}

const cv::Rect kCore(25, 50, 50, 100);

SupportPlaneSettings enabled() {
  SupportPlaneSettings settings;
  settings.sigmas = 3.0;  // off by default (see support_plane.hpp)
  return settings;
}

TEST(SupportPlane, TheFloorBesideTheFeetIsFoundAndRemovedThePersonKept) {
  Scene scene = person_on_floor();
  const std::optional<InversePlane> plane =
      find_support_plane(scene.mask, scene.depth, kCore, 0.3, enabled());
  ASSERT_TRUE(plane.has_value());
  EXPECT_NEAR(plane->at(10, 150), floor_inverse_depth(150), 1e-3);
  remove_plane_pixels(scene.mask, scene.depth, *plane, 3.0);
  EXPECT_EQ(scene.mask.at<unsigned char>(150, 10), 0);    // floor left of the legs
  EXPECT_EQ(scene.mask.at<unsigned char>(195, 50), 0);    // floor below the feet
  EXPECT_EQ(scene.mask.at<unsigned char>(150, 50), 255);  // the legs
  EXPECT_EQ(scene.mask.at<unsigned char>(60, 50), 255);   // the torso
}

TEST(SupportPlane, APersonFillingTheLowestRowsIsNoSupport) {
  // Close to the camera (or a planar billboard): his own plane holds the core too.
  Scene scene;
  scene.depth.setTo(2.0F);
  scene.mask.setTo(255);
  EXPECT_FALSE(find_support_plane(scene.mask, scene.depth, kCore, 0.3, enabled()).has_value());
}

TEST(SupportPlane, ZeroSigmasDisablesTheTest) {
  Scene scene = person_on_floor();
  SupportPlaneSettings off = enabled();
  off.sigmas = 0.0;
  EXPECT_FALSE(find_support_plane(scene.mask, scene.depth, kCore, 0.3, off).has_value());
}

TEST(SupportPlane, OnPlaneUsesTheDepthNoiseAtTheReading) {
  const InversePlane wall{0.0, 0.0, 1.0 / 2.0};
  EXPECT_TRUE(on_plane(wall, 0, 0, 2.01F, 3.0));   // 1 cm at 2 m: within 3 sigma (18 mm)
  EXPECT_FALSE(on_plane(wall, 0, 0, 2.05F, 3.0));  // 5 cm: off it
}

}  // namespace
}  // namespace stillslam
