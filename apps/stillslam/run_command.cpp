// `stillslam run`: a dataset in, a trajectory, keyframes, stats and metrics out.

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include "commands.hpp"
#include "dataset_settings.hpp"
#include "stillslam/dense/dense_map_builder.hpp"
#include "stillslam/report/frame_thumbnails.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/system.hpp"
#include "stillslam/system/progress_display.hpp"
#include "stillslam/system/run_dataset.hpp"
#include "stillslam/system/run_outputs.hpp"
#include "stillslam/system/stereo_setup.hpp"
#include "stillslam/system/tracker_factory.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/termination_signals.hpp"
#include "stillslam/viewer/live_viewer.hpp"
#include "viewer_options.hpp"

namespace stillslam::cli {
namespace {

struct RunArguments {
  std::filesystem::path dataset;
  std::filesystem::path settings;
  std::filesystem::path out;
  bool deterministic = false;
  std::size_t first_frame = 0;
  std::size_t max_frames = 0;
  double playback_rate = 0.0;
  std::string tracker;
  std::string mode = "auto";
  std::vector<std::string> overrides;
  std::filesystem::path draw_dynamics;
  bool dense_map = false;
  BadFramePolicy bad_frames = BadFramePolicy::skip;
  MapPersistence map;
  std::optional<ViewerAddress> viewer;  // --viewer [PORT], --viewer-address
  double viewer_linger_s = 0.0;
};

// --viewer-linger: the page stays up with the final map for a while (or until Ctrl-C).
void linger(const LiveViewer& viewer, double seconds, const TerminationSignals& signals) {
  if (seconds <= 0.0) {
    return;
  }
  std::cout << "viewer: " << viewer.url() << " shows the finished run for " << seconds
            << " s (Ctrl-C to stop)" << std::endl;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end && !signals.stop_token().stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

void execute(const RunArguments& args) {
  // First, before any thread exists: SIGINT/SIGTERM then end the run after its frame.
  const TerminationSignals signals;
  auto overrides = args.overrides;
  if (!args.tracker.empty()) {
    overrides.push_back("Run.tracker=" + args.tracker);
  }
  if (args.dense_map) {
    overrides.emplace_back("Dense.enabled=1");
  }
  const SensorKind sensor =
      args.mode == "auto" ? sensor_of_folder(args.dataset) : *sensor_from_string(args.mode);
  require_folder_gives(args.dataset, sensor);  // first: what settings are needed depends on it
  DatasetSettings loaded = load_dataset_settings(args.dataset, args.settings, overrides, sensor);
  const auto& settings_file = loaded.file;
  Settings& settings = loaded.settings;
  settings.dynamics.ground_truth_folder = args.dataset;  // Dynamics.strategy=ground_truth's masks
  const auto dataset = open_run_dataset(args.dataset, sensor, settings);
  if (settings.dense.enabled && sensor != SensorKind::rgbd) {
    throw Error(args.dataset, "--dense-map (Dense.enabled) needs depth images: rgbd mode only");
  }
  prepare_output_folder(args.out);

  auto tracker = make_tracker(settings, args.deterministic,
                              resolve_vocabulary_file(settings, System::shipped_vocabulary()),
                              sensor, args.map);
  RunOptions options;
  options.first_frame = args.first_frame;
  if (args.max_frames > 0) {
    options.max_frames = args.max_frames;
  }
  if (args.playback_rate > 0.0) {
    options.playback_rate = args.playback_rate;
  }
  options.prefetch_frames = static_cast<std::size_t>(settings.run.prefetch_frames);
  options.bad_frames = args.bad_frames;
  options.stop = signals.stop_token();
  // A sequence with ground-truth dynamic masks (dynaug's masks.txt) gets its keypoint
  // rejection scored in stats.json.
  options.ground_truth_masks = GroundTruthMasks::find(args.dataset);
  if (!args.draw_dynamics.empty()) {
    std::filesystem::create_directories(args.draw_dynamics);
    options.rejection_pictures = args.draw_dynamics;
  }

  std::optional<LiveViewer> viewer;
  if (args.viewer) {
    viewer.emplace(settings.viewer, *args.viewer, args.dataset.filename().string(),
                   dataset->ground_truth,
                   dataset->frames->size() > 0 ? dataset->frames->timestamp(0) : 0.0);
    options.observers.push_back(&viewer->observer());
    std::cout << "viewer: " << viewer->url() << std::endl;  // flushed: scripts wait for it
  }
  FrameThumbnails thumbnails(args.out, settings.report);  // report.html's strip
  options.observers.push_back(&thumbnails);

  RunOutput output;
  {
    ProgressDisplay progress;
    output = run_sequence(
        *dataset->frames, *tracker, options,
        [&progress](std::size_t done, std::size_t total) { progress.update(done, total); });
  }

  if (dataset->rectification) {
    // The ground truth is the original left camera's; tracking ran in the rectified one.
    output.trajectory = in_left_camera(std::move(output.trajectory), *dataset->rectification);
    output.keyframes = in_left_camera(std::move(output.keyframes), *dataset->rectification);
  }
  RunDescription description;
  description.dataset = std::filesystem::absolute(args.dataset);
  description.settings_file = std::filesystem::absolute(settings_file);
  description.tracker = tracker->name();
  description.sensor = std::string(to_string(sensor));
  // A monocular trajectory has an arbitrary scale: compare it after a Sim(3) alignment.
  description.alignment = sensor == SensorKind::monocular ? Alignment::sim3 : Alignment::se3;
  description.deterministic = args.deterministic;
  description.playback_rate = options.playback_rate;
  for (const auto& [key, value] : describe(settings)) {
    description.settings[key] = value;
  }
  const auto metrics = write_run_outputs(args.out, output, description, dataset->ground_truth);
  std::cout << summary_line(output, metrics) << '\n';
  if (settings.dense.enabled && !signals.received()) {
    const DenseMapReport dense =
        build_dense_map(*dataset->frames, tracker->keyframe_records(),
                        *make_camera_rig(settings, sensor), settings.dense, args.out);
    write_dense_map_report(args.out / "dense_map.json", dense);
  }
  const int signal = signals.received();  // during the run (a later one only ends the linger)
  if (viewer) {
    viewer->finish(output);
    std::cout << describe(viewer->cost()) << '\n';
    linger(*viewer, args.viewer_linger_s, signals);
  }
  if (signal != 0) {
    std::cout << "interrupted: the files hold the " << output.statistics.frames().size()
              << " frames tracked before the signal\n";
    throw CLI::RuntimeError(128 + signal);  // the shell's code for a run ended by a signal
  }
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArguments>();
  CLI::App* run = app.add_subcommand("run",
                                     "Track an RGB-D (TUM layout) or stereo (EuRoC) sequence and "
                                     "write its trajectory, keyframes, stats and metrics");
  run->add_option("--dataset", args->dataset,
                  "TUM-layout folder (rgb.txt, depth.txt, ...) or EuRoC folder (mav0/cam0, cam1)")
      ->required()
      ->check(CLI::ExistingDirectory);
  run->add_option("--settings", args->settings,
                  "ORB-SLAM2/3 settings file (default: DATASET/orbslam_settings.yaml)");
  run->add_option("--out", args->out, "output folder (created when missing)")->required();
  run->add_flag("--deterministic", args->deterministic,
                "run mapping and loop closing in step with tracking (reproducible)");
  run->add_option("--first-frame", args->first_frame,
                  "start at this frame (0-based; the frames before it are not read)");
  run->add_option("--max-frames", args->max_frames, "only N frames (from --first-frame)")
      ->check(CLI::PositiveNumber);
  run->add_option("--load-map", args->map.load,
                  "start from this map file (written by --save-map with the same camera and "
                  "vocabulary): tracking relocalises into it");
  run->add_option("--save-map", args->map.save,
                  "write the final map (after the final bundle adjustment) to this file");
  run->add_flag("--localize", args->map.localize,
                "localization mode: track against the --load-map map without adding keyframes "
                "or landmarks to it")
      ->needs(run->get_option("--load-map"));
  auto* playback =
      run->add_option("--playback-rate", args->playback_rate,
                      "feed frames at R x their recorded timestamps, dropping those the system "
                      "is not ready for (default: as fast as the system takes them)")
          ->check(CLI::PositiveNumber);
  run->add_option("--tracker", args->tracker,
                  "slam (default) or rgbd-odometry (the dense odometry baseline)");
  run->add_option("--mode", args->mode,
                  "sensor: auto (default: stereo for a EuRoC folder, rgbd otherwise), rgbd, "
                  "stereo, or mono (colour or cam0 images only; ATE aligned in Sim(3))")
      ->check(CLI::IsMember({"auto", "rgbd", "stereo", "mono"}));
  run->add_option("--set", args->overrides,
                  "override a settings key, e.g. --set ORBextractor.nFeatures=1500");
  run->add_option("--draw-dynamics", args->draw_dynamics,
                  "write a PNG per frame to this folder: kept keypoints green, rejected red, "
                  "ground-truth moving objects outlined (when the sequence has masks.txt)");
  run->add_option("--on-bad-frame", args->bad_frames,
                  "a frame whose images cannot be used (missing, truncated, wrong size or "
                  "type): skip it, named in the log and in stats.json's \"skipped\" (default), "
                  "or fail the run at the first one")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, BadFramePolicy>{{"skip", BadFramePolicy::skip},
                                                {"fail", BadFramePolicy::fail}},
          CLI::ignore_case));
  run->add_flag("--dense-map", args->dense_map,
                "after the run, fuse the keyframes' depth without their dynamic masks into "
                "OUT/dense_map.ply (TSDF surface: points, normals, colours) and OUT/dense_map.bt "
                "(OctoMap); the same as --set Dense.enabled=1");
  playback->excludes(run->get_option("--deterministic"));
  auto* viewer = run->add_option("--viewer",
                                 "serve a live view of the run at http://127.0.0.1:PORT/ "
                                 "(default port 8765)")
                     ->expected(0, 1)
                     ->check(CLI::Range(0, 65535));
  auto* viewer_address = run->add_option("--viewer-address",
                                         "the address --viewer listens on (default 127.0.0.1: "
                                         "this machine only; 0.0.0.0 = every network)");
  run->add_option("--viewer-linger", args->viewer_linger_s,
                  "with --viewer: keep serving the finished run for this many seconds")
      ->check(CLI::NonNegativeNumber);
  run->callback([args, viewer, viewer_address] {
    if (viewer->count() > 0 || viewer_address->count() > 0) {
      args->viewer = viewer_address_from(*viewer, *viewer_address);
    }
    execute(*args);
  });
}

}  // namespace stillslam::cli
