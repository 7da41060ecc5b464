// Randomly corrupted and truncated map files (fixed seeds, a few thousand variants): the loader
// either refuses them with a stillslam::Error naming the file or returns a map, and never
// crashes, hangs or throws anything else (the sanitizer build runs this under ASan and UBSan).
// Half the variants have their checksums made valid again after the corruption, so the
// decoder's own checks behind the checksums are reached; some of those load (a changed
// descriptor byte or keypoint response is still a valid map). A variant whose checksums were
// not made valid again must be refused whenever it differs from the file.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "persistence/synthetic_map.hpp"
#include "stillslam/persistence/map_decoding.hpp"
#include "stillslam/persistence/map_file_format.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr int kVariants = 3000;

std::string mutate(const std::string& bytes, std::mt19937_64& random) {
  std::string out = bytes;
  const auto position = [&] { return static_cast<std::size_t>(random() % out.size()); };
  switch (random() % 5) {
    case 0:  // flip a few bytes
      for (int i = 0, n = 1 + static_cast<int>(random() % 8); i < n; ++i) {
        out[position()] ^= static_cast<char>(1 + random() % 255);
      }
      break;
    case 1:  // truncate
      out.resize(position());
      break;
    case 2:  // a run of bytes set to one value (counts, ids and sizes become huge or zero)
    {
      const std::size_t start = position();
      const std::size_t length = std::min<std::size_t>(1 + random() % 16, out.size() - start);
      const char value = random() % 2 == 0 ? '\xff' : '\0';
      out.replace(start, length, length, value);
      break;
    }
    case 3:  // insert bytes
      out.insert(position(), std::string(1 + random() % 12, static_cast<char>(random())));
      break;
    default:  // erase bytes
    {
      const std::size_t start = position();
      out.erase(start, std::min<std::size_t>(1 + random() % 12, out.size() - start));
      break;
    }
  }
  return out;
}

TEST(MapFileFuzz, CorruptFilesGiveAnErrorOrAMapNeverACrash) {
  const auto rig = test::synthetic_rig();
  const Vocabulary vocabulary = test::synthetic_vocabulary();
  Map map;
  test::build_synthetic_map(map, rig, vocabulary);
  const MapIdentity identity = test::synthetic_identity(*rig, vocabulary);
  const std::string valid = encode_map(map, identity, 100);

  std::mt19937_64 random(20261217);
  int refused = 0;
  int loaded = 0;
  for (int variant = 0; variant < kVariants; ++variant) {
    std::string bytes = mutate(valid, random);
    const bool resealed = variant % 2 == 1;
    if (resealed) {
      bytes = reseal_map_container(bytes);
    }
    try {
      DecodedMap decoded = decode_map(bytes, "fuzzed.map", identity, rig, vocabulary);
      Map adopted;
      adopted.adopt(std::move(decoded.contents));
      ++loaded;
      // Without fresh checksums any change must be caught (by a checksum or the sizes).
      EXPECT_TRUE(resealed || bytes == valid) << "variant " << variant << " loaded";
    } catch (const Error& error) {
      EXPECT_NE(std::string(error.what()).find("fuzzed.map: "), std::string::npos) << error.what();
      ++refused;
    }
  }
  EXPECT_EQ(refused + loaded, kVariants);
  std::cout << "refused " << refused << ", loaded " << loaded << " of " << kVariants << "\n";
}

}  // namespace
}  // namespace stillslam
