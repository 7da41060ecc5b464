#include "stillslam/persistence/map_decoding.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>

#include <fmt/format.h>

#include "stillslam/persistence/map_file_format.hpp"
#include "stillslam/util/byte_io.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {
constexpr std::uint32_t kMaxPyramidLevels = 32;
constexpr int kMaxLineOctave = 8;
// Bytes of the fixed-size records, to bound counts before anything is allocated for them.
constexpr std::size_t kKeypointBytes = 5 * 4 + 2 * 4 + 2 * 4 + 32 + 2 * 4;
constexpr std::size_t kMinSegmentBytes = 17 * 4 + 4 * 8 + 32 + 1;
constexpr std::size_t kObservationBytes = 1 + 8 + 8 + 4;
constexpr std::size_t kEdgeBytes = 8 + 4;

class MapDecoder {
 public:
  MapDecoder(const std::filesystem::path& source, const MapIdentity& expected,
             std::shared_ptr<const CameraRig> rig, const Vocabulary& vocabulary)
      : source_(source), expected_(expected), rig_(std::move(rig)), vocabulary_(vocabulary) {}

  DecodedMap decode(std::string_view bytes) {
    const std::vector<std::string_view> payloads = parse_map_container(bytes, source_);
    for (std::size_t i = 0; i < payloads.size(); ++i) {
      ByteReader in(payloads[i], source_,
                    fmt::format("map file ({} section)", section_name(kMapSections[i])));
      decode_section(kMapSections[i], in);
      if (in.remaining() != 0) {
        corrupt(fmt::format("{} unexpected bytes at the end of the {} section", in.remaining(),
                            section_name(kMapSections[i])));
      }
    }
    check_tree();
    return std::move(result_);
  }

