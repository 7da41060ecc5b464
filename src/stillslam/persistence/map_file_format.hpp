#pragma once
// The map file's container, format version 2: a header with a section table, then the
// sections' payloads back to back. Every number is little-endian (util/byte_io.hpp).
//
//   offset  size          field
//   0       8             magic "STLMAP\0\0"
//   8       4   u32       format version (2)
//   12      4   u32       section count S
//   16      20 per entry  u32 section kind, u64 payload bytes, u64 FNV-1a 64 of the payload
//   16+20S  8   u64       FNV-1a 64 of every header byte before it
//   ...                   the payloads, in table order; the file ends with the last one
//
// Version 2 has exactly the sections of SectionKind, each once, in that order; what each
// payload holds is in map_encoding.cpp. A reader rejects another magic or version, a table that
// does not add up to the file's size, and any checksum mismatch before it decodes a payload.
#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace stillslam {

inline constexpr std::array<char, 8> kMapFileMagic = {'S', 'T', 'L', 'M', 'A', 'P', '\0', '\0'};
// Version 2: line descriptors are stillslam's own LBD (features/lbd_descriptor); version 1
// held OpenCV BinaryDescriptor bytes, which the new descriptor cannot be matched against, so a
// version-1 file is refused rather than relocalised against with garbage line matches.
inline constexpr std::uint32_t kMapFileVersion = 2;
// The id written where a keyframe reference is empty (e.g. the spanning tree's root parent).
inline constexpr std::uint64_t kNoKeyframeId = std::numeric_limits<std::uint64_t>::max();

enum class MapSection : std::uint32_t {
  camera = 1,        // the sensor and its calibration
  vocabulary = 2,    // identity of the vocabulary the BoW vectors come from
  counters = 3,      // the next frame, keyframe, point and line ids
  keyframes = 4,     // poses and features
  points = 5,        // point landmarks
  lines = 6,         // line landmarks (Plücker line and endpoints)
  observations = 7,  // which keyframe feature sees which landmark
  graph = 8,         // covisibility weights, spanning tree, loop edges
};
inline constexpr std::array<MapSection, 8> kMapSections = {
    MapSection::camera, MapSection::vocabulary, MapSection::counters,     MapSection::keyframes,
    MapSection::points, MapSection::lines,      MapSection::observations, MapSection::graph};

[[nodiscard]] std::string_view section_name(MapSection section);

struct MapSectionBytes {
  MapSection kind = MapSection::camera;
  std::string payload;
};

// Header and payloads of `sections` (kMapSections' order is the caller's).
[[nodiscard]] std::string build_map_container(const std::vector<MapSectionBytes>& sections);

// The payloads of a map file's bytes, in kMapSections' order, views into `bytes`. Throws
// stillslam::Error naming `source` and the problem (not a map file, another version, truncated,
// trailing bytes, a missing, unknown or repeated section, a checksum mismatch).
[[nodiscard]] std::vector<std::string_view> parse_map_container(
    std::string_view bytes, const std::filesystem::path& source);

// `bytes` rebuilt from its section table's sizes (cut to what the file holds) with every
// checksum recomputed; unchanged when shorter than the header. For tests and fuzzing: a payload
// corrupted behind valid checksums reaches the decoder's own checks.
[[nodiscard]] std::string reseal_map_container(const std::string& bytes);

}  // namespace stillslam
