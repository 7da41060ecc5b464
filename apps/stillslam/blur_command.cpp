// `stillslam blur --dataset D --out O --exposure-ms E`: a copy of a TUM-layout RGB-D sequence
// with motion blur rendered from its ground-truth motion and depth (enhance/blurred_sequence).

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "dataset_settings.hpp"
#include "stillslam/enhance/blurred_sequence.hpp"
#include "stillslam/system/run_dataset.hpp"

namespace stillslam::cli {
namespace {

struct BlurArgs {
  std::filesystem::path dataset;
  std::filesystem::path out;
  std::filesystem::path settings;
  double exposure_ms = 20.0;
  int samples = 16;
};

}  // namespace

void add_blur_command(CLI::App& app) {
  auto args = std::make_shared<BlurArgs>();
  CLI::App* blur = app.add_subcommand(
      "blur",
      "Write a copy of an RGB-D sequence (TUM layout, with ground truth) whose colour frames "
      "carry the motion blur of a longer exposure, rendered from the ground-truth motion and "
      "the depth");
  blur->add_option("--dataset", args->dataset, "TUM-layout folder with groundtruth.txt")
      ->required()
      ->check(CLI::ExistingDirectory);
  blur->add_option("--out", args->out, "folder to write the blurred copy into")->required();
  blur->add_option("--settings", args->settings,
                   "ORB-SLAM2/3 settings file (default: DATASET/orbslam_settings.yaml)");
  blur->add_option("--exposure-ms", args->exposure_ms, "the exposure rendered (ms), > 0")
      ->check(CLI::PositiveNumber);
  blur->add_option("--samples", args->samples, "camera poses averaged across the exposure")
      ->check(CLI::Range(2, 256));
  blur->callback([args] {
    const DatasetSettings loaded =
        load_dataset_settings(args->dataset, args->settings, {}, SensorKind::rgbd);
    const Settings& settings = loaded.settings;
    const auto dataset =
        RgbdDataset::open_tum(args->dataset, settings.run.association_max_difference);
    const RgbdImageExpectations expect = rgbd_image_expectations(settings);
    const auto report = write_blurred_sequence(
        dataset, expect, settings.camera.camera, loaded.file,
        BlurredSequenceSettings{args->exposure_ms * 1e-3, args->samples}, args->out);
    std::cout << report.frames << " frames written to " << args->out.string() << ", "
              << report.blurred << " blurred over " << args->exposure_ms << " ms ("
              << report.frames - report.blurred << " outside the ground truth left sharp)";
    if (report.masks > 0) {
      std::cout << "; its " << report.masks << " ground-truth masks listed in masks.txt";
    }
    std::cout << '\n';
  });
}

}  // namespace stillslam::cli
