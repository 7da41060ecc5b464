#include "stillslam/semantics/instance_masks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "stillslam/semantics/coco_classes.hpp"
#include "stillslam/semantics/portrait_segmenter.hpp"

namespace stillslam {
namespace {

// Depth readings by bins of `bin` metres from the nearest reading, each bin's count smoothed over
// its neighbours so a layer split across a bin edge still counts as one.
class DepthHistogram {
 public:
  DepthHistogram(std::vector<float> values, double bin) : values_(std::move(values)), bin_(bin) {
    const auto [min_it, max_it] = std::minmax_element(values_.begin(), values_.end());
    nearest_ = *min_it;
    const auto bins = static_cast<std::size_t>((*max_it - nearest_) / bin_) + 1;
    std::vector<int> histogram(bins, 0);
    for (float z : values_) {
      ++histogram[static_cast<std::size_t>((z - nearest_) / bin_)];
    }
    smoothed_.assign(bins, 0);
    for (std::size_t b = 0; b < bins; ++b) {
      smoothed_[b] =
          histogram[b] + (b > 0 ? histogram[b - 1] : 0) + (b + 1 < bins ? histogram[b + 1] : 0);
    }
  }

  // The bins that are local peaks holding at least `share` of the highest, nearest first (never
  // empty: the highest is one).
  [[nodiscard]] std::vector<std::size_t> strong_peaks(double share) const {
    const int highest = *std::max_element(smoothed_.begin(), smoothed_.end());
    std::vector<std::size_t> peaks;
    for (std::size_t b = 0; b < smoothed_.size(); ++b) {
      const bool is_local_peak = (b == 0 || smoothed_[b] >= smoothed_[b - 1]) &&
                                 (b + 1 == smoothed_.size() || smoothed_[b] >= smoothed_[b + 1]);
      if (is_local_peak && smoothed_[b] >= share * highest) {
        peaks.push_back(b);
      }
    }
    return peaks;
  }

  // The layer at `peak`: the median of the readings in its bin and its neighbours.
  [[nodiscard]] float layer_at(std::size_t peak) const {
    const float low = nearest_ + static_cast<float>((static_cast<double>(peak) - 1.0) * bin_);
    const float high = nearest_ + static_cast<float>((static_cast<double>(peak) + 2.0) * bin_);
    std::vector<float> layer;
    for (float z : values_) {
      if (z >= low && z < high) {
        layer.push_back(z);
      }
    }
    auto middle = layer.begin() + static_cast<std::ptrdiff_t>(layer.size() / 2);
    std::nth_element(layer.begin(), middle, layer.end());
    return *middle;
  }

  [[nodiscard]] const std::vector<float>& values() const { return values_; }

