// The C++ model registry, models/manifest.json and the files in shared/models must agree, and
// a missing or damaged model file must stop make_detector() with an error naming the file.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "stillslam/semantics/model_registry.hpp"
#include "stillslam/semantics/object_detector.hpp"
#include "stillslam/semantics/sha256.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/source_tree.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

nlohmann::json read_manifest() {
  const std::filesystem::path path = source_tree_dir() / "models" / "manifest.json";
  std::ifstream stream(path);
  EXPECT_TRUE(stream.good()) << path;
  return nlohmann::json::parse(stream);
}

const nlohmann::json* find_file(const nlohmann::json& model, const std::string& name) {
  for (const auto& file : model.at("files")) {
    if (file.at("name") == name) {
      return &file;
    }
  }
  return nullptr;
}

std::set<std::string> manifest_names_of_kind(const nlohmann::json& manifest,
                                             const std::string& kind) {
  std::set<std::string> names;
  for (const auto& model : manifest.at("models")) {
    if (model.at("kind") == kind) {
      names.insert(model.at("name").get<std::string>());
    }
  }
  return names;
}

const nlohmann::json* find_model_entry(const nlohmann::json& manifest, const std::string& name) {
  for (const auto& candidate : manifest.at("models")) {
    if (candidate.at("name") == name) {
      return &candidate;
    }
  }
  return nullptr;
}

// The manifest entry `model` lists the registry's input size and files with their sha256.
void expect_entry_agrees(const nlohmann::json& model, cv::Size input_size, bool fixed_input_size,
                         const std::vector<ModelFile>& files) {
  EXPECT_EQ(model.at("input_size")[0].get<int>(), input_size.width);
  EXPECT_EQ(model.at("input_size")[1].get<int>(), input_size.height);
  EXPECT_EQ(model.at("fixed_input_size").get<bool>(), fixed_input_size);
  for (const ModelFile& file : files) {
    const nlohmann::json* entry = find_file(model, file.name);
    ASSERT_NE(entry, nullptr) << file.name;
    EXPECT_EQ(entry->value("sha256", std::string()), file.sha256) << file.name;
  }
}

TEST(ModelRegistry, AgreesWithTheManifest) {
  const nlohmann::json manifest = read_manifest();
  std::set<std::string> registry_names;
  for (const ModelSpec& spec : model_registry()) {
    registry_names.insert(spec.name);
    SCOPED_TRACE(spec.name);
    const nlohmann::json* model = find_model_entry(manifest, spec.name);
    ASSERT_NE(model, nullptr);
    EXPECT_EQ(parse_decoder_kind(model->at("decoder").get<std::string>()), spec.decoder);
    std::vector<ModelFile> files{spec.network, spec.class_names};
    if (spec.config) {
      files.push_back(*spec.config);
    }
    expect_entry_agrees(*model, spec.input_size, spec.fixed_input_size, files);
  }
  EXPECT_EQ(registry_names, manifest_names_of_kind(manifest, "detector"));
  EXPECT_EQ(DetectorSettings{}.model, "yolox_nano");
}

TEST(ModelRegistry, PersonSegmentersAgreeWithTheManifest) {
  const nlohmann::json manifest = read_manifest();
  std::set<std::string> registry_names;
  for (const SegmenterSpec& spec : segmenter_registry()) {
    registry_names.insert(spec.name);
    SCOPED_TRACE(spec.name);
    const nlohmann::json* model = find_model_entry(manifest, spec.name);
    ASSERT_NE(model, nullptr);
    expect_entry_agrees(*model, spec.input_size, spec.fixed_input_size, {spec.network});
  }
  EXPECT_EQ(registry_names, manifest_names_of_kind(manifest, "person_segmenter"));
  EXPECT_EQ(find_segmenter("sinet_portrait").network.name, "SINet.onnx");
}

TEST(ModelRegistry, ChecksumsMatchTheSharedFiles) {
  STILLSLAM_REQUIRE_SHARED(models, "models");
  const nlohmann::json manifest = read_manifest();
  int checked = 0;
  for (const auto& model : manifest.at("models")) {
    for (const auto& file : model.at("files")) {
      const std::filesystem::path path =
          models / model.at("name").get<std::string>() / file.at("name").get<std::string>();
      if (!file.contains("sha256") || model.value("user_supplied", false)) {
        continue;
      }
      SCOPED_TRACE(path.string());
      ASSERT_TRUE(std::filesystem::exists(path));
      EXPECT_EQ(sha256_hex_of_file(path), file.at("sha256").get<std::string>());
      ++checked;
    }
  }
  EXPECT_GE(checked, 17);
}

