#pragma once
// Explicit little-endian encoding for the binary files (vocabulary, map): every field is written
// byte by byte, never as a memcpy of a struct, so the files do not depend on padding or on the
// host's byte order. The reader checks every read against the end of the bytes and throws
// stillslam::Error naming the source, so a truncated or corrupt file cannot read out of bounds.
#include <bit>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace stillslam {

// FNV-1a, 64 bits: a fast checksum against accidental corruption (not against tampering).
[[nodiscard]] std::uint64_t fnv1a64(std::string_view bytes);

class ByteWriter {
 public:
  explicit ByteWriter(std::size_t capacity = 0) { bytes_.reserve(capacity); }
  void raw(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  void u8(std::uint8_t value) { bytes_.push_back(static_cast<char>(value)); }
  void u32(std::uint32_t value) { little_endian(value, 4); }
  void u64(std::uint64_t value) { little_endian(value, 8); }
  void i32(std::int32_t value) { u32(static_cast<std::uint32_t>(value)); }
  void f32(float value) { u32(std::bit_cast<std::uint32_t>(value)); }
  void f64(double value) { u64(std::bit_cast<std::uint64_t>(value)); }
  [[nodiscard]] std::string take() { return std::move(bytes_); }
  [[nodiscard]] const std::string& bytes() const { return bytes_; }
  [[nodiscard]] std::size_t size() const { return bytes_.size(); }

 private:
  void little_endian(std::uint64_t value, int size) {
    for (int i = 0; i < size; ++i) {
      bytes_.push_back(static_cast<char>((value >> (8 * i)) & 0xffU));
    }
  }
  std::string bytes_;
};

// Reads fields in order from `bytes` (which must outlive the reader). `source` and `what` name
// the file and the part being read in the error a read past the end throws.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::filesystem::path source, std::string what,
             std::size_t offset = 0)
      : bytes_(bytes), source_(std::move(source)), what_(std::move(what)), offset_(offset) {}

  void raw(void* data, std::size_t size);
  [[nodiscard]] std::string_view view(std::size_t size);
  std::uint8_t u8() { return static_cast<std::uint8_t>(little_endian(1)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(little_endian(4)); }
  std::uint64_t u64() { return little_endian(8); }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  float f32() { return std::bit_cast<float>(u32()); }
  double f64() { return std::bit_cast<double>(u64()); }

  [[nodiscard]] std::size_t offset() const { return offset_; }
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - offset_; }
  // Throws unless at least `count` items of `item_bytes` each can still be read: a corrupt
  // count is caught before anything is allocated for it.
  void require_items(std::uint64_t count, std::size_t item_bytes, const char* items) const;

 private:
  void require(std::size_t size) const;
  std::uint64_t little_endian(int size);

  std::string_view bytes_;
  std::filesystem::path source_;
  std::string what_;
  std::size_t offset_;
};

// The whole file's bytes; throws Error naming the file (`what`: "vocabulary", "map file", ...)
// when it is missing, not a regular file or cannot be read completely.
[[nodiscard]] std::string read_file_bytes(const std::filesystem::path& file, const char* what);

}  // namespace stillslam
