// Payloads of the map file's sections (version 1). Numbers are little-endian; "pose" is
// T_camera_world as 7 f64 (quaternion x y z w, translation x y z); "desc" is u8 present + 32
// descriptor bytes when present; "none" as an id is 2^64 - 1.
//
// camera:       u32 sensor (0 mono, 1 stereo, 2 rgbd), f64 fx fy cx cy, i32 width height,
//               f64 k1 k2 p1 p2 k3, f64 bf, f64 close depth, f64 depth map factor
// vocabulary:   64 bytes SHA-256 hex of the vocabulary file, u64 word count
// counters:     u64 next frame id, next keyframe id, next point id, next line id
// keyframes:    u64 count, then per keyframe (ascending ids):
//                 u64 id, u64 frame id, f64 timestamp, pose, u8 dynamic frame,
//                 u32 pyramid levels, f64 scale factor, i32 features, f64 FAST threshold,
//                 f32 grid bounds min x max x min y max y,
//                 u32 keypoints N, N x (f32 x y size angle response, i32 octave class id,
//                   f32 undistorted x y, 32 descriptor bytes, f32 depth, f32 u right),
//                 u32 segments M, M x (KeyLine: f32 angle, i32 class id octave, f32 pt x y
//                   response size start x y end x y start-in-octave x y end-in-octave x y
//                   length, i32 pixels; f64 undistorted start x y end x y; 32 LBD bytes;
//                   u8 has 3-D fit [+ f64 start xyz end xyz, camera frame])
// points:       u64 count, per point (ascending ids): u64 id, created in frame, first keyframe,
//               reference keyframe; f64 position xyz, normal xyz, measured min and max
//               distance; desc; i32 visible found consecutive rejections
// lines:        u64 count, per line: u64 id, created in frame, first keyframe, reference
//               keyframe; f64 segment start xyz end xyz; f64 Plücker moment xyz direction xyz;
//               desc; i32 visible found consecutive rejections
// observations: u64 count, per observation: u8 kind (0 point, 1 line), u64 landmark id,
//               u64 keyframe id, u32 feature index (keypoint or segment)
// graph:        per keyframe of the keyframes section, in its order: u64 id, u64 parent (none
//               for the root), u32 C, C x (u64 keyframe id, i32 weight), u32 L, L x u64 loop
//               keyframe id
#include "stillslam/persistence/map_encoding.hpp"

#include <limits>
#include <set>

#include "stillslam/persistence/map_file_format.hpp"
#include "stillslam/util/byte_io.hpp"

