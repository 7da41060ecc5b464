// Line landmarks matched to a frame's segments by projection: the right segment by LBD among
// those the projection agrees with, ambiguities refused, one landmark per segment.
#include <gtest/gtest.h>

#include "stillslam/map/map.hpp"
#include "stillslam/matching/line_landmark_matcher.hpp"

namespace stillslam {
namespace {

const PinholeCamera kCamera(500, 500, 320, 240, 640, 480);

cv::Mat descriptor_with(std::uint8_t first_byte) {
  cv::Mat descriptor = cv::Mat::zeros(1, 32, CV_8U);
  descriptor.at<std::uint8_t>(0, 0) = first_byte;
  return descriptor;
}

// A frame (identity pose) whose segments are `segments` with descriptors `bytes` (first byte,
// the rest zero), plus one keypoint so the image bounds are set.
Frame make_frame(const std::vector<Segment2d>& segments, const std::vector<std::uint8_t>& bytes) {
  auto rig = std::make_shared<CameraRig>();
  rig->camera = kCamera;
  FeatureObservations observations;
  observations.features.grid = FeatureGrid({0.0F, 640.0F, 0.0F, 480.0F}, {}, {});
  LineFeatures& lines = observations.lines.features;
  lines.segments = segments;
  lines.keylines.resize(segments.size());
  for (auto& keyline : lines.keylines) {
    keyline.octave = 0;  // KeyLine's constructor leaves it unset
  }
  lines.descriptors = cv::Mat::zeros(static_cast<int>(segments.size()), 32, CV_8U);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    lines.descriptors.at<std::uint8_t>(static_cast<int>(i), 0) = bytes[i];
  }
  observations.lines.from_depth.resize(segments.size());
  Frame frame(0, 0.0, rig, std::move(observations));
  frame.set_pose(SE3());
  return frame;
}

// The image segment of a 3-D segment seen from the identity pose.
Segment2d image_of(const LineSegment3d& segment) {
  return {kCamera.project(segment.start), kCamera.project(segment.end)};
}

struct Scene {
  Map map;
  KeyFrame* keyframe = nullptr;
  std::vector<MapLine*> lines;
};

// Map lines at 2 m: a horizontal one, a vertical one and a diagonal one, each with its own
// descriptor (first byte 0x01, 0x0F, 0xF0).
std::unique_ptr<Scene> make_scene() {
  auto scene = std::make_unique<Scene>();
  scene->keyframe = scene->map.create_keyframe(make_frame({}, {}));
  const std::vector<LineSegment3d> segments = {{{-0.5, -0.3, 2.0}, {0.5, -0.3, 2.0}},
                                               {{0.4, -0.4, 2.0}, {0.4, 0.4, 2.0}},
                                               {{-0.6, 0.1, 2.0}, {-0.2, 0.5, 2.0}}};
  const std::vector<std::uint8_t> bytes = {0x01, 0x0F, 0xF0};
  for (std::size_t i = 0; i < segments.size(); ++i) {
    MapLine* line = scene->map.create_line(segments[i], scene->keyframe, 0);
    line->set_descriptor(descriptor_with(bytes[i]));
    scene->lines.push_back(line);
  }
  return scene;
}

std::vector<LineProjection> project_all(const Scene& scene, const Frame& frame) {
  std::vector<LineProjection> visible;
  for (MapLine* line : scene.lines) {
    if (auto projection = project_line_landmark(line, *frame.pose(), frame.rig(),
                                                frame.features().grid.bounds())) {
      visible.push_back(*projection);
    }
  }
  return visible;
}

TEST(LineLandmarkMatcher, ProjectionIsTheImageOfTheEndpoints) {
  auto scene = make_scene();
  Frame frame = make_frame({}, {});
  const auto projection =
      project_line_landmark(scene->lines[0], SE3(), frame.rig(), frame.features().grid.bounds());
  ASSERT_TRUE(projection);
  EXPECT_NEAR((projection->predicted.start - Eigen::Vector2d(195.0, 165.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((projection->predicted.end - Eigen::Vector2d(445.0, 165.0)).norm(), 0.0, 1e-9);
  // Behind the camera: not visible.
  const SE3 turned(Eigen::Matrix3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY())),
                   Eigen::Vector3d::Zero());
  EXPECT_FALSE(
      project_line_landmark(scene->lines[0], turned, frame.rig(), frame.features().grid.bounds()));
}

TEST(LineLandmarkMatcher, MatchesEachLineToItsSegment) {
  auto scene = make_scene();
  // The frame sees the three lines shifted by 3 px (pose error), in shuffled order, plus a
  // segment with the horizontal line's descriptor but vertical (fails the orientation check).
  const Eigen::Vector2d shift(3.0, 2.0);
  std::vector<Segment2d> segments;
  for (const std::size_t k : {2U, 0U, 1U}) {
    Segment2d s = image_of(scene->lines[k]->segment());
    segments.push_back({s.start + shift, s.end + shift});
  }
  segments.push_back({{300.0, 100.0}, {300.0, 300.0}});
  Frame frame = make_frame(segments, {0xF0, 0x01, 0x0F, 0x01});
  LineLandmarkMatcher matcher;
  EXPECT_EQ(matcher.match(frame, project_all(*scene, frame)), 3);
  EXPECT_EQ(frame.line_landmarks[0], scene->lines[2]);
  EXPECT_EQ(frame.line_landmarks[1], scene->lines[0]);
  EXPECT_EQ(frame.line_landmarks[2], scene->lines[1]);
  EXPECT_EQ(frame.line_landmarks[3], nullptr);
}

TEST(LineLandmarkMatcher, RefusesAmbiguousAndDistantDescriptors) {
  auto scene = make_scene();
  const Segment2d horizontal = image_of(scene->lines[0]->segment());
  const Segment2d vertical = image_of(scene->lines[1]->segment());
  const Eigen::Vector2d down(0.0, 4.0);
  // Two parallel copies of the horizontal line, equally close in descriptor: ambiguous.
  // The vertical line's segment has a descriptor 120 bits away: too far.
  Frame frame = make_frame({horizontal, {horizontal.start + down, horizontal.end + down}, vertical},
                           {0x03, 0x03, 0x0F});
  frame.observations().lines.features.descriptors.row(2).setTo(0xFF);
  LineLandmarkMatcher matcher;
  EXPECT_EQ(matcher.match(frame, project_all(*scene, frame)), 0);
}

TEST(LineLandmarkMatcher, OneLandmarkPerSegmentTheCloserDescriptorWins) {
  auto scene = make_scene();
  // A second map line along the horizontal one: both predict the one segment (0x03); the
  // horizontal line (0x01, 1 bit away) takes it from the twin (0x0F, 2 bits away).
  MapLine* twin = scene->map.create_line(scene->lines[0]->segment(), scene->keyframe, 0);
  twin->set_descriptor(descriptor_with(0x0F));
  scene->lines.push_back(twin);
  Frame frame = make_frame({image_of(scene->lines[0]->segment())}, {0x03});
  LineLandmarkMatcher matcher;
  EXPECT_EQ(matcher.match(frame, project_all(*scene, frame)), 1);
  EXPECT_EQ(frame.line_landmarks[0], scene->lines[0]);
}

}  // namespace
}  // namespace stillslam
