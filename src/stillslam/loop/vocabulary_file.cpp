// The vocabulary file, version 1. Every number is little-endian; descriptors are their 32 bytes
// as the extractor wrote them.
//
//   offset  size            field
//   0       8               magic "STLVOCAB"
//   8       4   u32         format version (1)
//   12      4   u32         descriptor bytes (32)
//   16      4   u32         branching factor k
//   20      4   u32         depth L
//   24      4   u32         weighting (1 = TF-IDF)
//   28      4   u32         scoring (1 = L1)
//   32      8   u64         training images N (the IDF's document count)
//   40      4   u32         node count
//   44      4   u32         word count
//   48      36 per node     u32 child count, 32-byte centre (breadth-first order, root first)
//   ...     8 per word      f64 IDF weight (words are the leaves in node order)
//   end-8   8   u64         FNV-1a 64 checksum of every byte before it
//
// The tree layout (see VocabularyTree) makes the child counts enough to rebuild the links.
#include <array>
#include <bit>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr std::array<char, 8> kMagic = {'S', 'T', 'L', 'V', 'O', 'C', 'A', 'B'};
constexpr std::uint32_t kFormatVersion = 1;
constexpr std::uint32_t kWeightingTfIdf = 1;
constexpr std::uint32_t kScoringL1 = 1;
constexpr std::size_t kHeaderBytes = 48;
constexpr std::size_t kNodeBytes = 4 + kBinaryDescriptorBytes;
constexpr std::size_t kWordBytes = 8;
constexpr std::size_t kChecksumBytes = 8;

std::uint64_t fnv1a64(const char* data, std::size_t size) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= static_cast<std::uint8_t>(data[i]);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

class ByteWriter {
 public:
  explicit ByteWriter(std::size_t capacity) { bytes_.reserve(capacity); }
  void raw(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  void u32(std::uint32_t value) { little_endian(value, 4); }
  void u64(std::uint64_t value) { little_endian(value, 8); }
  void f64(double value) { u64(std::bit_cast<std::uint64_t>(value)); }
  std::string take() { return std::move(bytes_); }
  [[nodiscard]] const std::string& bytes() const { return bytes_; }

 private:
  void little_endian(std::uint64_t value, int size) {
    for (int i = 0; i < size; ++i) {
      bytes_.push_back(static_cast<char>((value >> (8 * i)) & 0xffU));
    }
  }
  std::string bytes_;
};

// Reads fields in order; the caller has already checked that the bytes are long enough.
class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes, std::size_t offset = 0)
      : bytes_(bytes), offset_(offset) {}
  void raw(void* data, std::size_t size) {
    std::memcpy(data, bytes_.data() + offset_, size);
    offset_ += size;
  }
  std::uint32_t u32() { return static_cast<std::uint32_t>(little_endian(4)); }
  std::uint64_t u64() { return little_endian(8); }
  double f64() { return std::bit_cast<double>(u64()); }

 private:
  std::uint64_t little_endian(int size) {
    std::uint64_t value = 0;
    for (int i = 0; i < size; ++i) {
      value |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(bytes_[offset_ + i]))
               << (8 * i);
    }
    offset_ += static_cast<std::size_t>(size);
    return value;
  }
  const std::string& bytes_;
  std::size_t offset_;
};

void expect_field(const std::filesystem::path& source, const char* field, std::uint32_t value,
                  std::uint32_t expected) {
  if (value != expected) {
    throw Error(source, std::string("unsupported vocabulary ") + field + " " +
                            std::to_string(value) + " (this build reads " +
                            std::to_string(expected) + ")");
  }
}

}  // namespace

