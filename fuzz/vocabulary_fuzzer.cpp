// The vocabulary file (vocabulary/*.bin) through Vocabulary::deserialise(), what load() runs on
// the file's bytes; a vocabulary that loads is also used once, to reach its derived tables.
// A mutated file almost never keeps a valid checksum, so each input is also tried with its last
// 8 bytes replaced by the right one: that reaches the tree checks behind the checksum.
#include "fuzz_input.hpp"
#include "stillslam/loop/vocabulary.hpp"

namespace {

// The file's checksum (vocabulary_file.cpp): FNV-1a 64 of every byte before the last 8.
void fix_checksum(std::string& bytes) {
  constexpr std::size_t kChecksumBytes = 8;
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i + kChecksumBytes < bytes.size(); ++i) {
    hash ^= static_cast<std::uint8_t>(bytes[i]);
    hash *= 0x100000001b3ULL;
  }
  for (std::size_t i = 0; i < kChecksumBytes; ++i) {  // little-endian
    bytes[bytes.size() - kChecksumBytes + i] = static_cast<char>(hash >> (8 * i));
  }
}

void parse_and_use(const std::string& bytes) {
  using namespace stillslam;
  fuzz::expect_error_or_success([&] {
    const Vocabulary vocabulary = Vocabulary::deserialise(bytes, "vocabulary.bin");
    cv::Mat descriptors(2, 32, CV_8UC1, cv::Scalar(0x5a));
    descriptors.row(1).setTo(cv::Scalar(0xff));
    (void)vocabulary.transform(descriptors, Vocabulary::kDefaultLevelsUp);
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(stillslam::fuzz::as_text(data, size));
  parse_and_use(bytes);
  if (bytes.size() >= 8) {
    fix_checksum(bytes);
    parse_and_use(bytes);
  }
  return 0;
}
