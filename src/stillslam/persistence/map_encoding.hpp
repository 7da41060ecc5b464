#pragma once
// A map as a map file's bytes (map_file_format.hpp has the container; map_encoding.cpp the
// payload of each section). Only the map's good keyframes and landmarks are written; ids are
// kept. The vocabulary is named by the SHA-256 of its file bytes; BoW vectors are not stored:
// they are recomputed from the descriptors on load (cheaper to store, and always the ones the
// vocabulary gives).
#include <cstdint>
#include <string>

#include "stillslam/map/camera_rig.hpp"
#include "stillslam/map/map.hpp"

namespace stillslam {

// What a map is valid for: the camera its features were measured with and the vocabulary.
struct MapIdentity {
  CameraRig rig;
  std::string vocabulary_sha256;  // 64 lower-case hex digits
  std::uint64_t vocabulary_words = 0;
};

// The caller holds the map's read lock. `next_frame_id`: the id the next tracked frame gets.
[[nodiscard]] std::string encode_map(const Map& map, const MapIdentity& identity,
                                     std::uint64_t next_frame_id);

}  // namespace stillslam
