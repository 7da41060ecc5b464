#include "stillslam/persistence/map_file_format.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "stillslam/util/byte_io.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {
constexpr std::size_t kFixedHeaderBytes = 16;
constexpr std::size_t kTableEntryBytes = 20;
constexpr std::size_t kChecksumBytes = 8;

struct TableEntry {
  std::uint32_t kind = 0;
  std::uint64_t size = 0;
  std::uint64_t checksum = 0;
};
}  // namespace

std::string_view section_name(MapSection section) {
  switch (section) {
    case MapSection::camera:
      return "camera";
    case MapSection::vocabulary:
      return "vocabulary";
    case MapSection::counters:
      return "counters";
    case MapSection::keyframes:
      return "keyframes";
    case MapSection::points:
      return "points";
    case MapSection::lines:
      return "lines";
    case MapSection::observations:
      return "observations";
    case MapSection::graph:
      return "graph";
  }
  return "unknown";
}

std::string build_map_container(const std::vector<MapSectionBytes>& sections) {
  std::size_t total = kFixedHeaderBytes + sections.size() * kTableEntryBytes + kChecksumBytes;
  for (const auto& section : sections) {
    total += section.payload.size();
  }
  ByteWriter out(total);
  out.raw(kMapFileMagic.data(), kMapFileMagic.size());
  out.u32(kMapFileVersion);
  out.u32(static_cast<std::uint32_t>(sections.size()));
  for (const auto& section : sections) {
    out.u32(static_cast<std::uint32_t>(section.kind));
    out.u64(section.payload.size());
    out.u64(fnv1a64(section.payload));
  }
  out.u64(fnv1a64(out.bytes()));
  for (const auto& section : sections) {
    out.raw(section.payload.data(), section.payload.size());
  }
  return out.take();
}

std::vector<std::string_view> parse_map_container(std::string_view bytes,
                                                  const std::filesystem::path& source) {
  if (bytes.size() < kMapFileMagic.size() ||
      bytes.substr(0, kMapFileMagic.size()) !=
          std::string_view(kMapFileMagic.data(), kMapFileMagic.size())) {
    throw Error(source, "not a stillslam map file (wrong magic; expected \"STLMAP\")");
  }
  ByteReader header(bytes, source, "map file header", kMapFileMagic.size());
  const std::uint32_t version = header.u32();
  if (version != kMapFileVersion) {
    throw Error(source, fmt::format("map file format version {}; this build reads version {}",
                                    version, kMapFileVersion));
  }
  const std::uint32_t count = header.u32();
  if (count != kMapSections.size()) {
    throw Error(source, fmt::format("corrupt map file: {} sections in the table, version {} has {}",
                                    count, kMapFileVersion, kMapSections.size()));
  }
  std::vector<TableEntry> table(count);
  for (TableEntry& entry : table) {
    entry.kind = header.u32();
    entry.size = header.u64();
    entry.checksum = header.u64();
  }
  const std::size_t header_end = header.offset();
  if (header.u64() != fnv1a64(bytes.substr(0, header_end))) {
    throw Error(source, "corrupt map file: the header's checksum does not match");
  }
  std::uint64_t payload_bytes = 0;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const MapSection expected = kMapSections[i];
    if (table[i].kind != static_cast<std::uint32_t>(expected)) {
      throw Error(
          source,
          fmt::format("corrupt map file: section {} is of kind {}, expected {} ({})", i,
                      table[i].kind, static_cast<std::uint32_t>(expected), section_name(expected)));
    }
    if (table[i].size > bytes.size()) {
      throw Error(source, fmt::format("truncated map file: the {} section announces {} bytes, "
                                      "the file has {}",
                                      section_name(expected), table[i].size, bytes.size()));
    }
    payload_bytes += table[i].size;
  }
  const std::size_t body = bytes.size() - header.offset();
  if (payload_bytes > body) {
    throw Error(source,
                fmt::format("truncated map file: {} bytes of sections announced, {} present",
                            payload_bytes, body));
  }
  if (payload_bytes < body) {
    throw Error(source, fmt::format("corrupt map file: {} unexpected bytes after the last section",
                                    body - payload_bytes));
  }
  std::vector<std::string_view> payloads;
  std::size_t offset = header.offset();
  for (const TableEntry& entry : table) {
    const std::string_view payload = bytes.substr(offset, entry.size);
    if (fnv1a64(payload) != entry.checksum) {
      throw Error(source, fmt::format("corrupt map file: the {} section's checksum does not match",
                                      section_name(static_cast<MapSection>(entry.kind))));
    }
    payloads.push_back(payload);
    offset += entry.size;
  }
  return payloads;
}

std::string reseal_map_container(const std::string& bytes) {
  std::size_t offset = kFixedHeaderBytes + kMapSections.size() * kTableEntryBytes + kChecksumBytes;
  if (bytes.size() < offset) {
    return bytes;
  }
  ByteReader table(bytes, "", "map file header", kFixedHeaderBytes);
  std::vector<MapSectionBytes> sections;
  for (const MapSection kind : kMapSections) {
    static_cast<void>(table.u32());
    const std::uint64_t size = std::min<std::uint64_t>(table.u64(), bytes.size() - offset);
    static_cast<void>(table.u64());
    sections.push_back({kind, bytes.substr(offset, size)});
    offset += size;
  }
  return build_map_container(sections);
}

}  // namespace stillslam
