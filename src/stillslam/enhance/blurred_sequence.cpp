#include "stillslam/enhance/blurred_sequence.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <vector>

#include "stillslam/enhance/exposure_blur.hpp"
#include "stillslam/geometry/pose_interpolation.hpp"
#include "stillslam/io/ground_truth_masks.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// The transforms from the frame's camera to the camera at each instant of the exposure, or
// nullopt when the ground truth does not cover the whole exposure.
std::optional<std::vector<SE3>> exposure_motion(const Trajectory& ground_truth, double timestamp,
                                                const BlurredSequenceSettings& settings) {
  const auto frame_pose = pose_at(ground_truth, timestamp);
  if (!frame_pose) {
    return std::nullopt;
  }
  std::vector<SE3> sample_from_frame;
  for (int k = 0; k < settings.samples; ++k) {
    const double offset = ((k + 0.5) / settings.samples - 0.5) * settings.exposure_s;
    const auto sample_pose = pose_at(ground_truth, timestamp + offset);
    if (!sample_pose) {
      return std::nullopt;
    }
    sample_from_frame.push_back(sample_pose->inverse() * *frame_pose);
  }
  return sample_from_frame;
}

}  // namespace

BlurredSequenceReport write_blurred_sequence(const RgbdDataset& dataset,
                                             const RgbdImageExpectations& expect,
                                             const PinholeCamera& camera,
                                             const std::filesystem::path& settings_file,
                                             const BlurredSequenceSettings& settings,
                                             const std::filesystem::path& out) {
  if (!dataset.ground_truth() || dataset.ground_truth()->empty()) {
    throw Error(dataset.root(), "has no groundtruth.txt: the blur follows the ground-truth motion");
  }
  if (!(settings.exposure_s > 0.0) || settings.samples < 2) {
    throw Error(out, "the exposure must be > 0 s and sampled at >= 2 poses");
  }
  std::filesystem::create_directories(out / "rgb");
  BlurredSequenceReport report;
  std::ostringstream associations;
  associations << "# colour blurred by stillslam blur, depth as recorded\n";
  for (std::size_t i = 0; i < dataset.size(); ++i) {
    const RgbdFrame frame = dataset.load(i, expect);
    const auto motion = exposure_motion(*dataset.ground_truth(), frame.timestamp, settings);
    const cv::Mat colour =
        motion ? render_exposure_blur(frame.colour, frame.depth, camera, *motion) : frame.colour;
    report.blurred += motion ? 1 : 0;
    const std::string name = fmt::format("rgb/{:06d}.png", i);
    // The channels as decoded (the reader does not reorder them), so the copied settings'
    // Camera.RGB reads them as it read the original's.
    write_png_atomically(out / name, colour);
    const RgbdFrameRecord& record = dataset.record(i);
    associations << fmt::format("{:.6f} {} {:.6f} {}\n", record.timestamp, name,
                                record.depth_timestamp, record.depth_path.string());
    ++report.frames;
  }
  write_file_atomically(out / "associations.txt", associations.str());
  write_tum_trajectory(out / "groundtruth.txt", *dataset.ground_truth());
  // Ground-truth masks stay where they are (as the depth does): the copy's list names them by
  // absolute path, so a blurred dynaug composite is scored as its original is.
  if (const auto masks = GroundTruthMasks::find(dataset.root())) {
    std::ostringstream list;
    list << "# ground-truth masks of " << dataset.root().string() << "\n";
    for (std::size_t i = 0; i < masks->size(); ++i) {
      list << fmt::format("{:.6f} {}\n", masks->timestamps()[i],
                          std::filesystem::absolute(masks->files()[i]).string());
    }
    write_file_atomically(out / "masks.txt", list.str());
    report.masks = masks->size();
  }
  std::ifstream settings_in(settings_file, std::ios::binary);
  write_file_atomically(out / "orbslam_settings.yaml",
                        std::string(std::istreambuf_iterator<char>(settings_in), {}));
  const nlohmann::json made = {
      {"source", dataset.root().string()}, {"exposure_ms", settings.exposure_s * 1e3},
      {"samples", settings.samples},       {"frames", report.frames},
      {"blurred", report.blurred},         {"masks", report.masks}};
  write_file_atomically(out / "blur.json", made.dump(2) + "\n");
  return report;
}

}  // namespace stillslam
