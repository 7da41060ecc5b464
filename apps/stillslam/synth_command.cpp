// `stillslam synth`: writes a deterministic synthetic RGB-D sequence in the TUM layout.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "stillslam/synth/dataset_writer.hpp"
#include "stillslam/synth/synth_settings.hpp"

namespace stillslam::cli {
namespace {

struct SynthOptions {
  std::string out;
  std::string scenario = "dynamic";
  std::string layout = "tum";
  int width = 0;
  int height = 0;
  double exposure_ms = 0.0;
  bool quiet = false;
  synth::SynthSettings settings;
};

void run_synth(const SynthOptions& options) {
  synth::SynthSettings settings = options.settings;
  settings.scenario = synth::parse_scenario(options.scenario);
  settings.layout = synth::parse_layout(options.layout);
  settings.exposure.exposure_s = options.exposure_ms * 1e-3;
  if (options.width > 0 || options.height > 0) {
    settings = settings.with_image_size(options.width > 0 ? options.width : settings.width,
                                        options.height > 0 ? options.height : settings.height);
  }
  settings.validate();
  std::size_t next_report = 1;
  const synth::SynthProgress progress = [&](std::size_t done, std::size_t total) {
    // Roughly every 10 %, on stderr so stdout stays the summary.
    if (!options.quiet && done * 10 >= next_report * total) {
      std::cerr << fmt::format("synth: {}/{} frames\n", done, total);
      next_report = done * 10 / total + 1;
    }
  };
  const synth::SynthWriteSummary summary =
      synth::write_synthetic_dataset(settings, options.out, progress);
  std::cout << fmt::format(
      "wrote {} frames ({}x{}, {} Hz, scenario {}, seed {}{}) to {}\n"
      "  {}\n"
      "  frames showing moving objects: {}\n"
      "  took {:.2f} s (scene and textures {:.2f} s, frames {:.2f} s)\n",
      summary.frames, settings.width, settings.height, settings.fps,
      synth::to_string(settings.scenario), settings.seed,
      settings.depth_noise.enabled ? ", depth noise" : "", summary.directory.string(),
      settings.layout == synth::SynthLayout::euroc
          ? "mav0/cam0 mav0/cam1 (data/, data.csv, sensor.yaml) "
            "mav0/state_groundtruth_estimate0/data.csv masks/ masks.txt orbslam_settings.yaml "
            "synth.json"
          : "rgb/ depth/ masks/ rgb.txt depth.txt masks.txt associations.txt groundtruth.txt "
            "orbslam_settings.yaml synth.json",
      summary.frames_with_moving_pixels, summary.total_seconds, summary.scene_seconds,
      summary.frames_seconds);
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto options = std::make_shared<SynthOptions>();
  CLI::App* command = app.add_subcommand(
      "synth", "Write a synthetic RGB-D sequence (TUM layout, ground truth, moving-object masks)");
  command->add_option("--out", options->out, "Output folder (replaced if it is an earlier output)")
      ->required();
  command
      ->add_option("--scenario", options->scenario, "static, dynamic, loop, weak_texture or crowd")
      ->check(CLI::IsMember({"static", "dynamic", "loop", "weak_texture", "crowd"}))
      ->capture_default_str();
  command->add_option("--frames", options->settings.frames, "Number of frames")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--seed", options->settings.seed, "Random seed of the room and path")
      ->capture_default_str();
  command->add_option("--fps", options->settings.fps, "Frame rate (Hz)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command
      ->add_option("--loop-revisit", options->settings.loop_revisit,
                   "loop: fraction of a revolution retraced after the start (0..1)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  command
      ->add_option("--layout", options->layout,
                   "tum (RGB-D: colour, depth) or euroc (a rectified grey stereo pair in "
                   "EuRoC's mav0/cam0, cam1 layout)")
      ->check(CLI::IsMember({"tum", "euroc"}))
      ->capture_default_str();
  command
      ->add_option("--baseline", options->settings.stereo_baseline,
                   "euroc: the stereo baseline (m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--width", options->width, "Image width (intrinsics scale with it)");
  command->add_option("--height", options->height, "Image height (intrinsics scale with it)");
  command
      ->add_option("--exposure-ms", options->exposure_ms,
                   "Motion blur: each colour image averages the views across an exposure this "
                   "long (camera and movers both move; 0 = sharp; at most 1000 / fps)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command
      ->add_option("--exposure-samples", options->settings.exposure.samples,
                   "Renders averaged per blurred image (2..64)")
      ->capture_default_str();
  command->add_flag("--depth-noise", options->settings.depth_noise.enabled,
                    "Kinect-like depth noise, disparity quantisation and dropouts");
  command->add_flag("--quiet", options->quiet, "No progress messages");
  command->callback([options] { run_synth(*options); });
}

}  // namespace stillslam::cli
