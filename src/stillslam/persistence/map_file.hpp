#pragma once
// `run --save-map` / `--load-map`: a map written to and read from a file (format in
// map_file_format.hpp and map_encoding.cpp), checked against the run's camera and vocabulary.
#include <filesystem>
#include <memory>

#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/persistence/map_decoding.hpp"
#include "stillslam/persistence/map_encoding.hpp"

namespace stillslam {

// The identity a map built by this run gets (and a loaded map must have): the rig, and the
// SHA-256 of the vocabulary's file bytes (Vocabulary::serialise).
[[nodiscard]] MapIdentity map_identity(const CameraRig& rig, const Vocabulary& vocabulary);

// Writes atomically (util/atomic_file); the caller holds the map's read lock. Throws
// stillslam::Error naming the file when it cannot be written.
void save_map_file(const std::filesystem::path& file, const Map& map, const MapIdentity& identity,
                   std::uint64_t next_frame_id);

// Reads and decodes the whole file (decode_map's checks); throws stillslam::Error naming the
// file and the problem. Nothing is handed over unless all of it is valid.
[[nodiscard]] DecodedMap load_map_file(const std::filesystem::path& file,
                                       const MapIdentity& expected,
                                       std::shared_ptr<const CameraRig> rig,
                                       const Vocabulary& vocabulary);

}  // namespace stillslam