 private:
  std::vector<float> values_;
  double bin_;
  float nearest_ = 0.0F;
  std::vector<int> smoothed_;
};

// The object's depth: the nearest strong peak of the core's depth histogram, refined to the
// median of the core depths in that peak's bin and its neighbours.
std::optional<float> dominant_near_depth(const cv::Mat& depth, const cv::Rect& core,
                                         const DepthMaskSettings& settings,
                                         const cv::Mat& claimed) {
  std::vector<float> values;
  values.reserve(static_cast<std::size_t>(core.area()));
  for (int v = core.y; v < core.y + core.height; ++v) {
    const float* row = depth.ptr<float>(v);
    const unsigned char* taken = claimed.empty() ? nullptr : claimed.ptr<unsigned char>(v);
    for (int u = core.x; u < core.x + core.width; ++u) {
      if (row[u] > 0.0F && std::isfinite(row[u]) && (taken == nullptr || taken[u] == 0)) {
        values.push_back(row[u]);
      }
    }
  }
  if (static_cast<int>(values.size()) < settings.min_core_pixels) {
    return std::nullopt;
  }
  const DepthHistogram histogram(std::move(values), settings.bin_m);
  return histogram.layer_at(histogram.strong_peaks(settings.peak_share).front());
}

// The object's depth as a ramp along the image rows, z(v) = a + b v, fitted by least squares
// to the core pixels of its layer: an upright object seen from above or below is nearer at one
// end (a standing person's feet are nearer a downward-looking camera than the head).
struct DepthRamp {
  double a = 0.0;
  double b = 0.0;
  [[nodiscard]] double at(int v) const { return a + b * v; }
};

DepthRamp fit_depth_ramp(const cv::Mat& depth_roi, const cv::Rect& core, float layer, float low,
                         float high) {
  double n = 0.0, sv = 0.0, sz = 0.0, svv = 0.0, svz = 0.0;
  for (int v = core.y; v < core.y + core.height; ++v) {
    const float* row = depth_roi.ptr<float>(v);
    for (int u = core.x; u < core.x + core.width; ++u) {
      if (row[u] >= low && row[u] <= high) {
        n += 1.0;
        sv += v;
        sz += row[u];
        svv += static_cast<double>(v) * v;
        svz += v * static_cast<double>(row[u]);
      }
    }
  }
  const double denominator = n * svv - sv * sv;
  if (n < 10.0 || std::abs(denominator) < 1e-9) {
    return {layer, 0.0};
  }
  const double b = (n * svz - sv * sz) / denominator;
  return {(sz - b * sv) / n, b};
}

// The floats z with low <= z <= high (doubles), as a float interval: a depth row is then
// compared in float, several pixels per instruction, and every pixel gets the answer the
// double comparison gives.
struct FloatBand {
  float low;
  float high;
};

FloatBand floats_within(double low, double high) {
  auto band_low = static_cast<float>(low);
  if (static_cast<double>(band_low) < low) {
    band_low = std::nextafter(band_low, std::numeric_limits<float>::infinity());
  }
  auto band_high = static_cast<float>(high);
  if (static_cast<double>(band_high) > high) {
    band_high = std::nextafter(band_high, -std::numeric_limits<float>::infinity());
  }
  return {band_low, band_high};
}

// In the floor rows, what a vertical opening removes and spreads over much of the box's width
// is a strip of floor or a chair's base, not a foot stepping forward.
void remove_floor_strips(cv::Mat& mask, int first, const DepthMaskSettings& settings) {
  if (settings.floor_min_vertical_run <= 0.0 || first >= mask.rows) {
    return;
  }
  // Opened over the whole box, so a leg's column keeps the support of the rows above.
  const int run =
      std::max(3, static_cast<int>(std::lround(settings.floor_min_vertical_run * mask.rows))) | 1;
  cv::Mat opened;
  cv::morphologyEx(mask, opened, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_RECT, cv::Size(1, run)));
  const cv::Range zone(std::max(first, 0), mask.rows);
  const cv::Mat residue = mask.rowRange(zone) & ~opened.rowRange(zone);
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  const int count = cv::connectedComponentsWithStats(residue, labels, stats, centroids, 8);
  const double min_width = settings.floor_strip_min_width * mask.cols;
  cv::Mat zone_mask = mask.rowRange(zone);
  for (int label = 1; label < count; ++label) {
    if (stats.at<int>(label, cv::CC_STAT_WIDTH) > min_width) {
      zone_mask.setTo(0, labels == label);
    }
  }
}

// In the lowest part of the box the object stands on the floor, at the same depth as its feet.
// The floor's depth changes much faster down the rows than an upright object's (the ramp):
// pixels whose vertical depth slope departs from the ramp's by more than the noise are floor.
void remove_floor_near_feet(cv::Mat& mask, const cv::Mat& depth_roi, const DepthRamp& ramp,
                            const DepthMaskSettings& settings) {
  const int step = settings.floor_slope_rows;
  if (step <= 0 || settings.floor_rows_fraction <= 0.0) {
    return;
  }
  const int first = static_cast<int>(mask.rows * (1.0 - settings.floor_rows_fraction));
  for (int v = std::max(first, step); v + step < mask.rows; ++v) {
    const float* above = depth_roi.ptr<float>(v - step);
    const float* below = depth_roi.ptr<float>(v + step);
    auto* out = mask.ptr<unsigned char>(v);
    for (int u = 0; u < mask.cols; ++u) {
      if (out[u] == 0 || !(above[u] > 0.0F) || !(below[u] > 0.0F)) {
        continue;
      }
      const double slope_departure = (below[u] - above[u]) - 2.0 * step * ramp.b;
      const double z = depth_roi.at<float>(v, u);
      if (std::abs(slope_departure) > settings.floor_slope_relative * z) {
        out[u] = 0;
      }
    }
  }
  remove_floor_strips(mask, first, settings);
}

struct ImageBorders {
  bool before = false;  // the box starts at the image's left (top) edge
  bool after = false;   // the box ends at the image's right (bottom) edge
};

// Short runs of pixels without depth that bridge two parts of the object along a row (column),
// or continue it to the image border: Kinect depth is missing at silhouettes and in the
// registration margin at the image border, where the colour still shows the object.
void fill_unknown_runs(cv::Mat& mask, const cv::Mat& depth_roi, bool along_rows,
                       ImageBorders borders) {
  // Longer runs are background out of the sensor's range, not a dropout.
  constexpr int kMaxRun = 48;
  const int lines = along_rows ? mask.rows : mask.cols;
  const int length = along_rows ? mask.cols : mask.rows;
  // A line is walked through raw pointers with a stride (one element along a row, one row step
  // down a column): this runs on every box of every frame, and cv::Mat::at per pixel was most
  // of its time.
  const std::size_t mask_stride = along_rows ? 1 : mask.step1();
  const std::size_t depth_stride = along_rows ? 1 : depth_roi.step1();
  for (int line = 0; line < lines; ++line) {
    unsigned char* const at = along_rows ? mask.ptr<unsigned char>(line) : mask.data + line;
    const float* const z = along_rows ? depth_roi.ptr<float>(line) : depth_roi.ptr<float>() + line;
    const auto object = [&](int k) { return at[k * mask_stride] != 0; };
    const auto open_gap = [&](int k) { return !(z[k * depth_stride] > 0.0F) && !object(k); };
    int k = 0;
    while (k < length) {
      if (!open_gap(k)) {
        ++k;
        continue;
      }
      const int start = k;
      while (k < length && open_gap(k)) {
        ++k;
      }
      const bool left_object = start > 0 && object(start - 1);
      const bool right_object = k < length && object(k);
      const bool left_open = (start == 0 && borders.before) || left_object;
      const bool right_open = (k == length && borders.after) || right_object;
      if ((left_object || right_object) && left_open && right_open && k - start <= kMaxRun) {
        for (int j = start; j < k; ++j) {
          at[j * mask_stride] = 255;
        }
      }
    }
  }
}

// Labels the mask's pixels by the surface they belong to: 4-neighbours in the mask are one
// component when their depths continue one surface (same_surface); a pixel without depth (a
// dropout the closing or the run filling took in) joins the component that reaches it first
// and passes on the depth read last before it. Components start at pixels with depth, so a
// dropout between the person and the counter behind him does not join the two. Returns the
// number of labels (0 = not in the mask).
int label_surfaces(const cv::Mat& mask, const cv::Mat& depth_roi, double step_relative,
                   cv::Mat& labels) {
  labels = cv::Mat::zeros(mask.size(), CV_32S);
  cv::Mat carried(mask.size(), CV_32F, cv::Scalar(0.0F));  // the depth each pixel passes on
  std::vector<cv::Point> queue;
  int count = 1;
  auto flood = [&](cv::Point start) {
    const int label = count++;
    labels.at<int>(start) = label;
    const float z = depth_roi.at<float>(start);
    carried.at<float>(start) = z > 0.0F ? z : 0.0F;
    queue.assign(1, start);
    for (std::size_t next = 0; next < queue.size(); ++next) {
      const cv::Point p = queue[next];
      const float from = carried.at<float>(p);
      for (const cv::Point d :
           {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
        const cv::Point q = p + d;
        if (q.x < 0 || q.y < 0 || q.x >= mask.cols || q.y >= mask.rows ||
            mask.at<unsigned char>(q) == 0 || labels.at<int>(q) != 0) {
          continue;
        }
        const float to = depth_roi.at<float>(q);
        const bool read = to > 0.0F && std::isfinite(to);
        if (read && from > 0.0F && !same_surface(from, to, step_relative)) {
          continue;
        }
        labels.at<int>(q) = label;
        carried.at<float>(q) = read ? to : from;
        queue.push_back(q);
      }
    }
  };
  for (const bool with_depth : {true, false}) {
    for (int v = 0; v < mask.rows; ++v) {
      for (int u = 0; u < mask.cols; ++u) {
        const float z = depth_roi.at<float>(v, u);
        const bool read = z > 0.0F && std::isfinite(z);
        if (mask.at<unsigned char>(v, u) != 0 && labels.at<int>(v, u) == 0 && read == with_depth) {
          flood({u, v});
        }
      }
    }
  }
  return count;
}

// SINet knows people only; "body" (Yolo-Fastest's person model) and other spellings count.
bool is_person(const Detection& detection) {
  return canonical_coco_name(detection.class_name) == "person";
}

cv::Rect core_of(const cv::Rect& box, const DepthMaskSettings& settings) {
  const int core_w = std::max(1, static_cast<int>(box.width * settings.core_fraction));
  const int core_h = std::max(1, static_cast<int>(box.height * settings.core_fraction));
  return {box.x + (box.width - core_w) / 2, box.y + (box.height - core_h) / 2, core_w, core_h};
}

// The part of `roi` inside the depth image, empty when there is none (or no metric depth).
cv::Rect depth_box(const cv::Mat& depth, const cv::Rect& roi) {
  return depth.type() == CV_32FC1 ? roi & cv::Rect(0, 0, depth.cols, depth.rows) : cv::Rect();
}

// The mask of the object whose layer lies at depth `layer` in `box` (see segment_depth_layer).
cv::Mat segment_layer(const cv::Mat& depth, const cv::Rect& box, float layer,
                      const DepthMaskSettings& settings) {
  const auto low = static_cast<float>(layer - settings.front_m);
  const auto high = static_cast<float>(layer + settings.back_m);
  const cv::Mat depth_roi = depth(box);
  const cv::Rect local_core = core_of(box, settings) - box.tl();
  const DepthRamp ramp = fit_depth_ramp(depth_roi, local_core, layer, low, high);
  cv::Mat mask(box.size(), CV_8U, cv::Scalar(0));
  // In locals: the byte stores below could alias a member read in the loop's bound.
  const int width = box.width;
  for (int v = 0; v < box.height; ++v) {
    const float* row = depth.ptr<float>(box.y + v) + box.x;
    auto* out = mask.ptr<unsigned char>(v);
    const double centre = ramp.at(v);
    const FloatBand band = floats_within(centre - settings.front_m, centre + settings.back_m);
    for (int u = 0; u < width; ++u) {
      const float z = row[u];
      // Non-short-circuit float compares: the loop vectorises.
      out[u] = (static_cast<int>(z > 0.0F) & static_cast<int>(z >= band.low) &
                static_cast<int>(z <= band.high)) != 0
                   ? 255
                   : 0;
    }
  }
  if (const std::optional<InversePlane> support = find_support_plane(
          mask, depth_roi, local_core, settings.floor_rows_fraction, settings.support)) {
    remove_plane_pixels(mask, depth_roi, *support, settings.support.sigmas);
  }
  remove_floor_near_feet(mask, depth_roi, ramp, settings);
  if (settings.close_radius_px > 0) {
    const int size = 2 * settings.close_radius_px + 1;
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {size, size});
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kernel);
  }
  fill_unknown_runs(mask, depth_roi, true, {box.x == 0, box.x + box.width == depth.cols});
  fill_unknown_runs(mask, depth_roi, false, {box.y == 0, box.y + box.height == depth.rows});
  // The object is what touches the core (over one surface, when asked); other pixels in the
  // depth band (a table edge beside a person, the counter behind him) are separate components.
  cv::Mat labels;
  const int count = settings.surface_step_relative > 0.0
                        ? label_surfaces(mask, depth_roi, settings.surface_step_relative, labels)
                        : cv::connectedComponents(mask, labels, 8, CV_32S);
  if (count <= 1) {
    return {};
  }
  std::vector<int> core_hits(static_cast<std::size_t>(count), 0);
  for (int v = local_core.y; v < local_core.y + local_core.height; ++v) {
    const int* row = labels.ptr<int>(v);
    for (int u = local_core.x; u < local_core.x + local_core.width; ++u) {
      ++core_hits[static_cast<std::size_t>(row[u])];
    }
  }
  core_hits[0] = 0;
  const int largest = *std::max_element(core_hits.begin(), core_hits.end());
  if (largest == 0) {
    return {};
  }
  for (int v = 0; v < mask.rows; ++v) {
    const int* row = labels.ptr<int>(v);
    auto* out = mask.ptr<unsigned char>(v);
    for (int u = 0; u < mask.cols; ++u) {
      // Keep every component with a real share of the core (a person split by an arm).
      const int hits = core_hits[static_cast<std::size_t>(row[u])];
      out[u] = hits > 0 && hits * 10 >= largest ? 255 : 0;
    }
  }
  return mask;
}

