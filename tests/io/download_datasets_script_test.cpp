// scripts/download_datasets.sh against local archives with file:// URLs: checksums, archive and
// layout checks and the settings it writes, without the network (the real sites cannot be reached
// from the test machines).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "stillslam/io/euroc_dataset.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/semantics/sha256.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/util/source_tree.hpp"
#include "support/process.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

namespace fs = std::filesystem;
const std::string kScript = (source_tree_dir() / "scripts" / "download_datasets.sh").string();

void write_text(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

void write_image(const fs::path& file, int type) {
  fs::create_directories(file.parent_path());
  cv::imwrite(file.string(), cv::Mat(48, 64, type, cv::Scalar::all(100)));
}

// An EuRoC sensor.yaml as ASL writes it; the cameras differ by `x` metres along x.
std::string sensor_yaml(double x) {
  return "sensor_type: camera\ncomment: VI-Sensor cam\nT_BS:\n  cols: 4\n  rows: 4\n  data: [1.0, "
         "0.0, 0.0, " +
         std::to_string(x) +
         ",\n         0.0, 1.0, 0.0, 0.0,\n         0.0, 0.0, 1.0, 0.0,\n         0.0, 0.0, 0.0, "
         "1.0]\nrate_hz: 20\nresolution: [752, 480]\ncamera_model: pinhole\nintrinsics: [458.654, "
         "457.296, 367.215, 248.375]\ndistortion_model: radial-tangential\n"
         "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n";
}

class DownloadDatasets : public ::testing::Test {
 protected:
  void SetUp() override {
    if (test::run_command("command -v curl || command -v wget").exit_code != 0 ||
        test::run_command("command -v tar && (command -v unzip || command -v python3)").exit_code !=
            0) {
      GTEST_SKIP() << "skipped: needs curl or wget, tar, and unzip or python3";
    }
  }

  // A two-frame freiburg3 sequence packed as TUM packs it: one top folder in a .tgz.
  fs::path make_tum_archive(bool with_second_image = true) {
    const fs::path sequence = dir_ / "src" / "rgbd_dataset_freiburg3_walking_xyz";
    write_image(sequence / "rgb" / "1.0.png", CV_8UC3);
    if (with_second_image) {
      write_image(sequence / "rgb" / "2.0.png", CV_8UC3);
    }
    write_image(sequence / "depth" / "1.0.png", CV_16UC1);
    write_image(sequence / "depth" / "2.0.png", CV_16UC1);
    write_text(sequence / "rgb.txt", "# color images\n1.0 rgb/1.0.png\n2.0 rgb/2.0.png\n");
    write_text(sequence / "depth.txt", "# depth maps\n1.0 depth/1.0.png\n2.0 depth/2.0.png\n");
    write_text(sequence / "groundtruth.txt", "1.0 0 0 0 0 0 0 1\n2.0 0.1 0 0 0 0 0 1\n");
    const fs::path archive = dir_ / "walking_xyz.tgz";
    EXPECT_EQ(test::run_command("tar -czf " + test::quoted(archive.string()) + " -C " +
                                test::quoted((dir_ / "src").string()) +
                                " rgbd_dataset_freiburg3_walking_xyz")
                  .exit_code,
              0);
    fs::remove_all(dir_ / "src");
    return archive;
  }

  void write_manifest(const std::string& name, const std::string& profile, const fs::path& archive,
                      const std::string& sha256 = "-") {
    write_text(dir_ / "datasets.tsv", "# name\tprofile\turl\tsha256\n" + name + "\t" + profile +
                                          "\tfile://" + archive.string() + "\t" + sha256 + "\n");
  }

  test::CommandResult run(const std::string& arguments) {
    return test::run_command(kScript + " --manifest " +
                             test::quoted((dir_ / "datasets.tsv").string()) + " --dir " +
                             test::quoted(data().string()) + " " + arguments);
  }

  fs::path data() const { return dir_ / "data"; }

  // Installs `name` from `archive` and returns the settings written beside it (the file stillslam
  // run looks for).
  Settings install(const std::string& name, const std::string& profile, const fs::path& archive) {
    write_manifest(name, profile, archive);
    const auto result = run(name);
    EXPECT_EQ(result.exit_code, 0) << result.output;
    return load_settings(data() / name / "orbslam_settings.yaml").settings;
  }

  // Installing fr3_walking_xyz fails with `message` and leaves no folder behind.
  void expect_refused(const std::string& message) {
    const auto result = run("fr3_walking_xyz");
    EXPECT_EQ(result.exit_code, 1) << result.output;
    EXPECT_NE(result.output.find(message), std::string::npos) << result.output;
    EXPECT_FALSE(fs::exists(data() / "fr3_walking_xyz"));
  }

  test::TempDir dir_;
};

TEST_F(DownloadDatasets, InstallsATumSequenceThatRunReadsAndRecordsItsChecksum) {
  const auto archive = make_tum_archive();
  // freiburg3's published calibration.
  const auto settings = install("fr3_walking_xyz", "tum3", archive);
  const fs::path folder = data() / "fr3_walking_xyz";
  EXPECT_DOUBLE_EQ(settings.camera.camera.fx(), 535.4);
  EXPECT_DOUBLE_EQ(settings.camera.camera.cy(), 247.6);
  EXPECT_EQ(RgbdDataset::open_tum(folder).size(), 2U);
  std::ifstream sums(data() / "SHA256SUMS");
  std::string sha;
  std::string file;
  sums >> sha >> file;
  EXPECT_EQ(sha, sha256_hex_of_file(archive));
  EXPECT_EQ(file, "walking_xyz.tgz");
  EXPECT_FALSE(fs::exists(data() / ".downloads" / "walking_xyz.tgz"));  // removed once unpacked

  const auto again = run("fr3_walking_xyz");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("already there"), std::string::npos) << again.output;
  const auto verified = run("--verify fr3_walking_xyz");
  EXPECT_EQ(verified.exit_code, 0) << verified.output;
}

