#pragma once
// A map file's bytes back into keyframes and landmarks (the inverse of map_encoding.hpp). The
// whole file is checked and decoded into new objects before anything is handed over, so a bad
// file leaves the caller's map as it was.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string_view>

#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/map/map.hpp"
#include "stillslam/persistence/map_encoding.hpp"

namespace stillslam {

struct DecodedMap {
  MapContents contents;
  std::uint64_t next_frame_id = 0;
};

// `expected`: the run's camera and vocabulary; the map must have been built with the same ones.
// The keyframes share `rig` (which must equal expected.rig) and get their BoW vectors from
// `vocabulary`. Throws stillslam::Error naming `source` and the problem: the container's errors
// (map_file_format.hpp), another camera or vocabulary, a truncated section, trailing bytes in a
// section, and corrupt content (a count that cannot fit, ids out of order or unknown, a feature
// index out of range, a value that is not finite, an octave outside the pyramid).
[[nodiscard]] DecodedMap decode_map(std::string_view bytes, const std::filesystem::path& source,
                                    const MapIdentity& expected,
                                    std::shared_ptr<const CameraRig> rig,
                                    const Vocabulary& vocabulary);

}  // namespace stillslam