// The hidden layer behind a person's layer at `first_layer` in `box` (HiddenLayerSettings), as
// a box-local mask over `box`, or an empty Mat. `mask`: the person's own mask (box-local);
// `claimed`: pixels nearer objects explain (image-sized).
cv::Mat hidden_layer(const cv::Mat& depth, const cv::Rect& box, float first_layer,
                     const cv::Mat& mask, const cv::Mat& claimed,
                     const DepthMaskSettings& settings) {
  const HiddenLayerSettings& hidden = settings.hidden;
  const cv::Mat depth_roi = depth(box);
  const cv::Mat claimed_roi = claimed(box);
  const auto beyond = static_cast<float>(first_layer + settings.back_m);
  // Every other pixel of every other row: the layers' shares need no more, and this runs on
  // every person's box of every frame.
  constexpr int kStride = 2;
  std::vector<float> values;
  for (int v = 0; v < box.height; v += kStride) {
    const float* z = depth_roi.ptr<float>(v);
    const unsigned char* own = mask.ptr<unsigned char>(v);
    const unsigned char* taken = claimed_roi.ptr<unsigned char>(v);
    for (int u = 0; u < box.width; u += kStride) {
      if (z[u] > beyond && std::isfinite(z[u]) && own[u] == 0 && taken[u] == 0) {
        values.push_back(z[u]);
      }
    }
  }
  // The sampled pixels' share of the box.
  const double area = static_cast<double>(((box.height + kStride - 1) / kStride) *
                                          ((box.width + kStride - 1) / kStride));
  if (values.empty() || static_cast<double>(values.size()) < hidden.min_area * area) {
    return {};
  }
  const DepthHistogram histogram(std::move(values), settings.bin_m);
  std::optional<float> layer;
  for (const std::size_t peak : histogram.strong_peaks(settings.peak_share)) {
    const float candidate = histogram.layer_at(peak);
    const auto behind_from = static_cast<float>(candidate + settings.back_m);
    const auto behind = std::count_if(histogram.values().begin(), histogram.values().end(),
                                      [&](float z) { return z > behind_from; });
    if (static_cast<double>(behind) >= hidden.behind_share * area) {
      layer = candidate;  // not the background: more of the box lies behind it
      break;
    }
  }
  if (!layer) {
    return {};
  }
  cv::Mat second = segment_layer(depth, box, *layer, settings);
  if (second.empty()) {
    return {};
  }
  second.setTo(0, mask);
  second.setTo(0, claimed_roi);
  const cv::Rect extent = cv::boundingRect(second);
  if (extent.height < hidden.min_height * box.height ||
      cv::countNonZero(second) < hidden.min_area * static_cast<double>(box.area())) {
    return {};
  }
  return second;
}

