// scripts/download_models.sh against a local manifest with file:// URLs: the checksum logic
// without the network.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "stillslam/semantics/sha256.hpp"
#include "stillslam/util/source_tree.hpp"
#include "support/process.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

const std::string kScript = (source_tree_dir() / "scripts" / "download_models.sh").string();

class DownloadScript : public ::testing::Test {
 protected:
  void SetUp() override {
    if (test::run_command("command -v curl || command -v wget").exit_code != 0) {
      GTEST_SKIP() << "skipped: neither curl nor wget is installed";
    }
    std::ofstream(dir_ / "weights.bin", std::ios::binary) << std::string(5000, 'w');
  }

  void write_manifest(const std::string& sha256) {
    const nlohmann::json manifest = {
        {"models",
         {{{"name", "tiny"},
           {"files",
            {{{"name", "weights.bin"},
              {"sha256", sha256},
              {"url", "file://" + (dir_ / "weights.bin").string()}},
             {{"name", "tiny.names"}, {"sha256", sha256_hex("thing\n")}, {"content", "thing\n"}}}}},
          {{"name", "exported"},
           {"user_supplied", true},
           {"files", {{{"name", "exported.onnx"}}}}}}}};
    std::ofstream(dir_ / "manifest.json") << manifest.dump(2);
  }

  test::CommandResult run(const std::string& models) {
    return test::run_command(kScript + " --manifest " +
                             test::quoted((dir_ / "manifest.json").string()) + " --models-dir " +
                             test::quoted((dir_ / "models").string()) + " " + models);
  }

  test::TempDir dir_;
};

TEST_F(DownloadScript, InstallsFilesWhoseChecksumMatches) {
  write_manifest(sha256_hex(std::string(5000, 'w')));
  const auto result = run("");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(sha256_hex_of_file(dir_ / "models" / "tiny" / "weights.bin"),
            sha256_hex(std::string(5000, 'w')));
  EXPECT_EQ(sha256_hex_of_file(dir_ / "models" / "tiny" / "tiny.names"), sha256_hex("thing\n"));
  EXPECT_NE(result.output.find("user-supplied"), std::string::npos) << result.output;
  // A second run keeps the verified files.
  const auto again = run("tiny");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("already there"), std::string::npos) << again.output;
}

TEST_F(DownloadScript, RefusesAFileWithTheWrongChecksum) {
  write_manifest(std::string(64, '0'));
  const auto result = run("tiny");
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("sha256 mismatch"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "models" / "tiny" / "weights.bin"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "models" / "tiny" / "weights.bin.partial"));
}

TEST_F(DownloadScript, UnreachableUrlFailsClearly) {
  write_manifest(sha256_hex(std::string(5000, 'w')));
  std::filesystem::remove(dir_ / "weights.bin");
  const auto result = run("tiny");
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("download failed"), std::string::npos) << result.output;
}

TEST_F(DownloadScript, UnknownModelIsAnError) {
  write_manifest(sha256_hex(std::string(5000, 'w')));
  const auto result = run("nonesuch");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("no model 'nonesuch'"), std::string::npos) << result.output;
}

}  // namespace
}  // namespace stillslam
