#include "stillslam/dense/dense_map_builder.hpp"

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "stillslam/dense/free_space_check.hpp"
#include "stillslam/dense/fusion_masks.hpp"
#include "stillslam/dense/keyframe_images.hpp"
#include "stillslam/dense/mask_spread.hpp"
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

// The keyframe as it is fused: its images with the depth under `removed` (its dynamic mask and
// its transient readings, grown by Dense.maskDilation) left out.
DenseFrame dense_frame(const RgbdFrame& frame, const KeyframeRecord& keyframe,
                       const RunLengthMask& removed, const DenseSettings& settings) {
  return DenseFrame{frame.colour,
                    static_depth(frame.depth, removed.decode(frame.depth.size()), settings),
                    keyframe.camera_to_world};
}

// Every readable keyframe's depth as a witness of the free-space check; per keyframe its view
// number, or nullopt when its images could not be read.
std::vector<std::optional<std::size_t>> add_witnesses(const KeyframeImages& images,
                                                      const std::vector<KeyframeRecord>& keyframes,
                                                      FreeSpaceCheck& check) {
  std::vector<std::optional<std::size_t>> views;
  for (const KeyframeRecord& keyframe : keyframes) {
    const std::optional<RgbdFrame> frame = images.load(keyframe.timestamp);
    views.push_back(frame ? std::optional(check.views()) : std::nullopt);
    if (frame) {
      check.add_view(frame->depth, keyframe.camera_to_world);
    }
  }
  return views;
}

// What of the keyframe stays out of the map: its dynamic mask and, when the check runs, the
// readings (left after that mask) other keyframes see through, both spread over the rest of the
// person they cover (Dense.spread*): where the detector missed a person, the check finds part
// of them (11-94 %, mostly 60-90 %, on the dynaug composites) but not all, and the rest
// continues them in depth.
RunLengthMask removed_pixels(const RgbdFrame& frame, const KeyframeRecord& keyframe,
                             const FreeSpaceCheck* check, std::optional<std::size_t> view,
                             const DenseSettings& settings, DenseMapReport& report) {
  cv::Mat removed = keyframe.dynamic_mask.decode(frame.depth.size());
  if (check != nullptr && view) {
    const cv::Mat transient =
        check->transient_mask(*view, static_depth(frame.depth, removed, settings));
    const int transient_pixels = cv::countNonZero(transient);
    report.transient_pixels += static_cast<std::size_t>(transient_pixels);
    report.transient_keyframes += transient_pixels > 0 ? 1 : 0;
    cv::bitwise_or(removed, transient, removed);
  }
  return RunLengthMask::encode(spread_mask(removed, frame.depth, settings.mask_spread));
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
  std::optional<FreeSpaceCheck> check;
  std::vector<std::optional<std::size_t>> views(keyframes.size());
  if (settings.free_space.enabled) {
    check.emplace(settings.free_space, rig.camera);
    views = add_witnesses(images, keyframes, *check);
  }
  report.witness_seconds = clock.elapsed_ms() / 1000.0;

  clock.restart();
  TsdfSurface surface(settings, rig.camera);
  OccupancyMap occupancy(settings, rig.camera);
  std::vector<RunLengthMask> removed(keyframes.size());  // kept for the colour pass
  std::vector<double> read_ms;
  std::vector<double> check_ms;
  std::vector<double> tsdf_ms;
  std::vector<double> octomap_ms;
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    const KeyframeRecord& keyframe = keyframes[i];
    Stopwatch step;
    const std::optional<RgbdFrame> images_of_keyframe = images.load(keyframe.timestamp);
    if (!images_of_keyframe) {
      continue;
    }
    read_ms.push_back(step.elapsed_ms());
    step.restart();
    removed[i] = removed_pixels(*images_of_keyframe, keyframe, check ? &*check : nullptr, views[i],
                                settings, report);
    const DenseFrame frame = dense_frame(*images_of_keyframe, keyframe, removed[i], settings);
    check_ms.push_back(step.elapsed_ms());
    if (settings.write_masks) {
      std::filesystem::create_directories(out / "dense_masks");
      write_png_atomically(fusion_mask_file(out, keyframe.timestamp),
                           fusion_mask(keyframe.dynamic_mask.decode(frame.depth.size()),
                                       images_of_keyframe->depth, frame.depth, settings.max_depth));
    }
    step.restart();
    surface.integrate(frame);
    tsdf_ms.push_back(step.elapsed_ms());
    step.restart();
    occupancy.insert(frame);
    octomap_ms.push_back(step.elapsed_ms());
    ++report.keyframes;
    report.masked_keyframes += keyframe.dynamic_mask.any_set() ? 1 : 0;
  }
  if (report.keyframes == 0) {
    throw Error(frames.root(), "no keyframe's images could be read for the dense map");
  }
  report.fuse_seconds = clock.elapsed_ms() / 1000.0;
  report.read_ms_median = median(read_ms);
  report.mask_ms_median = median(check_ms);
  report.tsdf_ms_median = median(tsdf_ms);
  report.octomap_ms_median = median(octomap_ms);

  clock.restart();
  SurfaceCloud cloud = surface.extract();
  report.write_seconds = clock.elapsed_ms() / 1000.0;

  clock.restart();
  SurfaceColouring colouring(cloud, rig.camera, settings.truncation);
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    if (const std::optional<RgbdFrame> frame = images.load(keyframes[i].timestamp)) {
      colouring.add(dense_frame(*frame, keyframes[i], removed[i], settings));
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
      "dense map: {} keyframes ({} masked, {} with transient readings), {} surface points, {} "
      "occupied leaves, {:.1f} s",
      report.keyframes, report.masked_keyframes, report.transient_keyframes, report.surface_points,
      report.occupied_leaves, report.total_seconds);
  return report;
}

void write_dense_map_report(const std::filesystem::path& file, const DenseMapReport& report) {
  const nlohmann::json json{{"keyframes", report.keyframes},
                            {"masked_keyframes", report.masked_keyframes},
                            {"surface_points", report.surface_points},
                            {"coloured_points", report.coloured_points},
                            {"occupied_leaves", report.occupied_leaves},
                            {"fuse_seconds", report.fuse_seconds},
                            {"transient_keyframes", report.transient_keyframes},
                            {"transient_pixels", report.transient_pixels},
                            {"witness_seconds", report.witness_seconds},
                            {"read_ms_median", report.read_ms_median},
                            {"mask_ms_median", report.mask_ms_median},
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
