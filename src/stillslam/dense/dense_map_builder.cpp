#include "stillslam/dense/dense_map_builder.hpp"

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "stillslam/dense/keyframe_images.hpp"
#include "stillslam/dense/occupancy_map.hpp"
#include "stillslam/dense/point_cloud_ply.hpp"
#include "stillslam/dense/surface_colouring.hpp"
#include "stillslam/dense/tsdf_surface.hpp"
#include "stillslam/eval/error_statistics.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/process_memory.hpp"
#include "stillslam/util/stopwatch.hpp"

namespace stillslam {
namespace {

std::optional<DenseFrame> dense_frame(const KeyframeImages& images, const KeyframeRecord& keyframe,
                                      const DenseSettings& settings) {
  std::optional<RgbdFrame> frame = images.load(keyframe.timestamp);
  if (!frame) {
    return std::nullopt;
  }
  const cv::Mat mask = keyframe.dynamic_mask.decode(frame->depth.size());
  return DenseFrame{frame->colour, static_depth(frame->depth, mask, settings),
                    keyframe.camera_to_world};
}

double median(const std::vector<double>& values) {
  return values.empty() ? 0.0 : compute_error_statistics(values).median;
}

}  // namespace

DenseMapReport build_dense_map(const FrameSequence& frames,
                               const std::vector<KeyframeRecord>& keyframes, const CameraRig& rig,
                               const DenseSettings& settings, const std::filesystem::path& out) {
  DenseMapReport report;
  report.resident_before_mib = resident_mib();
  const bool peak_known = reset_peak_resident();
  const Stopwatch total;
  const KeyframeImages images(frames, rig);

  Stopwatch clock;
  TsdfSurface surface(settings, rig.camera);
  OccupancyMap occupancy(settings, rig.camera);
  std::vector<double> read_ms;
  std::vector<double> tsdf_ms;
  std::vector<double> octomap_ms;
  for (const KeyframeRecord& keyframe : keyframes) {
    Stopwatch step;
    const std::optional<DenseFrame> frame = dense_frame(images, keyframe, settings);
    if (!frame) {
      continue;
    }
    read_ms.push_back(step.elapsed_ms());
    step.restart();
    surface.integrate(*frame);
    tsdf_ms.push_back(step.elapsed_ms());
    step.restart();
    occupancy.insert(*frame);
    octomap_ms.push_back(step.elapsed_ms());
    ++report.keyframes;
    report.masked_keyframes += keyframe.dynamic_mask.any_set() ? 1 : 0;
  }
  if (report.keyframes == 0) {
    throw Error(frames.root(), "no keyframe's images could be read for the dense map");
  }
  report.fuse_seconds = clock.elapsed_ms() / 1000.0;
  report.read_ms_median = median(read_ms);
  report.tsdf_ms_median = median(tsdf_ms);
  report.octomap_ms_median = median(octomap_ms);

  clock.restart();
  SurfaceCloud cloud = surface.extract();
  report.write_seconds = clock.elapsed_ms() / 1000.0;

  clock.restart();
  SurfaceColouring colouring(cloud, rig.camera, settings.truncation);
  for (const KeyframeRecord& keyframe : keyframes) {
    if (const std::optional<DenseFrame> frame = dense_frame(images, keyframe, settings)) {
      colouring.add(*frame);
    }
  }
  cloud.colours = colouring.colours();
  report.coloured_points = colouring.coloured();
  report.colour_seconds = clock.elapsed_ms() / 1000.0;

  clock.restart();
  write_ply(out / "dense_map.ply", cloud);
  occupancy.write(out / "dense_map.bt");
  report.surface_points = cloud.size();
  report.occupied_leaves = occupancy.occupied_leaves();
  report.write_seconds += clock.elapsed_ms() / 1000.0;
  report.total_seconds = total.elapsed_ms() / 1000.0;
  report.peak_resident_mib = peak_known ? peak_resident_mib() : 0.0;
  spdlog::info(
      "dense map: {} keyframes ({} masked), {} surface points, {} occupied leaves, {:.1f} s",
      report.keyframes, report.masked_keyframes, report.surface_points, report.occupied_leaves,
      report.total_seconds);
  return report;
}

void write_dense_map_report(const std::filesystem::path& file, const DenseMapReport& report) {
  const nlohmann::json json{{"keyframes", report.keyframes},
                            {"masked_keyframes", report.masked_keyframes},
                            {"surface_points", report.surface_points},
                            {"coloured_points", report.coloured_points},
                            {"occupied_leaves", report.occupied_leaves},
                            {"fuse_seconds", report.fuse_seconds},
                            {"read_ms_median", report.read_ms_median},
                            {"tsdf_ms_median", report.tsdf_ms_median},
                            {"octomap_ms_median", report.octomap_ms_median},
                            {"colour_seconds", report.colour_seconds},
                            {"write_seconds", report.write_seconds},
                            {"total_seconds", report.total_seconds},
                            {"resident_before_mib", report.resident_before_mib},
                            {"peak_resident_mib", report.peak_resident_mib}};
  write_file_atomically(file, json.dump(2) + "\n");
}

}  // namespace stillslam