TEST(ModelRegistry, UnknownModelNamesTheKnownOnes) {
  try {
    find_model("yolov99");
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("yolox_nano"), std::string::npos);
  }
}

std::string error_of(const DetectorSettings& settings) {
  try {
    make_detector(settings);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

// A writable copy of one shared model folder.
void copy_model(const std::filesystem::path& shared_models, const std::string& model,
                const std::filesystem::path& models_dir) {
  std::filesystem::create_directories(models_dir / model);
  for (const auto& entry : std::filesystem::directory_iterator(shared_models / model)) {
    std::filesystem::copy_file(entry.path(), models_dir / model / entry.path().filename());
  }
}

void truncate_file(const std::filesystem::path& file, std::uintmax_t kept_bytes) {
  std::filesystem::permissions(file, std::filesystem::perms::owner_write,
                               std::filesystem::perm_options::add);
  std::filesystem::resize_file(file, kept_bytes);
}

TEST(MakeDetector, MissingModelFileIsAnErrorNamingIt) {
  test::TempDir dir;
  DetectorSettings settings;
  settings.models_dir = dir.path();
  const std::string message = error_of(settings);
  EXPECT_NE(message.find((dir.path() / "yolox_nano" / "yolox_nano.onnx").string()),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("missing"), std::string::npos) << message;
}

TEST(MakeDetector, TruncatedOnnxFailsItsChecksumAndCvDnnAlike) {
  STILLSLAM_REQUIRE_SHARED(models, "models");
  test::TempDir dir;
  copy_model(models, "yolox_nano", dir.path());
  const auto onnx = dir.path() / "yolox_nano" / "yolox_nano.onnx";
  truncate_file(onnx, 100000);
  DetectorSettings settings;
  settings.models_dir = dir.path();
  std::string message = error_of(settings);
  EXPECT_NE(message.find(onnx.string()), std::string::npos) << message;
  EXPECT_NE(message.find("sha256"), std::string::npos) << message;
  // Without the checksum cv::dnn itself refuses the file; the error still names it.
  settings.verify_checksums = false;
  message = error_of(settings);
  EXPECT_NE(message.find(onnx.string()), std::string::npos) << message;
  EXPECT_NE(message.find("cv::dnn"), std::string::npos) << message;
}

TEST(MakeDetector, TruncatedDarknetWeightsAreCaughtByTheChecksum) {
  // cv::dnn loads a truncated .weights file without complaint: only the sha256 catches it.
  STILLSLAM_REQUIRE_SHARED(models, "models");
  test::TempDir dir;
  copy_model(models, "yolo_fastest_1.1_xl", dir.path());
  const auto weights = dir.path() / "yolo_fastest_1.1_xl" / "yolo-fastest-1.1-xl.weights";
  truncate_file(weights, 1000000);
  DetectorSettings settings;
  settings.model = "yolo_fastest_1.1_xl";
  settings.models_dir = dir.path();
  const std::string message = error_of(settings);
  EXPECT_NE(message.find(weights.string()), std::string::npos) << message;
  EXPECT_NE(message.find("corrupt"), std::string::npos) << message;
}

TEST(MakeDetector, InputSizeOverridesAreChecked) {
  STILLSLAM_REQUIRE_SHARED(models, "models");
  DetectorSettings settings;
  settings.models_dir = models;
  settings.model = "fastestdet";
  settings.input_size = {416, 416};
  EXPECT_NE(error_of(settings).find("only takes 352x352"), std::string::npos);
  settings.model = "yolox_nano";
  settings.input_size = {400, 300};
  EXPECT_NE(error_of(settings).find("multiples of 32"), std::string::npos);
  settings.input_size = {416, 320};
  EXPECT_EQ(make_detector(settings)->input_size(), cv::Size(416, 320));
}

TEST(MakeDetector, UserSuppliedModelWithoutFilesSaysWhatIsMissing) {
  test::TempDir dir;
  DetectorSettings settings;
  settings.models_dir = dir.path();
  settings.model = "yolov8n-seg";
  EXPECT_NE(error_of(settings).find("yolov8n-seg.onnx"), std::string::npos);
}

}  // namespace
}  // namespace stillslam