namespace stillslam {
namespace {

void write_vector(ByteWriter& out, const Eigen::Vector3d& v) {
  out.f64(v.x());
  out.f64(v.y());
  out.f64(v.z());
}

void write_pose(ByteWriter& out, const SE3& pose) {
  const Eigen::Quaterniond& q = pose.rotation();
  out.f64(q.x());
  out.f64(q.y());
  out.f64(q.z());
  out.f64(q.w());
  write_vector(out, pose.translation());
}

void write_descriptor(ByteWriter& out, const cv::Mat& descriptor) {
  const bool present = !descriptor.empty();
  out.u8(present ? 1 : 0);
  if (present) {
    out.raw(descriptor.ptr<std::uint8_t>(0), 32);
  }
}

void write_counts(ByteWriter& out, const VisibilityCounts& counts) {
  out.i32(counts.visible);
  out.i32(counts.found);
  out.i32(counts.consecutive_rejections);
}

std::uint64_t id_or_none(const KeyFrame* keyframe) {
  return keyframe != nullptr ? keyframe->id() : kNoKeyframeId;
}

std::string camera_payload(const CameraRig& rig) {
  ByteWriter out;
  out.u32(static_cast<std::uint32_t>(rig.sensor));
  const PinholeCamera& camera = rig.camera;
  for (const double value : {camera.fx(), camera.fy(), camera.cx(), camera.cy()}) {
    out.f64(value);
  }
  out.i32(camera.width());
  out.i32(camera.height());
  const RadialTangentialDistortion& d = camera.distortion();
  for (const double value :
       {d.k1, d.k2, d.p1, d.p2, d.k3, rig.bf, rig.close_depth, rig.depth_map_factor}) {
    out.f64(value);
  }
  return out.take();
}

void write_keypoints(ByteWriter& out, const FeatureObservations& observations) {
  const OrbFeatures& features = observations.features;
  out.u32(static_cast<std::uint32_t>(features.size()));
  for (std::size_t i = 0; i < features.size(); ++i) {
    const cv::KeyPoint& keypoint = features.keypoints[i];
    for (const float value :
         {keypoint.pt.x, keypoint.pt.y, keypoint.size, keypoint.angle, keypoint.response}) {
      out.f32(value);
    }
    out.i32(keypoint.octave);
    out.i32(keypoint.class_id);
    out.f32(features.undistorted[i].x);
    out.f32(features.undistorted[i].y);
    out.raw(features.descriptor(i), 32);
    out.f32(observations.depth[i]);
    out.f32(observations.u_right[i]);
  }
}

void write_segments(ByteWriter& out, const LineObservations& lines) {
  out.u32(static_cast<std::uint32_t>(lines.size()));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const cv::line_descriptor::KeyLine& k = lines.features.keylines[i];
    out.f32(k.angle);
    out.i32(k.class_id);
    out.i32(k.octave);
    for (const float value : {k.pt.x, k.pt.y, k.response, k.size, k.startPointX, k.startPointY,
                              k.endPointX, k.endPointY, k.sPointInOctaveX, k.sPointInOctaveY,
                              k.ePointInOctaveX, k.ePointInOctaveY, k.lineLength}) {
      out.f32(value);
    }
    out.i32(k.numOfPixels);
    const Segment2d& segment = lines.features.segments[i];
    for (const double value :
         {segment.start.x(), segment.start.y(), segment.end.x(), segment.end.y()}) {
      out.f64(value);
    }
    out.raw(lines.features.descriptor(i), 32);
    const auto& fit = lines.from_depth[i];
    out.u8(fit ? 1 : 0);
    if (fit) {
      write_vector(out, fit->start);
      write_vector(out, fit->end);
    }
  }
}

std::string keyframes_payload(const std::vector<KeyFrame*>& keyframes) {
  ByteWriter out;
  out.u64(keyframes.size());
  for (const KeyFrame* keyframe : keyframes) {
    out.u64(keyframe->id());
    out.u64(keyframe->frame_id());
    out.f64(keyframe->timestamp());
    write_pose(out, keyframe->pose());
    out.u8(keyframe->semantics().dynamic_frame ? 1 : 0);
    const OrbFeatures& features = keyframe->features();
    const auto& quota = features.pyramid.feature_quota();
    int feature_count = 0;
    for (const int level_quota : quota) {
      feature_count += level_quota;
    }
    out.u32(static_cast<std::uint32_t>(features.pyramid.levels()));
    out.f64(features.pyramid.scale_factor());
    out.i32(feature_count);
    out.f64(features.global_fast_threshold);
    const ImageBounds& bounds = features.grid.bounds();
    for (const float value : {bounds.min_x, bounds.max_x, bounds.min_y, bounds.max_y}) {
      out.f32(value);
    }
    write_keypoints(out, keyframe->observations());
    write_segments(out, keyframe->observations().lines);
  }
  return out.take();
}

// What every landmark kind writes first and last around its geometry.
void write_landmark_head(ByteWriter& out, const Landmark& landmark) {
  out.u64(landmark.id());
  out.u64(landmark.created_in_frame());
  out.u64(landmark.first_keyframe_id());
  out.u64(id_or_none(landmark.reference_keyframe()));
}

void write_landmark_tail(ByteWriter& out, const Landmark& landmark) {
  write_descriptor(out, landmark.descriptor());
  write_counts(out, landmark.counts());
}

std::string points_payload(const std::vector<MapPoint*>& points) {
  ByteWriter out;
  out.u64(points.size());
  for (const MapPoint* point : points) {
    write_landmark_head(out, *point);
    write_vector(out, point->position());
    write_vector(out, point->normal());
    const auto [min_distance, max_distance] = point->measured_distance_range();
    out.f64(min_distance);
    out.f64(max_distance);
    write_landmark_tail(out, *point);
  }
  return out.take();
}

std::string lines_payload(const std::vector<MapLine*>& lines) {
  ByteWriter out;
  out.u64(lines.size());
  for (const MapLine* line : lines) {
    write_landmark_head(out, *line);
    write_vector(out, line->segment().start);
    write_vector(out, line->segment().end);
    write_vector(out, line->line().moment());
    write_vector(out, line->line().direction());
    write_landmark_tail(out, *line);
  }
  return out.take();
}

template <typename Landmark>
void write_observations(ByteWriter& out, std::uint8_t kind, const std::vector<Landmark*>& landmarks,
                        std::uint64_t& count) {
  for (const Landmark* landmark : landmarks) {
    for (const auto& [keyframe, index] : landmark->observations()) {
      out.u8(kind);
      out.u64(landmark->id());
      out.u64(keyframe->id());
      out.u32(static_cast<std::uint32_t>(index));
      ++count;
    }
  }
}

std::string observations_payload(const std::vector<MapPoint*>& points,
                                 const std::vector<MapLine*>& lines) {
  ByteWriter entries;
  std::uint64_t count = 0;
  write_observations(entries, 0, points, count);
  write_observations(entries, 1, lines, count);
  ByteWriter out(8 + entries.size());
  out.u64(count);
  out.raw(entries.bytes().data(), entries.size());
  return out.take();
}

std::string graph_payload(const std::vector<KeyFrame*>& keyframes) {
  // Only edges between keyframes that are written (a culled keyframe's edges are gone anyway).
  const std::set<const KeyFrame*> saved(keyframes.begin(), keyframes.end());
  ByteWriter out;
  for (const KeyFrame* keyframe : keyframes) {
    out.u64(keyframe->id());
    out.u64(saved.contains(keyframe->parent()) ? keyframe->parent()->id() : kNoKeyframeId);
    ByteWriter edges;
    std::uint32_t edge_count = 0;
    for (const auto& [other, weight] : keyframe->connections()) {
      if (saved.contains(other)) {
        edges.u64(other->id());
        edges.i32(weight);
        ++edge_count;
      }
    }
    out.u32(edge_count);
    out.raw(edges.bytes().data(), edges.size());
    std::vector<std::uint64_t> loops;
    for (const KeyFrame* other : keyframe->loop_edges()) {
      if (saved.contains(other)) {
        loops.push_back(other->id());
      }
    }
    out.u32(static_cast<std::uint32_t>(loops.size()));
    for (const std::uint64_t id : loops) {
      out.u64(id);
    }
  }
  return out.take();
}

}  // namespace

