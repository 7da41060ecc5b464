#include "stillslam/camera/depth_registration.hpp"

#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// A scene seen by both cameras: a wall at z = 3 m (world = depth camera frame) with a box face
// at z = 1.2 m in front of it, x in [-0.2, 0.2], y in [-0.15, 0.15].
struct Scene {
  static constexpr double wall = 3.0;
  static constexpr double box = 1.2;

  // Depth along the ray from `origin` (depth camera frame) in direction `ray`.
  static std::optional<double> hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& ray) {
    const double to_box = (box - origin.z()) / ray.z();
    const Eigen::Vector3d on_box = origin + to_box * ray;
    if (std::abs(on_box.x()) <= 0.2 && std::abs(on_box.y()) <= 0.15) {
      return to_box;
    }
    return (wall - origin.z()) / ray.z();
  }
};

// The Kinect v1 geometry of 7-Scenes: depth f = 585, colour f = 525, 2.5 cm apart.
DepthCameraCalibration kinect_depth() {
  return {PinholeCamera(585.0, 585.0, 320.0, 240.0, 640, 480),
          SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.025, 0.0, 0.0))};
}
PinholeCamera kinect_colour() {
  return PinholeCamera(525.0, 525.0, 320.0, 240.0, 640, 480);
}

cv::Mat render_depth_image(const PinholeCamera& camera, const SE3& depth_from_camera) {
  cv::Mat depth(camera.height(), camera.width(), CV_32FC1);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const Eigen::Vector3d ray_camera = camera.unproject({u, v}, 1.0);
      const Eigen::Vector3d ray = depth_from_camera.rotation() * ray_camera;
      const auto t = Scene::hit(depth_from_camera.translation(), ray);
      depth.at<float>(v, u) = static_cast<float>(*t * ray_camera.z());
    }
  }
  return depth;
}

TEST(DepthRegistration, MovesEveryReadingToTheColourPixelThatSeesItsSurface) {
  const DepthCameraCalibration depth_camera = kinect_depth();
  const PinholeCamera colour = kinect_colour();
  const cv::Mat raw = render_depth_image(depth_camera.camera, SE3::identity());
  const cv::Mat expected = render_depth_image(colour, depth_camera.colour_from_depth.inverse());

  const cv::Mat registered = DepthRegistration(depth_camera, colour).register_to_colour(raw);
  ASSERT_EQ(registered.type(), CV_32FC1);
  ASSERT_EQ(registered.size(), cv::Size(640, 480));

  // The depth camera's narrower view (585 vs 525) covers colour pixels within about
  // 320 * 525 / 585 = 287 px of the centre; inside it, away from the box's edges and the
  // occlusion shadow, every pixel must carry the surface the colour camera sees there.
  int compared = 0;
  int wrong = 0;
  int empty = 0;
  for (int v = 40; v < 440; ++v) {
    for (int u = 50; u < 590; ++u) {
      const float truth = expected.at<float>(v, u);
      const float z = registered.at<float>(v, u);
      const bool near_box_edge = std::abs(u - 320) > 70 && std::abs(u - 320) < 110;
      const bool near_box_rows = std::abs(v - 240) > 55 && std::abs(v - 240) < 85;
      if (near_box_edge || near_box_rows) {
        continue;
      }
      ++compared;
      if (z == 0.0F) {
        ++empty;
      } else if (std::abs(z - truth) > 0.005F * truth) {
        ++wrong;
      }
    }
  }
  EXPECT_GT(compared, 150000);
  EXPECT_EQ(wrong, 0);
  EXPECT_LT(empty, compared / 1000);
  // Unregistered, the wall's readings at the border would be 33 px off. The depth camera's last
  // column (x/z = 319 / 585, on the wall at 3 m) lands at colour u = 320 + 525 (x - 0.025) / 3;
  // beyond it the colour camera sees what the depth camera does not.
  const double last_column = 320.0 + 525.0 * (319.0 * 3.0 / 585.0 - 0.025) / 3.0;
  EXPECT_GT(registered.at<float>(240, static_cast<int>(last_column) - 1), 0.0F);
  EXPECT_EQ(registered.at<float>(240, static_cast<int>(last_column) + 3), 0.0F);
}

TEST(DepthRegistration, TheNearerSurfaceWinsWhereTwoLandOnOnePixel) {
  // Shifted 25 cm sideways the colour camera sees the wall behind the box's left edge region
  // hidden: those colour pixels receive both box and wall readings and must keep the box.
  const DepthCameraCalibration depth_camera{
      PinholeCamera(585.0, 585.0, 320.0, 240.0, 640, 480),
      SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.25, 0.0, 0.0))};
  const PinholeCamera colour = kinect_colour();
  const cv::Mat raw = render_depth_image(depth_camera.camera, SE3::identity());
  const cv::Mat registered = DepthRegistration(depth_camera, colour).register_to_colour(raw);
  // Box centre in colour: u = 320 + 525 * (0 - 0.25) / 1.2 = 210.6.
  for (int u = 160; u < 260; u += 10) {
    EXPECT_NEAR(registered.at<float>(240, u), Scene::box, 1e-3) << u;
  }
}

TEST(DepthRegistration, ADepthImageOfTheWrongSizeIsAnErrorNamingBothSizes) {
  const DepthRegistration registration(kinect_depth(), kinect_colour());
  const cv::Mat small(240, 320, CV_32FC1, cv::Scalar(1.0F));
  try {
    (void)registration.register_to_colour(small);
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("640x480"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("320x240"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace stillslam
