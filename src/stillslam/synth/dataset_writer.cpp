#include "stillslam/synth/dataset_writer.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/synth/euroc_layout.hpp"
#include "stillslam/synth/synthetic_sequence.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam::synth {
namespace {

namespace fs = std::filesystem;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

fs::path sibling_with_suffix(const fs::path& directory, const std::string& suffix) {
  std::random_device device;
  return directory.parent_path() / ("." + directory.filename().string() + suffix +
                                    std::to_string(device()) + std::to_string(device()));
}

// Refuses to replace anything that is not an earlier synth output or an empty folder.
void check_replaceable(const fs::path& directory) {
  if (!fs::exists(directory)) {
    return;
  }
  if (!fs::is_directory(directory)) {
    throw Error(directory, "exists and is not a directory; refusing to replace it");
  }
  if (!fs::is_empty(directory) && !fs::exists(directory / "synth.json")) {
    throw Error(directory,
                "exists, is not empty and is not a 'stillslam synth' output (no synth.json); "
                "refusing to replace it");
  }
}

void write_binary(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    throw Error(path, "cannot write image (disk full or I/O error)");
  }
}

void write_png(const fs::path& path, const cv::Mat& image) {
  std::vector<std::uint8_t> bytes;
  // zlib level 1 with the RLE strategy: twice as fast as the default strategy with filters,
  // for files about 10 % (colour) to 2.5x (depth) larger.
  if (!cv::imencode(".png", image, bytes,
                    {cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_RLE})) {
    throw Error(path, "PNG encoding failed");
  }
  write_binary(path, bytes);
}

std::string list_file(const std::string& what, const std::vector<std::string>& stamps,
                      const std::string& folder, const SynthSettings& settings) {
  std::string text =
      fmt::format("# {}\n# file: 'stillslam synth' scenario {} seed {}\n# timestamp filename\n",
                  what, to_string(settings.scenario), settings.seed);
  for (const std::string& stamp : stamps) {
    text += fmt::format("{} {}/{}.png\n", stamp, folder, stamp);
  }
  return text;
}