TEST_F(DownloadDatasets, RefusesAnArchiveWhoseChecksumDiffersFromTheRecordedOne) {
  const auto archive = make_tum_archive();
  write_manifest("fr3_walking_xyz", "tum3", archive);
  ASSERT_EQ(run("fr3_walking_xyz").exit_code, 0);
  fs::remove_all(data() / "fr3_walking_xyz");
  std::ofstream(archive, std::ios::app) << "tampered";
  expect_refused("sha256 mismatch");
}

TEST_F(DownloadDatasets, RefusesAManifestChecksumThatDoesNotMatch) {
  const auto archive = make_tum_archive();
  write_manifest("fr3_walking_xyz", "tum3", archive, std::string(64, '0'));
  expect_refused("sha256 mismatch");
}

TEST_F(DownloadDatasets, RefusesATruncatedArchiveAndLeavesNoFolder) {
  const auto archive = make_tum_archive();
  fs::resize_file(archive, fs::file_size(archive) / 2);
  write_manifest("fr3_walking_xyz", "tum3", archive);
  expect_refused("is not a complete tgz archive");
}

TEST_F(DownloadDatasets, RefusesASequenceWhoseListNamesAMissingImage) {
  const auto archive = make_tum_archive(/*with_second_image=*/false);
  write_manifest("fr3_walking_xyz", "tum3", archive);
  expect_refused("rgb.txt names images that are not there: rgb/2.0.png");
}

TEST_F(DownloadDatasets, InstallsAnEurocZipWithSettingsFromItsOwnSensorFiles) {
  const fs::path mav0 = dir_ / "src" / "mav0";
  for (const auto& [camera, x] : {std::pair{"cam0", 0.0}, std::pair{"cam1", 0.11}}) {
    write_text(mav0 / camera / "sensor.yaml", sensor_yaml(x));
    write_text(mav0 / camera / "data.csv", "#timestamp [ns],filename\n1403715273262142976,1.png\n");
    write_image(mav0 / camera / "data" / "1.png", CV_8UC1);
  }
  const fs::path archive = dir_ / "V1_01_easy.zip";
  ASSERT_EQ(test::run_command("cd " + test::quoted((dir_ / "src").string()) +
                              " && python3 -c \"import shutil; shutil.make_archive('" +
                              (dir_ / "V1_01_easy").string() + "', 'zip', '.', 'mav0')\"")
                .exit_code,
            0);
  const auto settings = install("V1_01_easy", "euroc", archive);
  const fs::path folder = data() / "V1_01_easy";
  EXPECT_DOUBLE_EQ(settings.camera.camera.fx(), 458.654);
  EXPECT_NEAR(settings.camera.bf, 458.654 * 0.11, 1e-6);
  EXPECT_EQ(read_euroc_camera(folder / "mav0" / "cam0" / "sensor.yaml").camera.width(), 752);
  EXPECT_EQ(EurocDataset::open(folder).size(), 1U);
}

TEST_F(DownloadDatasets, NamesAnUnknownDataset) {
  const auto archive = make_tum_archive();
  write_manifest("fr3_walking_xyz", "tum3", archive);
  const auto result = run("fr9_nothing");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("unknown dataset 'fr9_nothing'"), std::string::npos)
      << result.output;
}

}  // namespace
}  // namespace stillslam
