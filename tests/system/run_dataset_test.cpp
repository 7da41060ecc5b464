// Which sensor a folder gives a run, and the errors for a mode it cannot give.
#include "stillslam/system/run_dataset.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(RunDataset, AFolderWithMav0OrCam0IsStereoAnythingElseRgbd) {
  test::TempDir dir;
  std::filesystem::create_directories(dir / "euroc" / "mav0");
  std::filesystem::create_directories(dir / "mav0_itself" / "cam0");
  std::filesystem::create_directories(dir / "tum");
  EXPECT_EQ(sensor_of_folder(dir / "euroc"), SensorKind::stereo);
  EXPECT_EQ(sensor_of_folder(dir / "mav0_itself"), SensorKind::stereo);
  EXPECT_EQ(sensor_of_folder(dir / "tum"), SensorKind::rgbd);
  EXPECT_EQ(sensor_from_string("stereo"), SensorKind::stereo);
  EXPECT_EQ(sensor_from_string("mono"), SensorKind::monocular);
  EXPECT_EQ(sensor_from_string("stereoo"), std::nullopt);
  EXPECT_EQ(to_string(SensorKind::rgbd), "rgbd");
}

TEST(RunDataset, AModeTheFolderCannotGiveIsAnErrorNamingIt) {
  test::TempDir dir;
  std::filesystem::create_directories(dir / "euroc" / "mav0");
  std::filesystem::create_directories(dir / "tum");
  const auto message = [](const std::filesystem::path& folder, SensorKind sensor) {
    try {
      require_folder_gives(folder, sensor);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message(dir / "tum", SensorKind::stereo),
              AllOf(HasSubstr("tum"), HasSubstr("stereo mode reads EuRoC folders")));
  EXPECT_THAT(message(dir / "euroc", SensorKind::rgbd),
              AllOf(HasSubstr("euroc"), HasSubstr("no depth images")));
  // Monocular reads either layout (the colour or cam0 images).
  EXPECT_EQ(message(dir / "tum", SensorKind::monocular), "no error");
  EXPECT_EQ(message(dir / "euroc", SensorKind::monocular), "no error");
  EXPECT_EQ(message(dir / "tum", SensorKind::rgbd), "no error");
  EXPECT_EQ(message(dir / "euroc", SensorKind::stereo), "no error");
}

}  // namespace
}  // namespace stillslam