std::string ground_truth_file(const SyntheticSequence& sequence,
                              const std::vector<std::string>& stamps) {
  std::string text = fmt::format(
      "# ground truth trajectory (camera-to-world, T_world_camera)\n"
      "# file: 'stillslam synth' scenario {} seed {}\n"
      "# timestamp tx ty tz qx qy qz qw\n",
      to_string(sequence.settings().scenario), sequence.settings().seed);
  for (std::size_t frame = 0; frame < sequence.size(); ++frame) {
    const SE3 pose = sequence.pose(frame);
    Eigen::Quaterniond q = pose.rotation();
    if (q.w() < 0.0) {
      q.coeffs() = -q.coeffs();  // one sign convention for the whole file
    }
    const Eigen::Vector3d& t = pose.translation();
    text += fmt::format("{} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f} {:.9f}\n", stamps[frame],
                        t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  }
  return text;
}

std::string description_json(const SyntheticSequence& sequence) {
  const SynthSettings& s = sequence.settings();
  nlohmann::json solids = nlohmann::json::array();
  for (const Solid& solid : sequence.scene().solids()) {
    solids.push_back({{"name", solid.name}, {"dynamic", solid.dynamic}});
  }
  const nlohmann::json description = {
      {"generator", "stillslam synth"},
      {"scenario", std::string(to_string(s.scenario))},
      {"layout", std::string(to_string(s.layout))},
      {"seed", s.seed},
      {"frames", s.frames},
      {"fps", s.fps},
      {"width", s.width},
      {"height", s.height},
      {"fx", s.fx},
      {"fy", s.fy},
      {"cx", s.cx},
      {"cy", s.cy},
      {"depth_factor", s.depth_factor},
      {"max_depth", s.max_depth},
      {"start_timestamp", s.start_timestamp},
      {"static_boxes", s.static_boxes},
      {"moving_objects", s.has_movers() ? s.moving_objects : 0},
      {"loop_revisit", s.scenario == SynthScenario::loop ? s.loop_revisit : 0.0},
      {"texel_size", s.texel_size},
      {"edge_supersampling", s.edge_supersampling},
      {"texture_filtering", s.texture_filtering},
      {"depth_noise",
       {{"enabled", s.depth_noise.enabled},
        {"sigma_base", s.depth_noise.sigma_base},
        {"sigma_quadratic", s.depth_noise.sigma_quadratic},
        {"disparity_bf", s.depth_noise.disparity_bf},
        {"disparity_step", s.depth_noise.disparity_step},
        {"min_depth", s.depth_noise.min_depth},
        {"grazing_cosine", s.depth_noise.grazing_cosine}}},
      {"exposure_ms", s.exposure.exposure_s * 1e3},
      {"exposure_samples", s.exposure.exposure_s > 0.0 ? s.exposure.samples : 0},
      {"ground_truth_convention", "T_world_camera (camera-to-world), world z up, floor z = 0"},
      {"colour_files", "PNG in RGB order; cv::imread returns BGR"},
      {"solids", solids}};
  return description.dump(2) + "\n";
}

// Moves `staging` to `directory`, replacing an earlier output there.
void move_into_place(const fs::path& staging, const fs::path& directory) {
  std::error_code error;
  if (fs::exists(directory)) {
    const fs::path old = sibling_with_suffix(directory, ".old-");
    fs::rename(directory, old, error);
    if (error) {
      throw Error(directory, "cannot move the earlier output aside: " + error.message());
    }
    fs::rename(staging, directory, error);
    if (error) {
      std::error_code ignored;
      fs::rename(old, directory, ignored);
      throw Error(directory, "cannot move the new output into place: " + error.message());
    }
    fs::remove_all(old, error);  // leftovers of the old output are harmless
    return;
  }
  fs::rename(staging, directory, error);
  if (error) {
    throw Error(directory, "cannot move the new output into place: " + error.message());
  }
}

// Removes the staging folder unless the write completed.
class StagingFolder {
 public:
  StagingFolder(fs::path path, const std::vector<std::string>& subfolders)
      : path_(std::move(path)) {
    std::error_code error;
    for (const std::string& sub : subfolders) {
      fs::create_directories(path_ / sub, error);
      if (error) {
        throw Error(path_ / sub, "cannot create folder: " + error.message());
      }
    }
  }
  ~StagingFolder() {
    if (!committed_) {
      std::error_code ignored;
      fs::remove_all(path_, ignored);
    }
  }
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;

  [[nodiscard]] const fs::path& path() const { return path_; }
  void commit_to(const fs::path& directory) {
    move_into_place(path_, directory);
    committed_ = true;
  }

 private:
  fs::path path_;
  bool committed_ = false;
};

void write_tum_lists(const SyntheticSequence& sequence, const std::vector<std::string>& stamps,
                     const fs::path& root) {
  const SynthSettings& settings = sequence.settings();
  write_file_atomically(root / "rgb.txt", list_file("color images", stamps, "rgb", settings));
  write_file_atomically(root / "depth.txt", list_file("depth maps", stamps, "depth", settings));
  std::string associations;
  for (const std::string& stamp : stamps) {
    associations += fmt::format("{0} rgb/{0}.png {0} depth/{0}.png\n", stamp);
  }
  write_file_atomically(root / "associations.txt", associations);
  write_file_atomically(root / "groundtruth.txt", ground_truth_file(sequence, stamps));
  write_file_atomically(root / "orbslam_settings.yaml", orbslam_settings_yaml(settings));
}

void write_euroc_lists(const SyntheticSequence& sequence,
                       const std::vector<std::int64_t>& nanoseconds, const fs::path& root) {
  const SynthSettings& settings = sequence.settings();
  const fs::path mav0 = root / "mav0";
  for (const char* camera : {"cam0", "cam1"}) {
    write_file_atomically(mav0 / camera / "data.csv", euroc_image_list(nanoseconds));
  }
  write_file_atomically(mav0 / "cam0" / "sensor.yaml",
                        euroc_sensor_yaml(settings, SE3::identity(), "left camera (the body)"));
  write_file_atomically(mav0 / "cam1" / "sensor.yaml",
                        euroc_sensor_yaml(settings, sequence.left_from_right(),
                                          "right camera of the rectified pair"));
  write_file_atomically(mav0 / "state_groundtruth_estimate0" / "data.csv",
                        euroc_ground_truth(sequence, nanoseconds));
  write_file_atomically(root / "orbslam_settings.yaml", stereo_orbslam_settings_yaml(settings));
}

}  // namespace

std::string format_timestamp(double timestamp) {
  return fmt::format("{:.6f}", timestamp);
}

