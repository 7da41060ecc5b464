// EuRoC MAV (ASL layout): sensor.yaml, stereo pairing, ground truth of cam0, broken inputs.
// There is no EuRoC data in ../shared, so every test builds a small fake sequence.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "fake_tum_dataset.hpp"
#include "stillslam/io/euroc_dataset.hpp"
#include "stillslam/util/error.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr int kWidth = 40;
constexpr int kHeight = 30;

// EuRoC's cam0 extrinsics (MH_01 sensor.yaml), camera to body (IMU).
const char* const kCam0BodyFromSensor =
    "[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,\n"
    "         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,\n"
    "        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,\n"
    "         0.0, 0.0, 0.0, 1.0]";
const char* const kCam1BodyFromSensor =
    "[0.0125552670891, -0.999755099723, 0.0182237714554, -0.0198435579556,\n"
    "         0.999598781151, 0.0130119051815, 0.0251588363115, 0.0453689425024,\n"
    "        -0.0253898008918, 0.0179005838253, 0.999517347078, 0.00786212447038,\n"
    "         0.0, 0.0, 0.0, 1.0]";

std::string sensor_yaml(const std::string& transform, const std::string& intrinsics) {
  return fmt::format(
      "# General sensor definitions.\n"
      "sensor_type: camera\n"
      "comment: VI-Sensor cam0 (MT9M034)\n\n"
      "# Sensor extrinsics wrt. the body-frame.\n"
      "T_BS:\n  cols: 4\n  rows: 4\n  data: {}\n\n"
      "# Camera specific definitions.\n"
      "rate_hz: 20\n"
      "resolution: [{}, {}]\n"
      "camera_model: pinhole\n"
      "intrinsics: {} #fu, fv, cu, cv\n"
      "distortion_model: radial-tangential\n"
      "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n",
      transform, kWidth, kHeight, intrinsics);
}

cv::Mat grey_image(int seed) {
  cv::Mat image(kHeight, kWidth, CV_8UC1);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      image.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>((x * 5 + y * 3 + seed) % 256);
    }
  }
  return image;
}

// cam0 has frames at 1..5 x 50 ms; cam1 lacks the third and has one extra at the end.
struct FakeEuroc {
  test::TempDir dir;
  std::filesystem::path sequence = dir / "MH_01_easy";
  std::filesystem::path mav0 = sequence / "mav0";
  std::vector<std::int64_t> left_stamps{1403636579763555584, 1403636579813555456,
                                        1403636579863555584, 1403636579913555456,
                                        1403636579963555584};
  std::vector<std::int64_t> right_stamps{1403636579763555584, 1403636579813555456,
                                         1403636579913555456, 1403636579963555584,
                                         1403636580013555456};

  FakeEuroc() {
    write_camera("cam0", left_stamps, kCam0BodyFromSensor, 0);
    write_camera("cam1", right_stamps, kCam1BodyFromSensor, 100);
  }

  void write_camera(const std::string& name, const std::vector<std::int64_t>& stamps,
                    const char* transform, int seed) const {
    const auto folder = mav0 / name;
    std::string csv = "#timestamp [ns],filename\n";
    for (std::size_t i = 0; i < stamps.size(); ++i) {
      const std::string file = std::to_string(stamps[i]) + ".png";
      test::write_image(folder / "data" / file, grey_image(seed + static_cast<int>(i)));
      csv += std::to_string(stamps[i]) + "," + file + "\n";
    }
    test::write_file(folder / "data.csv", csv);
    test::write_file(folder / "sensor.yaml",
                     sensor_yaml(transform, "[458.654, 457.296, 20.215, 14.375]"));
  }

  void write_ground_truth(const std::string& rows) const {
    test::write_file(mav0 / "state_groundtruth_estimate0" / "data.csv",
                     "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
                     "q_RS_y [], q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m "
                     "s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], "
                     "b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n" +
                         rows);
  }
};

using test::expect_error;

