#include "stillslam/io/rgbd_dataset.hpp"

#include <algorithm>
#include <system_error>

#include <fmt/format.h>

#include "stillslam/io/image_validation.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/io/tum_file_list.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

struct ListedImage {
  double timestamp;
  std::filesystem::path path;  // absolute
};

std::filesystem::path listed_image(const std::filesystem::path& root, const std::string& relative) {
  return (root / relative).lexically_normal();
}

// A list none of whose images exists names the wrong folder (or a dataset not unpacked); a few
// missing images are bad frames, reported when the run reaches them.
void require_some_image(const std::filesystem::path& list,
                        const std::vector<std::filesystem::path>& images, const char* what) {
  if (!images.empty() &&
      std::none_of(images.begin(), images.end(), [](const std::filesystem::path& image) {
        // The names come from the list: one the system refuses (too long) is no image either,
        // not a std::filesystem_error (found by fuzz/rgbd_dataset_fuzzer).
        std::error_code refused;
        return std::filesystem::is_regular_file(image, refused);
      })) {
    throw Error(list, fmt::format("none of the {} listed {} images exists (the first would be "
                                  "{}): is this the dataset's folder?",
                                  images.size(), what, images.front().string()));
  }
}

std::vector<RgbdFrameRecord> read_associations(const std::filesystem::path& root,
                                               const std::filesystem::path& list) {
  std::vector<RgbdFrameRecord> records;
  double previous_depth_timestamp = 0.0;
  std::size_t previous_line = 0;
  for (const auto& entry : read_tum_list(list, 3)) {
    RgbdFrameRecord record;
    record.index = records.size();
    record.timestamp = entry.timestamp;
    record.depth_timestamp = parse_tum_timestamp(list, entry.line, entry.fields[1]);
    if (previous_line != 0 && record.depth_timestamp <= previous_depth_timestamp) {
      throw Error(list,
                  fmt::format("line {}: depth timestamp {} is {} line {}'s {}; each depth "
                              "image is used once, in order",
                              entry.line, entry.fields[1],
                              record.depth_timestamp == previous_depth_timestamp ? "a duplicate of"
                                                                                 : "before",
                              previous_line, previous_depth_timestamp));
    }
    previous_depth_timestamp = record.depth_timestamp;
    previous_line = entry.line;
    record.colour_path = listed_image(root, entry.fields[0]);
    record.depth_path = listed_image(root, entry.fields[2]);
    records.push_back(std::move(record));
  }
  if (records.empty()) {
    throw Error(list, "lists no frames");
  }
  std::vector<std::filesystem::path> colour;
  std::vector<std::filesystem::path> depth;
  for (const auto& record : records) {
    colour.push_back(record.colour_path);
    depth.push_back(record.depth_path);
  }
  require_some_image(list, colour, "colour");
  require_some_image(list, depth, "depth");
  return records;
}

std::vector<ListedImage> read_image_list(const std::filesystem::path& root,
                                         const std::filesystem::path& list, const char* what) {
  std::vector<ListedImage> images;
  std::vector<std::filesystem::path> paths;
  for (const auto& entry : read_tum_list(list, 1)) {
    images.push_back({entry.timestamp, listed_image(root, entry.fields[0])});
    paths.push_back(images.back().path);
  }
  if (images.empty()) {
    throw Error(list, "lists no images");
  }
  require_some_image(list, paths, what);
  return images;
}

std::vector<RgbdFrameRecord> associate_lists(const std::filesystem::path& root,
                                             double max_difference) {
  const auto rgb_list = root / "rgb.txt";
  const auto depth_list = root / "depth.txt";
  if (!std::filesystem::exists(rgb_list)) {
    throw Error(rgb_list,
                "missing: a TUM-layout folder needs rgb.txt and depth.txt, or "
                "associations.txt");
  }
  if (!std::filesystem::exists(depth_list)) {
    throw Error(depth_list,
                "missing: no depth.txt (and no associations.txt), so the folder "
                "has no depth images; stillslam needs RGB-D sequences");
  }
  const auto colour = read_image_list(root, rgb_list, "colour");
  const auto depth = read_image_list(root, depth_list, "depth");
  std::vector<double> colour_stamps;
  std::vector<double> depth_stamps;
  for (const auto& image : colour) {
    colour_stamps.push_back(image.timestamp);
  }
  for (const auto& image : depth) {
    depth_stamps.push_back(image.timestamp);
  }
  std::vector<RgbdFrameRecord> records;
  for (const auto& match : associate_timestamps(colour_stamps, depth_stamps, 0.0, max_difference)) {
    RgbdFrameRecord record;
    record.index = records.size();
    record.timestamp = colour[match.first].timestamp;
    record.depth_timestamp = depth[match.second].timestamp;
    record.colour_path = colour[match.first].path;
    record.depth_path = depth[match.second].path;
    records.push_back(std::move(record));
  }
  if (records.empty()) {
    throw Error(root, fmt::format("no frame of rgb.txt has a depth.txt frame within {} s "
                                  "(zero associated frames)",
                                  max_difference));
  }
  return records;
}

}  // namespace

RgbdDataset RgbdDataset::open_tum(const std::filesystem::path& root, double max_difference) {
  if (!(max_difference > 0.0)) {
    throw Error(root,
                fmt::format("association max difference must be > 0 s, got {}", max_difference));
  }
  if (!std::filesystem::exists(root)) {
    throw Error(root, "dataset folder does not exist");
  }
  if (!std::filesystem::is_directory(root)) {
    throw Error(root, "is not a folder (expected a TUM-layout dataset folder)");
  }
  RgbdDataset dataset;
  dataset.root_ = std::filesystem::absolute(root).lexically_normal();
  const auto associations = dataset.root_ / "associations.txt";
  dataset.records_ = std::filesystem::exists(associations)
                         ? read_associations(dataset.root_, associations)
                         : associate_lists(dataset.root_, max_difference);
  const auto ground_truth = dataset.root_ / "groundtruth.txt";
  if (std::filesystem::exists(ground_truth)) {
    dataset.ground_truth_ = read_tum_trajectory(ground_truth);
  }
  return dataset;
}

RgbdFrame RgbdDataset::load(std::size_t index, const RgbdImageExpectations& expect) const {
  if (index >= records_.size()) {
    throw Error(root_, fmt::format("frame {} does not exist (the dataset has {} frames)", index,
                                   records_.size()));
  }
  if (!(expect.depth_map_factor > 0.0)) {
    throw Error(root_,
                fmt::format("depth map factor must be > 0, got {}", expect.depth_map_factor));
  }
  const RgbdFrameRecord& record = records_[index];
  RgbdFrame frame;
  frame.index = record.index;
  frame.timestamp = record.timestamp;
  frame.colour_path = record.colour_path;
  frame.depth_path = record.depth_path;
  ColourImages colour =
      read_colour_image(record.colour_path, expect.width, expect.height, expect.colour_order_rgb);
  frame.colour = std::move(colour.bgr);
  frame.grey = std::move(colour.grey);
  frame.depth =
      read_depth_image(record.depth_path, expect.width, expect.height, expect.depth_map_factor);
  return frame;
}

LoadedFrame RgbdDataset::load(std::size_t index, const RgbdImageExpectations& expect,
                              BadFramePolicy policy) const {
  try {
    return load(index, expect);
  } catch (const ImageError& error) {
    if (policy == BadFramePolicy::fail) {
      throw;
    }
    const RgbdFrameRecord& bad = record(index);
    return BadFrame{bad.index, bad.timestamp, error.file(), error.problem()};
  }
}

}  // namespace stillslam
