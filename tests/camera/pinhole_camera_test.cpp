#include "stillslam/camera/pinhole_camera.hpp"

#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

namespace stillslam {
namespace {

TEST(RadialTangentialDistortion, DistortsNormalisedPointsAsOpenCvProjectPoints) {
  const RadialTangentialDistortion distortion{0.2624, -0.9531, -0.0054, 0.0026, 1.1633};
  const std::vector<cv::Point3d> points = {{0.0, 0.0, 1.0}, {0.4, -0.3, 1.0}, {-0.5, 0.35, 1.0}};
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d::zeros(), cv::Vec3d::zeros(), cv::Matx33d::eye(),
                    distortion.as_cv(), expected);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d distorted = distortion.distort({points[i].x, points[i].y});
    EXPECT_NEAR(distorted.x(), expected[i].x, 1e-12) << i;
    EXPECT_NEAR(distorted.y(), expected[i].y, 1e-12) << i;
  }
}

}  // namespace
}  // namespace stillslam
