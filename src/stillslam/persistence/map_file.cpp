#include "stillslam/persistence/map_file.hpp"

#include "stillslam/semantics/sha256.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/byte_io.hpp"

namespace stillslam {

MapIdentity map_identity(const CameraRig& rig, const Vocabulary& vocabulary) {
  MapIdentity identity;
  identity.rig = rig;
  identity.vocabulary_sha256 = sha256_hex(vocabulary.serialise());
  identity.vocabulary_words = vocabulary.word_count();
  return identity;
}

void save_map_file(const std::filesystem::path& file, const Map& map, const MapIdentity& identity,
                   std::uint64_t next_frame_id) {
  write_file_atomically(file, encode_map(map, identity, next_frame_id));
}

DecodedMap load_map_file(const std::filesystem::path& file, const MapIdentity& expected,
                         std::shared_ptr<const CameraRig> rig, const Vocabulary& vocabulary) {
  return decode_map(read_file_bytes(file, "map file"), file, expected, std::move(rig), vocabulary);
}

}  // namespace stillslam