// `layer` (box-local over `box`) as a detection of class kHiddenLayerClass, found in
// `person`'s box.
Detection hidden_layer_detection(const Detection& person, const cv::Mat& layer, const cv::Rect& box,
                                 cv::Size image_size) {
  const cv::Rect extent = cv::boundingRect(layer);
  Detection hidden;
  hidden.class_name = kHiddenLayerClass;
  hidden.score = person.score;
  hidden.box = cv::Rect2f(extent + box.tl());
  hidden.mask_roi = pixel_rect(hidden.box, image_size);
  hidden.mask = layer(hidden.mask_roi - box.tl()).clone();
  return hidden;
}

}  // namespace

cv::Mat segment_depth_layer(const cv::Mat& depth, const cv::Rect& roi,
                            const DepthMaskSettings& settings, const cv::Mat& claimed) {
  const cv::Rect box = depth_box(depth, roi);
  if (box.empty()) {
    return {};
  }
  const std::optional<float> layer =
      dominant_near_depth(depth, core_of(box, settings), settings, claimed);
  return layer ? segment_layer(depth, box, *layer, settings) : cv::Mat();
}

void fuse_instance_mask(Detection& detection, cv::Mat segmentation, cv::Size image_size,
                        const MaskFusionSettings& settings) {
  const cv::Rect roi = pixel_rect(detection.box, image_size);
  if (segmentation.empty() || roi.empty() || segmentation.size() != roi.size()) {
    detection.mask.release();
    detection.mask_roi = roi;
    return;
  }
  // Eq. 4: s_o = area(seg) / area(box).
  const double s_o = static_cast<double>(cv::countNonZero(segmentation)) / roi.area();
  if (s_o > settings.min_area_ratio) {
    detection.mask = std::move(segmentation);
  } else {
    detection.mask.release();
  }
  detection.mask_roi = roi;
}

