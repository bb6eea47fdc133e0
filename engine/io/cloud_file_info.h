/// @brief CloudFileInfo: what a PCD or PLY header says (format, encoding, fields, point count).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::io {

enum class CloudFormat { Pcd, Ply };

/// Name of the format as users write it ("pcd", "ply").
[[nodiscard]] const char* formatName(CloudFormat format);

/// One per-point field of a cloud file. `type` is 'F' (float), 'U' (unsigned) or 'I' (signed),
/// `size` its byte size, `count` the number of values per point.
struct FieldInfo {
  std::string name;
  char type = 'F';
  std::uint32_t size = 4;
  std::uint32_t count = 1;
  friend bool operator==(const FieldInfo&, const FieldInfo&) = default;
};

/// What a header declares, after validation against the file's size.
struct CloudFileInfo {
  std::filesystem::path path;
  CloudFormat format = CloudFormat::Pcd;
  std::string encoding;  ///< "ascii", "binary", "binary_compressed", "binary_little_endian", ...
  std::uint64_t width = 0;
  std::uint64_t height = 1;
  std::uint64_t points = 0;
  std::vector<FieldInfo> fields;
  std::uint64_t fileSize = 0;
  std::uint64_t dataOffset = 0;              ///< byte offset of the point data in the file
  std::uint64_t headerLines = 0;             ///< lines before the data (to name data lines in messages)
  std::uint64_t asciiLinesBeforePoints = 0;  ///< ascii PLY: lines of elements stored before `vertex`

  [[nodiscard]] bool hasField(const std::string& name) const;
  /// Bytes one point takes in a binary body (sum of size * count).
  [[nodiscard]] std::uint64_t pointStep() const;
};

/// Limits that keep a hostile or broken header from exhausting memory.
struct ReadLimits {
  std::uint64_t maxPoints = 200'000'000;  ///< ~3 GiB of xyz; raise for huge registered maps
  std::uint32_t maxFields = 4096;         ///< values per point (sum of counts)
  /// Bytes reading a whole cloud may take (estimatedReadBytes); nullopt: core::memoryCeiling(), 0: no ceiling.
  std::optional<std::uint64_t> maxMemoryBytes;
};

}  // namespace pomeseg::io
