#include "stillslam/semantics/coco_classes.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <utility>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr std::array<std::string_view, 80> kCocoNames = {
    "person",        "bicycle",       "car",           "motorbike",
    "aeroplane",     "bus",           "train",         "truck",
    "boat",          "traffic light", "fire hydrant",  "stop sign",
    "parking meter", "bench",         "bird",          "cat",
    "dog",           "horse",         "sheep",         "cow",
    "elephant",      "bear",          "zebra",         "giraffe",
    "backpack",      "umbrella",      "handbag",       "tie",
    "suitcase",      "frisbee",       "skis",          "snowboard",
    "sports ball",   "kite",          "baseball bat",  "baseball glove",
    "skateboard",    "surfboard",     "tennis racket", "bottle",
    "wine glass",    "cup",           "fork",          "knife",
    "spoon",         "bowl",          "banana",        "apple",
    "sandwich",      "orange",        "broccoli",      "carrot",
    "hot dog",       "pizza",         "donut",         "cake",
    "chair",         "sofa",          "pottedplant",   "bed",
    "diningtable",   "toilet",        "tvmonitor",     "laptop",
    "mouse",         "remote",        "keyboard",      "cell phone",
    "microwave",     "oven",          "toaster",       "sink",
    "refrigerator",  "book",          "clock",         "vase",
    "scissors",      "teddy bear",    "hair drier",    "toothbrush"};

// Other spellings of the same classes (Ultralytics' YAML, the COCO paper, the papers' tables).
constexpr std::array<std::pair<std::string_view, std::string_view>, 14> kAliases = {{
    {"motorcycle", "motorbike"},
    {"airplane", "aeroplane"},
    {"couch", "sofa"},
    {"potted plant", "pottedplant"},
    {"dining table", "diningtable"},
    {"tv", "tvmonitor"},
    {"tv monitor", "tvmonitor"},
    {"monitor", "tvmonitor"},
    {"hair dryer", "hair drier"},
    {"cellphone", "cell phone"},
    {"mobile phone", "cell phone"},
    {"people", "person"},
    {"human", "person"},
    {"body", "person"},  // Yolo-Fastest body model
}};

std::string lowercase_trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) {
    return {};
  }
  const auto last = text.find_last_not_of(" \t\r\n");
  std::string result(text.substr(first, last - first + 1));
  std::transform(result.begin(), result.end(), result.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  // Users write "sports_ball" in settings keys where spaces are awkward.
  std::replace(result.begin(), result.end(), '_', ' ');
  return result;
}

}  // namespace

std::span<const std::string_view> coco_class_names() {
  return kCocoNames;
}

std::optional<std::string> canonical_coco_name(std::string_view name) {
  const std::string key = lowercase_trimmed(name);
  if (std::find(kCocoNames.begin(), kCocoNames.end(), key) != kCocoNames.end()) {
    return key;
  }
  for (const auto& [alias, canonical] : kAliases) {
    if (alias == key) {
      return std::string(canonical);
    }
  }
  return std::nullopt;
}

std::optional<int> coco_class_id(std::string_view name) {
  const auto canonical = canonical_coco_name(name);
  if (!canonical) {
    return std::nullopt;
  }
  const auto found = std::find(kCocoNames.begin(), kCocoNames.end(), *canonical);
  return static_cast<int>(found - kCocoNames.begin());
}

std::vector<std::string> load_class_names(const std::filesystem::path& file) {
  std::ifstream stream(file);
  if (!stream) {
    throw Error(file, "cannot open the class names file");
  }
  std::vector<std::string> names;
  std::string line;
  while (std::getline(stream, line)) {
    const auto last = line.find_last_not_of(" \t\r");
    if (last == std::string::npos) {
      continue;
    }
    names.push_back(line.substr(0, last + 1));
  }
  if (names.empty()) {
    throw Error(file, "the class names file lists no class");
  }
  return names;
}

}  // namespace stillslam