std::string Vocabulary::serialise() const {
  const std::size_t size =
      kHeaderBytes + node_count() * kNodeBytes + word_count() * kWordBytes + kChecksumBytes;
  ByteWriter out(size);
  out.raw(kMagic.data(), kMagic.size());
  out.u32(kFormatVersion);
  out.u32(kBinaryDescriptorBytes);
  out.u32(static_cast<std::uint32_t>(tree_.branching));
  out.u32(static_cast<std::uint32_t>(tree_.depth));
  out.u32(kWeightingTfIdf);
  out.u32(kScoringL1);
  out.u64(training_image_count_);
  out.u32(static_cast<std::uint32_t>(node_count()));
  out.u32(static_cast<std::uint32_t>(word_count()));
  std::array<std::uint8_t, kBinaryDescriptorBytes> centre{};
  for (std::size_t node = 0; node < node_count(); ++node) {
    out.u32(tree_.child_counts[node]);
    tree_.centres[node].to_bytes(centre.data());
    out.raw(centre.data(), centre.size());
  }
  for (const double weight : word_weights_) {
    out.f64(weight);
  }
  out.u64(fnv1a64(out.bytes().data(), out.bytes().size()));
  return out.take();
}

Vocabulary Vocabulary::deserialise(const std::string& bytes, const std::filesystem::path& source) {
  if (bytes.size() < kHeaderBytes + kChecksumBytes) {
    throw Error(source, "not a stillslam vocabulary: " + std::to_string(bytes.size()) +
                            " bytes, shorter than the " +
                            std::to_string(kHeaderBytes + kChecksumBytes) + "-byte header");
  }
  ByteReader in(bytes);
  std::array<char, 8> magic{};
  in.raw(magic.data(), magic.size());
  if (magic != kMagic) {
    throw Error(source, "not a stillslam vocabulary (wrong magic; expected \"STLVOCAB\")");
  }
  expect_field(source, "format version", in.u32(), kFormatVersion);
  expect_field(source, "descriptor size", in.u32(), kBinaryDescriptorBytes);
  VocabularyTree tree;
  tree.branching = static_cast<int>(in.u32());
  tree.depth = static_cast<int>(in.u32());
  expect_field(source, "weighting", in.u32(), kWeightingTfIdf);
  expect_field(source, "scoring", in.u32(), kScoringL1);
  const std::uint64_t training_images = in.u64();
  const std::uint64_t nodes = in.u32();
  const std::uint64_t words = in.u32();
  // Sizes are checked before anything is allocated, so a corrupt count cannot ask for gigabytes.
  const std::uint64_t expected =
      kHeaderBytes + nodes * kNodeBytes + words * kWordBytes + kChecksumBytes;
  if (bytes.size() < expected) {
    throw Error(source, "truncated vocabulary: " + std::to_string(bytes.size()) +
                            " bytes, the header announces " + std::to_string(nodes) +
                            " nodes and " + std::to_string(words) + " words (" +
                            std::to_string(expected) + " bytes)");
  }
  if (bytes.size() > expected) {
    throw Error(source, "corrupt vocabulary: " + std::to_string(bytes.size() - expected) +
                            " unexpected bytes after the last word");
  }
  const std::size_t checked = bytes.size() - kChecksumBytes;
  if (ByteReader(bytes, checked).u64() != fnv1a64(bytes.data(), checked)) {
    throw Error(source, "corrupt vocabulary: checksum mismatch");
  }
  tree.centres.resize(nodes);
  tree.child_counts.resize(nodes);
  std::array<std::uint8_t, kBinaryDescriptorBytes> centre{};
  for (std::size_t node = 0; node < nodes; ++node) {
    tree.child_counts[node] = in.u32();
    in.raw(centre.data(), centre.size());
    tree.centres[node] = BinaryDescriptor::from_bytes(centre.data());
  }
  std::vector<double> weights(words);
  for (auto& weight : weights) {
    weight = in.f64();
  }
  try {
    Vocabulary vocabulary(std::move(tree), std::move(weights), training_images);
    return vocabulary;
  } catch (const std::invalid_argument& problem) {
    throw Error(source, problem.what());
  }
}

void Vocabulary::save(const std::filesystem::path& file) const {
  write_file_atomically(file, serialise());
}

Vocabulary Vocabulary::load(const std::filesystem::path& file) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw Error(file, "vocabulary file does not exist or is not a regular file");
  }
  const auto size = std::filesystem::file_size(file, error);
  if (error) {
    throw Error(file, "cannot read the vocabulary's size: " + error.message());
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw Error(file, "cannot open the vocabulary for reading");
  }
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) {
    throw Error(file, "read failed after " + std::to_string(in.gcount()) + " of " +
                          std::to_string(size) + " bytes");
  }
  return deserialise(bytes, file);
}

}  // namespace stillslam