void attach_instance_masks(std::vector<Detection>& detections, const cv::Mat& depth,
                           cv::Size image_size, const InstanceMaskSettings& settings,
                           const PortraitMasks& portrait) {
  const bool from_depth = settings.depth_masks && !depth.empty();
  // Near objects first: where boxes overlap (one person behind another), the farther box's
  // layer is voted by the core pixels the nearer objects' masks have not explained.
  struct Pending {
    float layer_depth = 0.0F;  // 0 without a depth layer (model masks, no depth): first
    std::size_t index = 0;
    std::optional<float> layer;
    cv::Rect box;  // in the depth image
  };
  std::vector<Pending> order;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    Pending pending{0.0F, i, std::nullopt, {}};
    if (from_depth && !detections[i].has_mask()) {
      pending.box = depth_box(depth, pixel_rect(detections[i].box, image_size));
      if (!pending.box.empty()) {
        pending.layer =
            dominant_near_depth(depth, core_of(pending.box, settings.depth), settings.depth, {});
      }
      pending.layer_depth = pending.layer.value_or(0.0F);
    }
    order.push_back(pending);
  }
  std::sort(order.begin(), order.end(), [](const Pending& a, const Pending& b) {
    return std::tie(a.layer_depth, a.index) < std::tie(b.layer_depth, b.index);
  });
  cv::Mat claimed;
  if (from_depth) {
    claimed = cv::Mat::zeros(depth.size(), CV_8U);
  }
  std::vector<Detection> hidden_layers;
  for (Pending& pending : order) {
    Detection& detection = detections[pending.index];
    cv::Mat segmentation;
    const cv::Rect roi = pixel_rect(detection.box, image_size);
    if (detection.has_mask()) {
      segmentation = detection.mask;
    } else if (from_depth && pending.layer) {
      // Only a core that nearer masks reach needs its layer voted again without them.
      const cv::Rect core = core_of(pending.box, settings.depth);
      if (cv::countNonZero(claimed(core)) > 0) {
        pending.layer = dominant_near_depth(depth, core, settings.depth, claimed);
      }
      if (pending.layer) {
        segmentation = segment_layer(depth, pending.box, *pending.layer, settings.depth);
        if (settings.depth.hidden.enabled && !segmentation.empty() && is_person(detection)) {
          const cv::Mat layer = hidden_layer(depth, pending.box, *pending.layer, segmentation,
                                             claimed, settings.depth);
          if (!layer.empty()) {
            hidden_layers.push_back(
                hidden_layer_detection(detection, layer, pending.box, image_size));
          }
        }
      }
    } else if (depth.empty() && portrait.segmenter != nullptr && is_person(detection)) {
      segmentation = portrait.segmenter->segment(portrait.bgr, roi);
    }
    const bool depth_layer = !detection.has_mask() && from_depth && pending.layer;
    fuse_instance_mask(detection, std::move(segmentation), image_size, settings.fusion);
    if (depth_layer && detection.has_mask()) {
      grow_mask_past_box(detection, depth, settings.growth, settings.depth.surface_step_relative,
                         settings.depth.floor_rows_fraction);
    }
    if (from_depth && detection.has_mask()) {
      claimed(detection.mask_roi).setTo(255, detection.mask);
    }
  }
  for (Detection& hidden : hidden_layers) {
    detections.push_back(std::move(hidden));
  }
}

}  // namespace stillslam
