#include "stillslam/util/byte_io.hpp"

#include <cstring>
#include <fstream>
#include <system_error>

#include "stillslam/util/error.hpp"

namespace stillslam {

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char byte : bytes) {
    hash ^= static_cast<std::uint8_t>(byte);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

void ByteReader::require(std::size_t size) const {
  if (size > remaining()) {
    throw Error(source_, "truncated " + what_ + ": " + std::to_string(size) +
                             " more bytes needed at offset " + std::to_string(offset_) + ", only " +
                             std::to_string(remaining()) + " left");
  }
}

void ByteReader::require_items(std::uint64_t count, std::size_t item_bytes,
                               const char* items) const {
  if (item_bytes > 0 && count > remaining() / item_bytes) {
    throw Error(source_, "corrupt " + what_ + ": " + std::to_string(count) + " " + items +
                             " announced at offset " + std::to_string(offset_) + ", but only " +
                             std::to_string(remaining()) + " bytes are left");
  }
}

void ByteReader::raw(void* data, std::size_t size) {
  require(size);
  if (size > 0) {
    std::memcpy(data, bytes_.data() + offset_, size);
  }
  offset_ += size;
}

std::string_view ByteReader::view(std::size_t size) {
  require(size);
  const std::string_view part = bytes_.substr(offset_, size);
  offset_ += size;
  return part;
}

std::uint64_t ByteReader::little_endian(int size) {
  require(static_cast<std::size_t>(size));
  std::uint64_t value = 0;
  for (int i = 0; i < size; ++i) {
    value |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(bytes_[offset_ + i])) << (8 * i);
  }
  offset_ += static_cast<std::size_t>(size);
  return value;
}

std::string read_file_bytes(const std::filesystem::path& file, const char* what) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw Error(file, std::string(what) + " does not exist or is not a regular file");
  }
  const auto size = std::filesystem::file_size(file, error);
  if (error) {
    throw Error(file, std::string("cannot read the ") + what + "'s size: " + error.message());
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw Error(file, std::string("cannot open the ") + what + " for reading");
  }
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) {
    throw Error(file, "read failed after " + std::to_string(in.gcount()) + " of " +
                          std::to_string(size) + " bytes");
  }
  return bytes;
}

}  // namespace stillslam