std::string orbslam_settings_yaml(const SynthSettings& s) {
  return fmt::format(
      "%YAML:1.0\n"
      "# Written by 'stillslam synth' (scenario {}, seed {}): ideal pinhole, no distortion.\n"
      "Camera.fx: {:.6f}\n"
      "Camera.fy: {:.6f}\n"
      "Camera.cx: {:.6f}\n"
      "Camera.cy: {:.6f}\n"
      "Camera.k1: 0.0\n"
      "Camera.k2: 0.0\n"
      "Camera.p1: 0.0\n"
      "Camera.p2: 0.0\n"
      "Camera.k3: 0.0\n"
      "Camera.width: {}\n"
      "Camera.height: {}\n"
      "Camera.fps: {:.6f}\n"
      "Camera.bf: 40.0\n"
      "# PNGs hold true RGB; imread returns BGR. 1 as in ORB-SLAM2's TUM files.\n"
      "Camera.RGB: 1\n"
      "ThDepth: 40.0\n"
      "DepthMapFactor: {:.1f}\n"
      "ORBextractor.nFeatures: 1000\n"
      "ORBextractor.scaleFactor: 1.2\n"
      "ORBextractor.nLevels: 8\n"
      "ORBextractor.iniThFAST: 20\n"
      "ORBextractor.minThFAST: 7\n",
      to_string(s.scenario), s.seed, s.fx, s.fy, s.cx, s.cy, s.width, s.height, s.fps,
      s.depth_factor);
}

SynthWriteSummary write_synthetic_dataset(const SynthSettings& settings, const fs::path& directory,
                                          const SynthProgress& progress) {
  const auto start = Clock::now();
  settings.validate();
  if (directory.empty()) {
    throw Error("synth: the output directory is empty");
  }
  const fs::path target = fs::absolute(directory).lexically_normal();
  const fs::path target_clean = target.filename().empty() ? target.parent_path() : target;
  check_replaceable(target_clean);
  std::error_code error;
  fs::create_directories(target_clean.parent_path(), error);
  if (error) {
    throw Error(target_clean.parent_path(), "cannot create folder: " + error.message());
  }

  SynthWriteSummary summary;
  summary.directory = target_clean;
  const SyntheticSequence sequence(settings);
  summary.scene_seconds = seconds_since(start);

  const bool euroc = settings.layout == SynthLayout::euroc;
  StagingFolder staging(sibling_with_suffix(target_clean, ".partial-"),
                        euroc
                            ? std::vector<std::string>{"mav0/cam0/data", "mav0/cam1/data",
                                                       "mav0/state_groundtruth_estimate0", "masks"}
                            : std::vector<std::string>{"rgb", "depth", "masks"});
  std::vector<std::string> stamps(sequence.size());
  std::vector<std::int64_t> nanoseconds(sequence.size());
  for (std::size_t frame = 0; frame < sequence.size(); ++frame) {
    stamps[frame] = format_timestamp(sequence.timestamp(frame));
    nanoseconds[frame] = euroc_nanoseconds(sequence.timestamp(frame));
  }

  const auto frames_start = Clock::now();
  std::atomic<std::size_t> with_movers{0};
  std::size_t done = 0;
  std::mutex progress_mutex;
  tbb::parallel_for(std::size_t{0}, sequence.size(), [&](std::size_t frame) {
    const SynthFrame images = sequence.render(frame);
    const std::string name = stamps[frame] + ".png";
    if (euroc) {
      const std::string grey_name = std::to_string(nanoseconds[frame]) + ".png";
      cv::Mat grey;
      cv::cvtColor(images.colour, grey, cv::COLOR_BGR2GRAY);
      write_png(staging.path() / "mav0/cam0/data" / grey_name, grey);
      cv::cvtColor(sequence.render_right(frame).colour, grey, cv::COLOR_BGR2GRAY);
      write_png(staging.path() / "mav0/cam1/data" / grey_name, grey);
    } else {
      write_png(staging.path() / "rgb" / name, images.colour);
      write_png(staging.path() / "depth" / name, images.depth);
    }
    write_png(staging.path() / "masks" / name, images.mask);
    if (cv::countNonZero(images.mask) > 0) {
      with_movers.fetch_add(1, std::memory_order_relaxed);
    }
    if (progress) {
      const std::lock_guard lock(progress_mutex);
      progress(++done, sequence.size());
    }
  });
  summary.frames_seconds = seconds_since(frames_start);

  const fs::path& root = staging.path();
  if (euroc) {
    write_euroc_lists(sequence, nanoseconds, root);
  } else {
    write_tum_lists(sequence, stamps, root);
  }
  write_file_atomically(root / "masks.txt", list_file("moving-object masks (255 = moving object)",
                                                      stamps, "masks", settings));
  // Written last: its presence marks a complete synth output.
  write_file_atomically(root / "synth.json", description_json(sequence));
  staging.commit_to(target_clean);

  summary.frames = sequence.size();
  summary.frames_with_moving_pixels = with_movers.load();
  summary.total_seconds = seconds_since(start);
  return summary;
}

}  // namespace stillslam::synth