 private:
  [[noreturn]] void corrupt(const std::string& problem) const {
    throw Error(source_, "corrupt map file: " + problem);
  }
  double finite(double value, const char* what) const {
    if (!std::isfinite(value)) {
      corrupt(fmt::format("{} is not a finite number", what));
    }
    return value;
  }
  float finite(float value, const char* what) const {
    return static_cast<float>(finite(static_cast<double>(value), what));
  }
  Eigen::Vector3d read_vector(ByteReader& in, const char* what) const {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      v[i] = finite(in.f64(), what);
    }
    return v;
  }
  cv::Mat read_descriptor_row(ByteReader& in) const {
    cv::Mat descriptor(1, 32, CV_8U);
    in.raw(descriptor.ptr<std::uint8_t>(0), 32);
    return descriptor;
  }

  void decode_section(MapSection section, ByteReader& in) {
    switch (section) {
      case MapSection::camera:
        return check_camera(in);
      case MapSection::vocabulary:
        return check_vocabulary(in);
      case MapSection::counters:
        return read_counters(in);
      case MapSection::keyframes:
        return read_keyframes(in);
      case MapSection::points:
        return read_points(in);
      case MapSection::lines:
        return read_lines(in);
      case MapSection::observations:
        return read_observations(in);
      case MapSection::graph:
        return read_graph(in);
    }
  }

  void check_camera(ByteReader& in) const {
    const CameraRig& run = expected_.rig;
    const std::uint32_t sensor = in.u32();
    if (sensor != static_cast<std::uint32_t>(run.sensor)) {
      throw Error(source_, fmt::format("the map was built with another sensor (kind {}; this run "
                                       "is kind {}: 0 mono, 1 stereo, 2 rgbd)",
                                       sensor, static_cast<std::uint32_t>(run.sensor)));
    }
    const RadialTangentialDistortion& d = run.camera.distortion();
    const std::pair<const char*, double> expected_values[] = {{"fx", run.camera.fx()},
                                                              {"fy", run.camera.fy()},
                                                              {"cx", run.camera.cx()},
                                                              {"cy", run.camera.cy()}};
    for (const auto& [name, value] : expected_values) {
      check_camera_value(name, in.f64(), value);
    }
    check_camera_value("width", in.i32(), run.camera.width());
    check_camera_value("height", in.i32(), run.camera.height());
    const std::pair<const char*, double> distortion[] = {
        {"k1", d.k1}, {"k2", d.k2}, {"p1", d.p1}, {"p2", d.p2}, {"k3", d.k3}, {"bf", run.bf}};
    for (const auto& [name, value] : distortion) {
      check_camera_value(name, in.f64(), value);
    }
    static_cast<void>(in.f64());  // close depth: ThDepth may differ between runs
    check_camera_value("DepthMapFactor", in.f64(), run.depth_map_factor);
  }
  void check_camera_value(const char* name, double saved, double run) const {
    if (saved != run) {
      throw Error(source_, fmt::format("the map was built with another camera: {} is {} in the "
                                       "map and {} in this run's settings",
                                       name, saved, run));
    }
  }

  void check_vocabulary(ByteReader& in) const {
    const std::string_view hash = in.view(64);
    const std::uint64_t words = in.u64();
    if (hash != expected_.vocabulary_sha256 || words != expected_.vocabulary_words) {
      throw Error(source_, fmt::format("the map was built with another vocabulary (SHA-256 {}, {} "
                                       "words; this run's has SHA-256 {}, {} words)",
                                       hash, words, expected_.vocabulary_sha256,
                                       expected_.vocabulary_words));
    }
  }

  void read_counters(ByteReader& in) {
    result_.next_frame_id = in.u64();
    result_.contents.next_keyframe_id = in.u64();
    result_.contents.next_point_id = in.u64();
    result_.contents.next_line_id = in.u64();
  }

  void read_keypoints(ByteReader& in, FeatureObservations& observations, int levels,
                      const ImageBounds& bounds) const {
    const std::uint32_t count = in.u32();
    in.require_items(count, kKeypointBytes, "keypoints");
    OrbFeatures& features = observations.features;
    features.keypoints.resize(count);
    features.undistorted.resize(count);
    features.descriptors = cv::Mat(static_cast<int>(count), 32, CV_8U);
    observations.depth.resize(count);
    observations.u_right.resize(count);
    std::vector<int> octaves(count);
    for (std::uint32_t i = 0; i < count; ++i) {
      cv::KeyPoint& keypoint = features.keypoints[i];
      keypoint.pt.x = finite(in.f32(), "a keypoint's x");
      keypoint.pt.y = finite(in.f32(), "a keypoint's y");
      keypoint.size = in.f32();
      keypoint.angle = finite(in.f32(), "a keypoint's angle");
      keypoint.response = in.f32();
      keypoint.octave = in.i32();
      keypoint.class_id = in.i32();
      if (keypoint.octave < 0 || keypoint.octave >= levels) {
        corrupt(fmt::format("a keypoint's octave {} is outside the {}-level pyramid",
                            keypoint.octave, levels));
      }
      octaves[i] = keypoint.octave;
      features.undistorted[i].x = finite(in.f32(), "an undistorted keypoint's x");
      features.undistorted[i].y = finite(in.f32(), "an undistorted keypoint's y");
      in.raw(features.descriptors.ptr<std::uint8_t>(static_cast<int>(i)), 32);
      observations.depth[i] = finite(in.f32(), "a keypoint's depth");
      observations.u_right[i] = finite(in.f32(), "a keypoint's right coordinate");
    }
    features.grid = FeatureGrid(bounds, features.undistorted, octaves);
  }

  void read_segments(ByteReader& in, LineObservations& lines) const {
    const std::uint32_t count = in.u32();
    in.require_items(count, kMinSegmentBytes, "line segments");
    lines.features.keylines.resize(count);
    lines.features.segments.resize(count);
    lines.features.descriptors = cv::Mat(static_cast<int>(count), 32, CV_8U);
    lines.from_depth.resize(count);
    for (std::uint32_t i = 0; i < count; ++i) {
      cv::line_descriptor::KeyLine& k = lines.features.keylines[i];
      k.angle = in.f32();
      k.class_id = in.i32();
      k.octave = in.i32();
      if (k.octave < 0 || k.octave >= kMaxLineOctave) {
        corrupt(fmt::format("a line segment's octave {} is out of range", k.octave));
      }
      for (float* value : {&k.pt.x, &k.pt.y, &k.response, &k.size, &k.startPointX, &k.startPointY,
                           &k.endPointX, &k.endPointY, &k.sPointInOctaveX, &k.sPointInOctaveY,
                           &k.ePointInOctaveX, &k.ePointInOctaveY, &k.lineLength}) {
        *value = in.f32();
      }
      k.numOfPixels = in.i32();
      Segment2d& segment = lines.features.segments[i];
      for (double* value :
           {&segment.start.x(), &segment.start.y(), &segment.end.x(), &segment.end.y()}) {
        *value = finite(in.f64(), "a line segment's endpoint");
      }
      in.raw(lines.features.descriptors.ptr<std::uint8_t>(static_cast<int>(i)), 32);
      if (read_flag(in, "a segment's 3-D fit flag")) {
        LineSegment3d fit;
        fit.start = read_vector(in, "a segment's 3-D fit");
        fit.end = read_vector(in, "a segment's 3-D fit");
        lines.from_depth[i] = fit;
      }
    }
  }

  bool read_flag(ByteReader& in, const char* what) const {
    const std::uint8_t flag = in.u8();
    if (flag > 1) {
      corrupt(fmt::format("{} is {}, not 0 or 1", what, flag));
    }
    return flag == 1;
  }

  void read_keyframe(ByteReader& in) {
    const std::uint64_t id = in.u64();
    if (!keyframes_.empty() && id <= result_.contents.keyframes.back()->id()) {
      corrupt(fmt::format("keyframe id {} does not follow {}", id,
                          result_.contents.keyframes.back()->id()));
    }
    if (id >= result_.contents.next_keyframe_id) {
      corrupt(fmt::format("keyframe id {} is not below the next keyframe id {}", id,
                          result_.contents.next_keyframe_id));
    }
    const std::uint64_t frame_id = in.u64();
    if (frame_id >= result_.next_frame_id) {
      corrupt(fmt::format("keyframe {}'s frame id {} is not below the next frame id {}", id,
                          frame_id, result_.next_frame_id));
    }
    const double timestamp = finite(in.f64(), "a keyframe's timestamp");
    Eigen::Quaterniond rotation;
    rotation.x() = finite(in.f64(), "a keyframe's rotation");
    rotation.y() = finite(in.f64(), "a keyframe's rotation");
    rotation.z() = finite(in.f64(), "a keyframe's rotation");
    rotation.w() = finite(in.f64(), "a keyframe's rotation");
    if (std::abs(rotation.norm() - 1.0) > 1e-6) {
      corrupt(fmt::format("keyframe {}'s rotation is not a unit quaternion", id));
    }
    const Eigen::Vector3d translation = read_vector(in, "a keyframe's translation");
    const bool dynamic_frame = read_flag(in, "a keyframe's dynamic flag");

    const std::uint32_t levels = in.u32();
    const double scale_factor = in.f64();
    const std::int32_t feature_count = in.i32();
    if (levels < 1 || levels > kMaxPyramidLevels || !(scale_factor > 1.0 && scale_factor < 4.0) ||
        feature_count < 0) {
      corrupt(fmt::format("keyframe {}'s pyramid ({} levels, scale {}, {} features) is invalid", id,
                          levels, scale_factor, feature_count));
    }
    FeatureObservations observations;
    observations.features.pyramid =
        ScalePyramid(static_cast<int>(levels), scale_factor, feature_count);
    observations.features.global_fast_threshold = in.f64();
    ImageBounds bounds;
    for (float* value : {&bounds.min_x, &bounds.max_x, &bounds.min_y, &bounds.max_y}) {
      *value = finite(in.f32(), "a keyframe's grid bounds");
    }
    if (!(bounds.min_x < bounds.max_x && bounds.min_y < bounds.max_y)) {
      corrupt(fmt::format("keyframe {}'s grid bounds are empty", id));
    }
    read_keypoints(in, observations, static_cast<int>(levels), bounds);
    read_segments(in, observations.lines);
    if (!observations.features.empty()) {
      BowTransform transform =
          vocabulary_.transform(observations.features.descriptors, Vocabulary::kDefaultLevelsUp);
      observations.bow = std::move(transform.bow);
      observations.feature_vector = std::move(transform.features);
    }
    Frame frame(frame_id, timestamp, rig_, std::move(observations));
    frame.set_pose(SE3(rotation, translation));
    frame.semantics.dynamic_frame = dynamic_frame;
    result_.contents.keyframes.push_back(std::make_unique<KeyFrame>(id, frame));
    keyframes_[id] = result_.contents.keyframes.back().get();
  }

  void read_keyframes(ByteReader& in) {
    const std::uint64_t count = in.u64();
    in.require_items(count, 8 + 8 + 8 + 7 * 8 + 1 + 4 + 8 + 4 + 8 + 16 + 4 + 4, "keyframes");
    for (std::uint64_t i = 0; i < count; ++i) {
      read_keyframe(in);
    }
  }

  KeyFrame* keyframe_or_none(std::uint64_t id, const char* what) const {
    if (id == kNoKeyframeId) {
      return nullptr;
    }
    const auto it = keyframes_.find(id);
    if (it == keyframes_.end()) {
      corrupt(fmt::format("{} names keyframe {}, which the file does not hold", what, id));
    }
    return it->second;
  }

  // The fields every landmark kind starts with: id (ascending), frame, first and reference
  // keyframe.
  struct LandmarkHead {
    std::uint64_t id = 0;
    std::uint64_t created_in_frame = 0;
    std::uint64_t first_keyframe_id = 0;
    KeyFrame* reference = nullptr;
  };
  LandmarkHead read_head(ByteReader& in, std::optional<std::uint64_t> previous_id,
                         std::uint64_t next_id, const char* kind) const {
    LandmarkHead head;
    head.id = in.u64();
    if ((previous_id && head.id <= *previous_id) || head.id >= next_id) {
      corrupt(fmt::format("{} id {} is out of order or not below the next id {}", kind, head.id,
                          next_id));
    }
    head.created_in_frame = in.u64();
    head.first_keyframe_id = in.u64();
    head.reference = keyframe_or_none(in.u64(), kind);
    return head;
  }
  void read_tail(ByteReader& in, Landmark& landmark) const {
    if (read_flag(in, "a landmark's descriptor flag")) {
      landmark.set_descriptor(read_descriptor_row(in));
    }
    VisibilityCounts counts;
    counts.visible = in.i32();
    counts.found = in.i32();
    counts.consecutive_rejections = in.i32();
    landmark.restore_counts(counts);
  }

  void read_points(ByteReader& in) {
    const std::uint64_t count = in.u64();
    in.require_items(count, 4 * 8 + 8 * 8 + 1 + 3 * 4, "points");
    auto& points = result_.contents.points;
    for (std::uint64_t i = 0; i < count; ++i) {
      const LandmarkHead head =
          read_head(in, points.empty() ? std::nullopt : std::optional(points.back()->id()),
                    result_.contents.next_point_id, "point");
      const Eigen::Vector3d position = read_vector(in, "a point's position");
      const Eigen::Vector3d normal = read_vector(in, "a point's normal");
      const double min_distance = finite(in.f64(), "a point's distance range");
      const double max_distance = finite(in.f64(), "a point's distance range");
      auto point =
          std::make_unique<MapPoint>(head.id, position, head.reference, head.created_in_frame);
      point->restore_normal_and_depth(normal, min_distance, max_distance);
      read_tail(in, *point);
      point->restore_first_keyframe_id(head.first_keyframe_id);
      points_[head.id] = point.get();
      points.push_back(std::move(point));
    }
  }

  void read_lines(ByteReader& in) {
    const std::uint64_t count = in.u64();
    in.require_items(count, 4 * 8 + 12 * 8 + 1 + 3 * 4, "lines");
    auto& lines = result_.contents.lines;
    for (std::uint64_t i = 0; i < count; ++i) {
      const LandmarkHead head =
          read_head(in, lines.empty() ? std::nullopt : std::optional(lines.back()->id()),
                    result_.contents.next_line_id, "line");
      LineSegment3d segment;
      segment.start = read_vector(in, "a line's endpoint");
      segment.end = read_vector(in, "a line's endpoint");
      const Eigen::Vector3d moment = read_vector(in, "a line's Plücker moment");
      const Eigen::Vector3d direction = read_vector(in, "a line's Plücker direction");
      auto line =
          std::make_unique<MapLine>(head.id, segment, head.reference, head.created_in_frame);
      if (line->line().moment() != moment || line->line().direction() != direction) {
        corrupt(
            fmt::format("line {}'s Plücker coordinates are not those of its endpoints", head.id));
      }
      read_tail(in, *line);
      line->restore_first_keyframe_id(head.first_keyframe_id);
      lines_[head.id] = line.get();
      lines.push_back(std::move(line));
    }
  }

  template <typename Landmark>
  Landmark* landmark_by_id(const std::unordered_map<std::uint64_t, Landmark*>& landmarks,
                           std::uint64_t id, const char* kind) const {
    const auto it = landmarks.find(id);
    if (it == landmarks.end()) {
      corrupt(fmt::format("an observation names {} {}, which the file does not hold", kind, id));
    }
    return it->second;
  }

  void read_observations(ByteReader& in) {
    const std::uint64_t count = in.u64();
    in.require_items(count, kObservationBytes, "observations");
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::uint8_t kind = in.u8();
      const std::uint64_t landmark_id = in.u64();
      KeyFrame* keyframe = keyframe_or_none(in.u64(), "an observation");
      const std::uint32_t index = in.u32();
      if (keyframe == nullptr || kind > 1) {
        corrupt("an observation has no keyframe or an unknown landmark kind");
      }
      if (kind == 0) {
        MapPoint* point = landmark_by_id(points_, landmark_id, "point");
        if (index >= keyframe->size() || keyframe->landmark(index) != nullptr ||
            point->is_observed_by(keyframe)) {
          corrupt(
              fmt::format("point {}'s observation by keyframe {} (keypoint {}) is out of "
                          "range or repeated",
                          landmark_id, keyframe->id(), index));
        }
        point->add_observation(keyframe, index);
        keyframe->set_landmark(index, point);
      } else {
        MapLine* line = landmark_by_id(lines_, landmark_id, "line");
        if (index >= keyframe->observations().lines.size() ||
            keyframe->line_landmark(index) != nullptr || line->is_observed_by(keyframe)) {
          corrupt(
              fmt::format("line {}'s observation by keyframe {} (segment {}) is out of "
                          "range or repeated",
                          landmark_id, keyframe->id(), index));
        }
        line->add_observation(keyframe, index);
        keyframe->set_line_landmark(index, line);
      }
    }
  }

  void read_graph(ByteReader& in) {
    for (const auto& keyframe : result_.contents.keyframes) {
      if (in.u64() != keyframe->id()) {
        corrupt(fmt::format("the graph's entries do not follow the keyframes (at keyframe {})",
                            keyframe->id()));
      }
      KeyFrame* parent = keyframe_or_none(in.u64(), "a keyframe's parent");
      if (parent == keyframe.get()) {
        corrupt(fmt::format("keyframe {} is its own parent", keyframe->id()));
      }
      keyframe->restore_parent(parent);
      const std::uint32_t edges = in.u32();
      in.require_items(edges, kEdgeBytes, "covisibility edges");
      for (std::uint32_t e = 0; e < edges; ++e) {
        KeyFrame* other = keyframe_or_none(in.u64(), "a covisibility edge");
        const std::int32_t weight = in.i32();
        if (other == nullptr || other == keyframe.get() || weight <= 0) {
          corrupt(fmt::format("keyframe {} has an invalid covisibility edge", keyframe->id()));
        }
        keyframe->add_connection(other, weight);
      }
      const std::uint32_t loops = in.u32();
      in.require_items(loops, 8, "loop edges");
      for (std::uint32_t l = 0; l < loops; ++l) {
        KeyFrame* other = keyframe_or_none(in.u64(), "a loop edge");
        if (other == nullptr) {
          corrupt(fmt::format("keyframe {} has a loop edge to no keyframe", keyframe->id()));
        }
        keyframe->add_loop_edge(other);
      }
    }
  }

  // The parents must form a forest: walking up from any keyframe reaches a root.
  void check_tree() const {
    std::unordered_map<const KeyFrame*, int> state;  // 1 on the current walk, 2 reaches a root
    for (const auto& start : result_.contents.keyframes) {
      std::vector<const KeyFrame*> walk;
      const KeyFrame* at = start.get();
      while (at != nullptr && state[at] != 2) {
        if (state[at] == 1) {
          corrupt(fmt::format("the spanning tree has a cycle through keyframe {}", at->id()));
        }
        state[at] = 1;
        walk.push_back(at);
        at = at->parent();
      }
      for (const KeyFrame* visited : walk) {
        state[visited] = 2;
      }
    }
  }

  const std::filesystem::path& source_;
  const MapIdentity& expected_;
  std::shared_ptr<const CameraRig> rig_;
  const Vocabulary& vocabulary_;
  DecodedMap result_;
  std::unordered_map<std::uint64_t, KeyFrame*> keyframes_;
  std::unordered_map<std::uint64_t, MapPoint*> points_;
  std::unordered_map<std::uint64_t, MapLine*> lines_;
};

}  // namespace

DecodedMap decode_map(std::string_view bytes, const std::filesystem::path& source,
                      const MapIdentity& expected, std::shared_ptr<const CameraRig> rig,
                      const Vocabulary& vocabulary) {
  return MapDecoder(source, expected, std::move(rig), vocabulary).decode(bytes);
}

}  // namespace stillslam
