// The map file (run --load-map) through decode_map(), what load_map_file() runs on the file's
// bytes, against the camera and vocabulary the seed map (fuzz/corpus/map_file/) was written
// with; a map that decodes is also handed to a Map. A mutated file almost never keeps valid
// checksums, so each input is also tried with its sections' checksums made right again: that
// reaches the decoder's checks behind them.
#include <algorithm>

#include "fuzz_input.hpp"
#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/persistence/map_decoding.hpp"
#include "stillslam/persistence/map_file.hpp"
#include "stillslam/persistence/map_file_format.hpp"

namespace {
using namespace stillslam;

// The seed's rig (tests/persistence/synthetic_map.hpp) and vocabulary.
struct Expected {
  std::shared_ptr<const CameraRig> rig;
  Vocabulary vocabulary;
  MapIdentity identity;
};

const Expected& expected() {
  static const Expected value = [] {
    auto rig = std::make_shared<CameraRig>();
    rig->camera = PinholeCamera(525.0, 525.0, 319.5, 239.5, 640, 480, {0.01, -0.02, 0.0, 0.0, 0.0});
    rig->bf = 40.0;
    Vocabulary vocabulary = Vocabulary::load(STILLSLAM_FUZZ_CORPUS "/vocabulary/k3_l2.bin");
    MapIdentity identity = map_identity(*rig, vocabulary);
    return Expected{rig, std::move(vocabulary), std::move(identity)};
  }();
  return value;
}

void decode_and_adopt(const std::string& bytes) {
  const Expected& e = expected();
  fuzz::expect_error_or_success([&] {
    DecodedMap decoded = decode_map(bytes, "fuzzed.map", e.identity, e.rig, e.vocabulary);
    Map map;
    map.adopt(std::move(decoded.contents));
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(stillslam::fuzz::as_text(data, size));
  decode_and_adopt(bytes);
  decode_and_adopt(reseal_map_container(bytes));
  return 0;
}
