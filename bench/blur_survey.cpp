// The blur measure over real sequences: what Enhance.blurThreshold is set from. For each
// TUM-layout folder, every colour image's blur effect (enhance/blur_measure) is summarised by
// quantiles, with the share of frames at or above the threshold (those the stage would look at
// further); --per-frame lists each frame.
//
//   blur_survey --dataset ../shared/data/bonn_crowd_f000-399
//               --dataset ../shared/data/tum/rgbd_dataset_freiburg1_desk_9frames
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "stillslam/enhance/blur_measure.hpp"
#include "stillslam/enhance/enhance_settings.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/util/error.hpp"

namespace {

using namespace stillslam;

double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1) + 0.5);
  return values[index];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"blur_survey: the blur measure per frame of TUM-layout sequences"};
  std::vector<std::filesystem::path> datasets;
  double threshold = DeblurSettings{}.blur_threshold;
  bool per_frame = false;
  app.add_option("--dataset", datasets, "TUM-layout folders")->required();
  app.add_option("--threshold", threshold, "Enhance.blurThreshold to count frames against");
  app.add_flag("--per-frame", per_frame, "print every frame's measure");
  CLI11_PARSE(app, argc, argv);
  try {
    std::cout << fmt::format(
        "| sequence | frames | min | p5 | median | p95 | max | >= {:.2f} |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|\n",
        threshold);
    for (const auto& folder : datasets) {
      const RgbdDataset dataset = RgbdDataset::open_tum(folder);
      std::vector<double> values;
      for (const auto& record : dataset.records()) {
        const cv::Mat image = cv::imread(record.colour_path.string(), cv::IMREAD_COLOR);
        if (image.empty()) {
          throw Error(record.colour_path, "cannot be decoded");
        }
        const BlurMeasure blur = measure_blur(image);
        values.push_back(blur.value());
        if (per_frame) {
          std::cerr << fmt::format("{} {:.4f} (horizontal {:.4f}, vertical {:.4f})\n",
                                   record.colour_path.filename().string(), blur.value(),
                                   blur.horizontal, blur.vertical);
        }
      }
      if (values.empty()) {
        continue;
      }
      const auto above = std::count_if(values.begin(), values.end(),
                                       [threshold](double v) { return v >= threshold; });
      std::cout << fmt::format(
          "| {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.1f} % |\n",
          folder.filename().string(), values.size(), quantile(values, 0.0), quantile(values, 0.05),
          quantile(values, 0.5), quantile(values, 0.95), quantile(values, 1.0),
          100.0 * static_cast<double>(above) / static_cast<double>(values.size()));
    }
  } catch (const Error& error) {
    std::cerr << "blur_survey: error: " << error.what() << "\n";
    return 2;
  }
  return 0;
}
