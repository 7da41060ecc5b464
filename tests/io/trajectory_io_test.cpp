#include "stillslam/io/trajectory_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string error_message(const std::filesystem::path& file) {
  try {
    read_tum_trajectory(file);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(ReadTumTrajectory, SkipsCommentsAndBlankLinesAndAcceptsCommasAndTabs) {
  const test::TempDir dir;
  const auto file = dir / "trajectory.txt";
  write_text(file,
             "# ground truth trajectory\n"
             "\n"
             "  # indented comment\n"
             "1.5 1 2 3 0 0 0 1\n"
             "2.25,4,5,6,0,0,0,1\r\n"
             "3.0\t7\t8\t9\t0 0 0 1\n"
             "   \n");
  const Trajectory trajectory = read_tum_trajectory(file);
  ASSERT_EQ(trajectory.size(), 3U);
  EXPECT_EQ(trajectory[0].timestamp, 1.5);
  EXPECT_EQ(trajectory[0].pose.translation(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(trajectory[1].timestamp, 2.25);
  EXPECT_EQ(trajectory[1].pose.translation(), Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(trajectory[2].pose.translation(), Eigen::Vector3d(7, 8, 9));
}

TEST(ReadTumTrajectory, KeepsFileOrderAndDuplicates) {
  const test::TempDir dir;
  const auto file = dir / "trajectory.txt";
  write_text(file, "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n");
  const Trajectory trajectory = read_tum_trajectory(file);
  ASSERT_EQ(trajectory.size(), 3U);
  EXPECT_EQ(trajectory[0].timestamp, 2.0);
  EXPECT_EQ(trajectory[1].timestamp, 1.0);
  EXPECT_EQ(trajectory[2].pose.translation().x(), 1.0);
}

TEST(ReadTumTrajectory, NormalisesTheQuaternionInQxQyQzQwOrder) {
  const test::TempDir dir;
  const auto file = dir / "trajectory.txt";
  // 2 * (0, 0, sin 45deg, cos 45deg): 90 degrees about z, given unnormalised.
  write_text(file, "0 0 0 0 0 0 1.4142135623730951 1.4142135623730951\n");
  const SE3 pose = read_tum_trajectory(file).at(0).pose;
  EXPECT_NEAR(pose.rotation().norm(), 1.0, 1e-15);
  EXPECT_NEAR(pose.rotation_angle(), M_PI / 2, 1e-12);
  EXPECT_LT((pose.rotation() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(ReadTumTrajectory, MalformedLinesNameTheFileAndLine) {
  const test::TempDir dir;
  const auto file = dir / "bad.txt";
  write_text(file, "# header\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
  EXPECT_NE(error_message(file).find(file.string() + ":3"), std::string::npos)
      << error_message(file);
  EXPECT_NE(error_message(file).find("found 7"), std::string::npos);

  write_text(file, "1 0 0 0 0 0 0 1\n2 0 0 x 0 0 0 1\n");
  EXPECT_NE(error_message(file).find(file.string() + ":2"), std::string::npos);
  EXPECT_NE(error_message(file).find("'x'"), std::string::npos);

  write_text(file, "1 0 0 0 0 0 0 1 9\n");
  EXPECT_NE(error_message(file).find(file.string() + ":1"), std::string::npos);

  write_text(file, "1 0 0 0 0 0 0 1.0.0\n");
  EXPECT_NE(error_message(file).find("1.0.0"), std::string::npos);
}

TEST(ReadTumTrajectory, NonFiniteValuesAndZeroQuaternionsAreErrors) {
  const test::TempDir dir;
  const auto file = dir / "bad.txt";
  for (const std::string line :
       {"1 nan 0 0 0 0 0 1", "1 0 inf 0 0 0 0 1", "1e999 0 0 0 0 0 0 1", "1 0 0 0 0 0 0 0"}) {
    write_text(file, "0 0 0 0 0 0 0 1\n" + line + "\n");
    EXPECT_NE(error_message(file).find(file.string() + ":2"), std::string::npos)
        << line << " -> " << error_message(file);
  }
}

TEST(ReadTumTrajectory, MissingFileIsAnErrorNamingIt) {
  const test::TempDir dir;
  EXPECT_NE(error_message(dir / "absent.txt").find("absent.txt"), std::string::npos);
}

Trajectory sample_trajectory() {
  Trajectory trajectory;
  for (int i = 0; i < 20; ++i) {
    const double t = 0.1 * i + 1e-3 * std::sin(i);
    trajectory.push_back({1341846313.637800 + 0.0333 * i,
                          SE3(so3_exp(Eigen::Vector3d(0.3 * t, -0.2, 1.7 * t + 0.1)),
                              Eigen::Vector3d(std::cos(t) / 3.0, -2.0 * t, 1e-7 * i))});
  }
  return trajectory;
}

TEST(WriteTumTrajectory, RoundTripsWithFullPrecision) {
  const test::TempDir dir;
  const auto file = dir / "out.txt";
  const Trajectory written = sample_trajectory();
  write_tum_trajectory(file, written);
  const Trajectory read = read_tum_trajectory(file);
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_NEAR(read[i].timestamp, written[i].timestamp, 5e-7);  // 6 decimals, as TUM
    EXPECT_EQ(read[i].pose.translation(), written[i].pose.translation());
    EXPECT_LT(read[i].pose.rotation().angularDistance(written[i].pose.rotation()), 1e-15);
  }
}

TEST(WriteTumTrajectory, PrintsTimestampsWithSixDecimals) {
  const test::TempDir dir;
  const auto file = dir / "out.txt";
  write_tum_trajectory(file, {{1341846313.6378, SE3()}});
  const std::string text = read_text(file);
  EXPECT_NE(text.find("\n1341846313.637800 0 0 0 0 0 0 1\n"), std::string::npos) << text;
}

TEST(WriteTumTrajectory, MissingDirectoryIsAnErrorNamingThePath) {
  const test::TempDir dir;
  const auto file = dir / "no-such-dir" / "out.txt";
  try {
    write_tum_trajectory(file, sample_trajectory());
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(file.string()), std::string::npos) << error.what();
  }
}

TEST(WriteKittiTrajectory, WritesTwelveRowMajorValuesPerPose) {
  const test::TempDir dir;
  const auto file = dir / "kitti.txt";
  const Trajectory written = sample_trajectory();
  write_kitti_trajectory(file, written);
  std::ifstream in(file);
  std::string line;
  std::size_t count = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(count, written.size());
    std::istringstream fields(line);
    std::vector<double> values;
    double value = 0.0;
    while (fields >> value) {
      values.push_back(value);
    }
    ASSERT_EQ(values.size(), 12U) << line;
    const Eigen::Matrix<double, 3, 4> expected = written[count].pose.matrix3x4();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(values[static_cast<std::size_t>(4 * r + c)], expected(r, c));
      }
    }
    ++count;
  }
  EXPECT_EQ(count, written.size());
}

}  // namespace
}  // namespace stillslam