std::string encode_map(const Map& map, const MapIdentity& identity, std::uint64_t next_frame_id) {
  const std::vector<KeyFrame*> keyframes = map.keyframes();
  const std::vector<MapPoint*> points = map.points();
  const std::vector<MapLine*> lines = map.lines();

  ByteWriter vocabulary;
  vocabulary.raw(identity.vocabulary_sha256.data(), identity.vocabulary_sha256.size());
  vocabulary.u64(identity.vocabulary_words);
  ByteWriter counters;
  counters.u64(next_frame_id);
  counters.u64(map.next_keyframe_id());
  counters.u64(map.next_point_id());
  counters.u64(map.next_line_id());

  std::vector<MapSectionBytes> sections;
  sections.push_back({MapSection::camera, camera_payload(identity.rig)});
  sections.push_back({MapSection::vocabulary, vocabulary.take()});
  sections.push_back({MapSection::counters, counters.take()});
  sections.push_back({MapSection::keyframes, keyframes_payload(keyframes)});
  sections.push_back({MapSection::points, points_payload(points)});
  sections.push_back({MapSection::lines, lines_payload(lines)});
  sections.push_back({MapSection::observations, observations_payload(points, lines)});
  sections.push_back({MapSection::graph, graph_payload(keyframes)});
  return build_map_container(sections);
}

}  // namespace stillslam
