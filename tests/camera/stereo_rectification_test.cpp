// Rectification of an unrectified, distorted stereo pair: a point seen by both raw cameras must
// land on the same row of the rectified images, at the disparity bf / z of the rectified camera.
#include "stillslam/camera/stereo_rectification.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// EuRoC-like: 752 x 480, strong barrel distortion, the right camera 11 cm to the right and
// turned by a fraction of a degree.
StereoCalibration euroc_like() {
  StereoCalibration calibration;
  calibration.left = PinholeCamera(458.654, 457.296, 367.215, 248.375, 752, 480,
                                   {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0});
  calibration.right = PinholeCamera(457.587, 456.134, 379.999, 255.238, 752, 480,
                                    {-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05, 0.0});
  const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(0.004, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(-0.003, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(0.002, Eigen::Vector3d::UnitZ()))
                                       .toRotationMatrix();
  calibration.left_from_right = SE3(rotation, Eigen::Vector3d(0.110, -0.0004, 0.0008));
  return calibration;
}

// A Gaussian blob (sigma 1.5 px) at `centre`, on black.
cv::Mat blob_image(cv::Size size, const cv::Point2d& centre) {
  cv::Mat image(size, CV_8UC1, cv::Scalar(0));
  for (int y = std::max(0, static_cast<int>(centre.y) - 8);
       y <= std::min(size.height - 1, static_cast<int>(centre.y) + 8); ++y) {
    for (int x = std::max(0, static_cast<int>(centre.x) - 8);
         x <= std::min(size.width - 1, static_cast<int>(centre.x) + 8); ++x) {
      const double r2 = (x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y);
      image.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(250.0 * std::exp(-r2 / 4.5));
    }
  }
  return image;
}

cv::Point2d centroid(const cv::Mat& image) {
  const cv::Moments m = cv::moments(image);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

cv::Point2d project_raw(const PinholeCamera& camera, const Eigen::Vector3d& point) {
  std::vector<cv::Point3d> object{{point.x(), point.y(), point.z()}};
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera.intrinsic_matrix(),
                    camera.distortion().as_cv(), image);
  return image.front();
}

TEST(StereoRectification, PutsAPointOnOneRowAtItsDisparity) {
  const StereoCalibration calibration = euroc_like();
  const auto rectification = StereoRectification::from_calibration(calibration, "test");
  ASSERT_TRUE(rectification.remaps());
  EXPECT_NEAR(rectification.bf() / rectification.camera().fx(), 0.110, 0.001);
  EXPECT_TRUE(rectification.camera().distortion().is_zero());

  const SE3 rectified_from_left = rectification.left_from_rectified().inverse();
  const SE3 right_from_left = calibration.left_from_right.inverse();
  const cv::Size size(752, 480);
  int checked = 0;
  for (const Eigen::Vector3d& point :
       {Eigen::Vector3d(-0.6, -0.4, 2.0), Eigen::Vector3d(0.3, 0.2, 1.5),
        Eigen::Vector3d(0.9, 0.5, 3.0), Eigen::Vector3d(-1.2, 0.7, 4.0),
        Eigen::Vector3d(0.05, -0.05, 0.8)}) {
    const auto [left, right] = rectification.rectify(
        blob_image(size, project_raw(calibration.left, point)),
        blob_image(size, project_raw(calibration.right, right_from_left * point)));
    const Eigen::Vector3d in_rectified = rectified_from_left * point;
    const Eigen::Vector2d expected = rectification.camera().project(in_rectified);
    const cv::Point2d found_left = centroid(left);
    const cv::Point2d found_right = centroid(right);
    EXPECT_NEAR(found_left.x, expected.x(), 0.3);
    EXPECT_NEAR(found_left.y, expected.y(), 0.3);
    EXPECT_NEAR(found_right.y, found_left.y, 0.3) << "rows differ";
    EXPECT_NEAR(found_left.x - found_right.x, rectification.bf() / in_rectified.z(), 0.3);
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

TEST(StereoRectification, AnIdealPairIsNotRemapped) {
  StereoCalibration calibration;
  calibration.left = PinholeCamera(525.0, 525.0, 319.5, 239.5, 640, 480);
  calibration.right = calibration.left;
  calibration.left_from_right = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.08, 0, 0));
  const auto rectification = StereoRectification::from_calibration(calibration, "test");
  EXPECT_FALSE(rectification.remaps());
  EXPECT_NEAR(rectification.bf(), 525.0 * 0.08, 1e-9);
  EXPECT_NEAR(rectification.camera().cx(), 319.5, 1e-9);
  const cv::Mat image(480, 640, CV_8UC1, cv::Scalar(7));
  const auto [left, right] = rectification.rectify(image, image);
  EXPECT_EQ(left.data, image.data);  // the same pixels, not a copy
}

TEST(StereoRectification, AlreadyRectifiedDropsTheDistortion) {
  const auto rectification = StereoRectification::already_rectified(
      PinholeCamera(435.2, 435.2, 367.4, 252.2, 752, 480, {0.1, 0, 0, 0, 0}), 47.9);
  EXPECT_FALSE(rectification.remaps());
  EXPECT_TRUE(rectification.camera().distortion().is_zero());
  EXPECT_DOUBLE_EQ(rectification.bf(), 47.9);
}

TEST(StereoRectification, RefusesBrokenCalibrations) {
  auto expect_error = [](const StereoCalibration& calibration, const std::string& words) {
    try {
      (void)StereoRectification::from_calibration(calibration, "cam1/sensor.yaml");
      ADD_FAILURE() << "no error for " << words;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("cam1/sensor.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  StereoCalibration zero_baseline = euroc_like();
  zero_baseline.left_from_right.set_translation(Eigen::Vector3d::Zero());
  expect_error(zero_baseline, "baseline");
  StereoCalibration vertical = euroc_like();
  vertical.left_from_right.set_translation(Eigen::Vector3d(0.0, 0.1, 0.0));
  expect_error(vertical, "side by side");
  StereoCalibration not_finite = euroc_like();
  not_finite.right =
      PinholeCamera(std::numeric_limits<double>::quiet_NaN(), 456.0, 380.0, 255.0, 752, 480);
  expect_error(not_finite, "not finite");
  StereoCalibration sizes = euroc_like();
  sizes.right = PinholeCamera(457.0, 456.0, 380.0, 255.0, 640, 480);
  expect_error(sizes, "differ in size");
  StereoCalibration swapped = euroc_like();
  swapped.left_from_right.set_translation(Eigen::Vector3d(-0.11, 0.0, 0.0));
  expect_error(swapped, "to the right");
}

}  // namespace
}  // namespace stillslam
