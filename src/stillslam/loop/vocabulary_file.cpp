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
#include <stdexcept>
#include <string>

#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/byte_io.hpp"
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
  out.u64(fnv1a64(out.bytes()));
  return out.take();
}

Vocabulary Vocabulary::deserialise(const std::string& bytes, const std::filesystem::path& source) {
  if (bytes.size() < kHeaderBytes + kChecksumBytes) {
    throw Error(source, "not a stillslam vocabulary: " + std::to_string(bytes.size()) +
                            " bytes, shorter than the " +
                            std::to_string(kHeaderBytes + kChecksumBytes) + "-byte header");
  }
  ByteReader in(bytes, source, "vocabulary");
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
  if (ByteReader(bytes, source, "vocabulary", checked).u64() !=
      fnv1a64(std::string_view(bytes).substr(0, checked))) {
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
  return deserialise(read_file_bytes(file, "vocabulary file"), file);
}

}  // namespace stillslam