TEST(EurocCameraYaml, ReadsIntrinsicsDistortionResolutionAndExtrinsics) {
  FakeEuroc fake;
  const EurocCamera camera = read_euroc_camera(fake.mav0 / "cam0" / "sensor.yaml");
  EXPECT_DOUBLE_EQ(camera.camera.fx(), 458.654);
  EXPECT_DOUBLE_EQ(camera.camera.fy(), 457.296);
  EXPECT_DOUBLE_EQ(camera.camera.cx(), 20.215);
  EXPECT_DOUBLE_EQ(camera.camera.cy(), 14.375);
  EXPECT_EQ(camera.camera.width(), kWidth);
  EXPECT_EQ(camera.camera.height(), kHeight);
  EXPECT_DOUBLE_EQ(camera.camera.distortion().k1, -0.28340811);
  EXPECT_DOUBLE_EQ(camera.camera.distortion().p2, 1.76187114e-05);
  EXPECT_DOUBLE_EQ(camera.camera.distortion().k3, 0.0);
  EXPECT_DOUBLE_EQ(camera.rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(camera.body_from_camera.translation().x(), -0.0216401454975);
  EXPECT_DOUBLE_EQ(camera.body_from_camera.translation().y(), -0.064676986768);
  // The rotation is EuRoC's, up to the re-orthonormalisation of its printed digits.
  EXPECT_NEAR(camera.body_from_camera.rotation_matrix()(1, 0), 0.999557249008, 1e-6);
  EXPECT_NEAR(camera.body_from_camera.rotation_matrix()(0, 1), -0.999880929698, 1e-6);
}

TEST(EurocDatasetOpen, PairsEqualTimestampsAndCountsTheRest) {
  FakeEuroc fake;
  for (const auto& root : {fake.sequence, fake.mav0}) {  // the sequence folder or mav0 itself
    const auto dataset = EurocDataset::open(root);
    ASSERT_EQ(dataset.size(), 4U);
    EXPECT_EQ(dataset.root(), fake.mav0);
    EXPECT_EQ(dataset.record(2).timestamp_ns, 1403636579913555456);
    EXPECT_NEAR(dataset.record(2).timestamp, 1403636579.913555456, 1e-6);
    EXPECT_EQ(dataset.record(2).index, 2U);
    EXPECT_EQ(dataset.record(2).left_path.filename(), "1403636579913555456.png");
    EXPECT_EQ(dataset.record(2).right_path,
              fake.mav0 / "cam1" / "data" / "1403636579913555456.png");
    EXPECT_EQ(dataset.unpaired_left(), 1U);   // 1403636579863555584
    EXPECT_EQ(dataset.unpaired_right(), 1U);  // 1403636580013555456
    EXPECT_FALSE(dataset.ground_truth().has_value());
  }
}

TEST(EurocDatasetOpen, TimestampsKeepSubMicrosecondDifferences) {
  FakeEuroc fake;
  const auto dataset = EurocDataset::open(fake.sequence);
  // 49999872 ns apart in the file; the seconds must differ by the same amount to ~1e-7 s.
  EXPECT_NEAR(dataset.record(1).timestamp - dataset.record(0).timestamp, 0.049999872, 1e-6);
}

TEST(EurocDatasetOpen, LeftFromRightIsTheBaseline) {
  FakeEuroc fake;
  const auto dataset = EurocDataset::open(fake.sequence);
  // EuRoC's stereo baseline is about 11 cm along the left camera's x axis.
  const Eigen::Vector3d t = dataset.left_from_right().translation();
  EXPECT_NEAR(t.norm(), 0.110, 0.002);
  EXPECT_GT(t.x(), 0.10);
}

TEST(EurocDatasetLoad, GivesBothGreyImages) {
  FakeEuroc fake;
  const auto dataset = EurocDataset::open(fake.sequence);
  const StereoFrame frame = dataset.load(2);  // left image 3 of cam0, right image 2 of cam1
  EXPECT_EQ(frame.index, 2U);
  ASSERT_EQ(frame.left.type(), CV_8UC1);
  ASSERT_EQ(frame.right.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(frame.left, grey_image(3), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(frame.right, grey_image(102), cv::NORM_INF), 0.0);
}

TEST(EurocGroundTruth, IsTheCam0PoseComposedFromBodyPoseAndExtrinsics) {
  FakeEuroc fake;
  // Body pose: 90 degrees about z (q_RS w x y z = cos 45, 0, 0, sin 45) at (1, 2, 3).
  const double c = std::sqrt(0.5);
  fake.write_ground_truth(
      fmt::format("1403636579763555584, 1.0, 2.0, 3.0, {0}, 0.0, 0.0, {0}, 0,0,0, 0,0,0, 0,0,0\n"
                  "1403636579768555520,4.0,5.0,6.0,1.0,0.0,0.0,0.0,0,0,0,0,0,0,0,0,0\n",
                  c));
  const auto dataset = EurocDataset::open(fake.sequence);
  ASSERT_TRUE(dataset.ground_truth().has_value());
  const Trajectory& gt = *dataset.ground_truth();
  ASSERT_EQ(gt.size(), 2U);
  EXPECT_NEAR(gt[0].timestamp, 1403636579.763555584, 1e-6);

  Eigen::Matrix4d world_from_body = Eigen::Matrix4d::Identity();
  world_from_body.topLeftCorner<3, 3>() =
      Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_from_body.topRightCorner<3, 1>() = Eigen::Vector3d(1.0, 2.0, 3.0);
  const Eigen::Matrix4d body_from_cam0 = dataset.left_camera().body_from_camera.matrix();
  const Eigen::Matrix4d expected = world_from_body * body_from_cam0;
  EXPECT_LT((gt[0].pose.matrix() - expected).cwiseAbs().maxCoeff(), 1e-9);
  // The camera centre is the body position plus the rotated lever arm (-0.0216, -0.0647, 0.0098).
  EXPECT_NEAR(gt[0].pose.translation().x(), 1.0 + 0.064676986768, 1e-9);
  EXPECT_NEAR(gt[0].pose.translation().y(), 2.0 - 0.0216401454975, 1e-9);
  EXPECT_NEAR(gt[1].pose.translation().z(), 6.0 + 0.00981073058949, 1e-9);
}

// ---- broken inputs --------------------------------------------------------------------------

TEST(EurocDatasetErrors, MissingFolders) {
  test::TempDir dir;
  expect_error([&] { (void)EurocDataset::open(dir / "nowhere"); },
               {"nowhere", "dataset folder does not exist"});
  expect_error([&] { (void)EurocDataset::open(dir.path()); }, {"has no mav0/ folder"});
  FakeEuroc fake;
  std::filesystem::remove_all(fake.mav0 / "cam1");
  expect_error([&] { (void)EurocDataset::open(fake.sequence); }, {"cam1", "missing"});
}

TEST(EurocDatasetErrors, MissingFiles) {
  {
    FakeEuroc fake;
    std::filesystem::remove(fake.mav0 / "cam0" / "sensor.yaml");
    expect_error([&] { (void)EurocDataset::open(fake.sequence); },
                 {"cam0/sensor.yaml", "does not exist"});
  }
  {
    FakeEuroc fake;
    std::filesystem::remove(fake.mav0 / "cam1" / "data.csv");
    expect_error([&] { (void)EurocDataset::open(fake.sequence); }, {"cam1/data.csv", "missing"});
  }
}

// Found by fuzz/euroc_camera_fuzzer (first as " c:4\n :"): on this input OpenCV's YAML parser
// throws std::length_error, not cv::Exception, which used to escape read_euroc_camera().
TEST(EurocCameraYamlErrors, InputThatMakesOpenCvThrowLengthErrorIsAnError) {
  test::TempDir dir;
  const auto yaml = dir / "sensor.yaml";
  test::write_file(yaml, "a:\n c:4\n :");
  expect_error([&] { (void)read_euroc_camera(yaml); }, {"sensor.yaml", "cannot be parsed as YAML"});
}

// Found by fuzz/euroc_camera_fuzzer: OpenCV 4.6's YAML parser loops forever on this file.
TEST(EurocCameraYamlErrors, ValueOnADocumentMarkerLineIsAnErrorNotAHang) {
  test::TempDir dir;
  const auto yaml = dir / "sensor.yaml";
  test::write_file(yaml, "----S--\n----\n ");
  expect_error([&] { (void)read_euroc_camera(yaml); },
               {"sensor.yaml", "line 1", "document marker"});
}

struct BrokenCsv {
  std::string name;
  std::string text;
  std::vector<std::string> words;
};

class BrokenEurocCsv : public ::testing::TestWithParam<BrokenCsv> {};

TEST_P(BrokenEurocCsv, NamesTheFileAndLine) {
  FakeEuroc fake;
  test::write_file(fake.mav0 / "cam0" / "data.csv", GetParam().text);
  auto words = GetParam().words;
  words.emplace_back("cam0/data.csv");
  expect_error([&] { (void)EurocDataset::open(fake.sequence); }, words);
}

INSTANTIATE_TEST_SUITE_P(
    ImageLists, BrokenEurocCsv,
    ::testing::Values(BrokenCsv{"no_filename",
                                "#timestamp [ns],filename\n1403636579763555584\n",
                                {"line 2: expected 'timestamp [ns],filename', found 1 values"}},
                      BrokenCsv{"fractional_stamp",
                                "#h\n1403636579.763555584,1403636579763555584.png\n",
                                {"line 2: timestamp '1403636579.763555584' is not a whole number"}},
                      BrokenCsv{"duplicate_stamp",
                                "1403636579763555584,1403636579763555584.png\n"
                                "1403636579763555584,1403636579763555584.png\n",
                                {"line 2: timestamp 1403636579763555584 is a duplicate of line 1"}},
                      BrokenCsv{"decreasing_stamp",
                                "1403636579813555456,1403636579813555456.png\n"
                                "1403636579763555584,1403636579763555584.png\n",
                                {"line 2", "is before line 1"}},
                      BrokenCsv{"missing_image",
                                "1403636579763555584,absent.png\n",
                                {"line 1: image 'absent.png' does not exist"}},
                      // Found by fuzz/rgbd_dataset_fuzzer in the TUM lists; EuRoC's list had
                      // the same std::filesystem_error on a name longer than the system allows.
                      BrokenCsv{"image_name_too_long",
                                "1403636579763555584," + std::string(300, 'g') + ".png\n",
                                {"line 1: image 'ggg", "does not exist"}},
                      BrokenCsv{"empty", "#timestamp [ns],filename\n", {"lists no images"}}),
    [](const auto& info) { return info.param.name; });

TEST(EurocDatasetErrors, ZeroStereoPairs) {
  FakeEuroc fake;
  fake.write_camera("cam1", {1403636590000000000}, kCam1BodyFromSensor, 0);
  expect_error([&] { (void)EurocDataset::open(fake.sequence); }, {"zero stereo pairs"});
}

struct BrokenYaml {
  std::string name;
  std::string from;  // replaced in the valid sensor.yaml
  std::string to;
  std::string problem;
};

class BrokenSensorYaml : public ::testing::TestWithParam<BrokenYaml> {};

TEST_P(BrokenSensorYaml, NamesTheFileAndKey) {
  FakeEuroc fake;
  std::string text = sensor_yaml(kCam0BodyFromSensor, "[458.654, 457.296, 20.215, 14.375]");
  const auto at = text.find(GetParam().from);
  ASSERT_NE(at, std::string::npos) << GetParam().from;
  text.replace(at, GetParam().from.size(), GetParam().to);
  const auto file = fake.mav0 / "cam0" / "sensor.yaml";
  test::write_file(file, text);
  expect_error([&] { (void)read_euroc_camera(file); }, {"cam0/sensor.yaml", GetParam().problem});
}

INSTANTIATE_TEST_SUITE_P(
    SensorYaml, BrokenSensorYaml,
    ::testing::Values(
        BrokenYaml{"fisheye", "camera_model: pinhole", "camera_model: omni",
                   "key 'camera_model' is 'omni'; only pinhole is supported"},
        BrokenYaml{"equidistant", "distortion_model: radial-tangential",
                   "distortion_model: equidistant", "key 'distortion_model' is 'equidistant'"},
        BrokenYaml{"three_intrinsics", "[458.654, 457.296, 20.215, 14.375]",
                   "[458.654, 457.296, 20.215]", "key 'intrinsics' must be a sequence of 4"},
        BrokenYaml{"negative_focal", "[458.654, 457.296, 20.215, 14.375]",
                   "[-458.654, 457.296, 20.215, 14.375]", "focal lengths fu, fv must be > 0"},
        BrokenYaml{"principal_point_outside", "[458.654, 457.296, 20.215, 14.375]",
                   "[458.654, 457.296, 367.215, 248.375]", "principal point (cu, cv) is outside"},
        BrokenYaml{"no_resolution", "resolution: [40, 30]\n", "", "key 'resolution' is missing"},
        BrokenYaml{"fractional_resolution", "resolution: [40, 30]", "resolution: [40.5, 30]",
                   "key 'resolution' must be two positive integers"},
        BrokenYaml{"no_model", "camera_model: pinhole\n", "", "key 'camera_model' is missing"},
        BrokenYaml{"three_by_four", "cols: 4\n  rows: 4", "cols: 4\n  rows: 3",
                   "key 'T_BS' must be 4x4"},
        BrokenYaml{"not_rigid", "0.0148655429818, -0.999880929698",
                   "0.5148655429818, -0.999880929698", "key 'T_BS' is not a rigid transform"},
        BrokenYaml{"short_data", ",\n         0.0, 0.0, 0.0, 1.0]", "]",
                   "key 'T_BS.data' must be a sequence of 16"},
        BrokenYaml{"syntax", "resolution: [40, 30]", "resolution: [40, 30",
                   "cannot be parsed as YAML"}),
    [](const auto& info) { return info.param.name; });

TEST(EurocGroundTruthErrors, NameTheFileAndLine) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"1403636579763555584,1,2,3,1,0,0\n", "line 2: expected at least 8 values"},
      {"1403636579763555584,1,2,x,1,0,0,0\n", "line 2: 'x' is not a number"},
      {"1403636579763555584,1,2,3,0,0,0,0\n", "line 2: the quaternion q_RS is zero"},
      {"1403636579763555584,1,2,3,1,0,0,0\n1403636579763555584,1,2,3,1,0,0,0\n",
       "line 3: timestamp 1403636579763555584 does not increase"},
      {"", "lists no poses"}};
  for (const auto& [rows, problem] : cases) {
    FakeEuroc fake;
    fake.write_ground_truth(rows);
    expect_error([&] { (void)EurocDataset::open(fake.sequence); },
                 {"state_groundtruth_estimate0/data.csv", problem});
  }
}

TEST(EurocDatasetLoadErrors, WrongImages) {
  FakeEuroc fake;
  const auto dataset = EurocDataset::open(fake.sequence);
  test::write_image(dataset.record(0).left_path,
                    cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(1, 2, 3)));
  expect_error([&] { (void)dataset.load(0); }, {dataset.record(0).left_path.string(),
                                                "must be 8-bit grey", "8-bit unsigned 3-channel"});
  test::write_image(dataset.record(1).right_path, cv::Mat::zeros(kHeight, kWidth + 2, CV_8UC1));
  expect_error([&] { (void)dataset.load(1); },
               {dataset.record(1).right_path.string(), "image is 42x30, expected 40x30"});
  test::write_file(dataset.record(2).left_path, "garbage");
  expect_error([&] { (void)dataset.load(2); }, {"cannot be decoded"});
  expect_error([&] { (void)dataset.load(4); }, {"frame 4 does not exist"});
}

}  // namespace
}  // namespace stillslam
