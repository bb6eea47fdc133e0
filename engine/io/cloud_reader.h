/// @brief Reading PCD and PLY files (through PCL) into core::PointCloud, with validation and clear errors.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/io/cloud_file_info.h"

#include <filesystem>
#include <string>
#include <vector>

namespace pomeseg::io {

struct CloudReadOptions {
  ReadLimits limits;
  /// Keep points with NaN / infinite coordinates (organised sensor clouds have them where depth is
  /// missing). Off by default: they are dropped, counted and reported.
  bool keepNonFinite = false;
  /// Bytes per point the caller adds once the cloud is read (the GUI's view copies), counted against the memory
  /// ceiling with the read's own.
  std::uint64_t extraBytesPerPoint = 0;
};

/// A cloud read from a file, with what its header said and what the reader had to do.
struct LoadedCloud {
  core::PointCloud cloud;
  CloudFileInfo info;
  std::uint64_t nonFinitePoints = 0;  ///< points whose coordinates are NaN or infinite
  std::vector<std::string> warnings;  ///< one line each, e.g. dropped points, skipped fields
};

/// The extensions of the point cloud files pomeseg reads and writes (".pcd", ".ply"), as file dialogs list them.
[[nodiscard]] const std::vector<std::string>& cloudFileExtensions();

/// The format implied by the file name's extension (.pcd / .ply, any case). Throws InputError.
[[nodiscard]] CloudFormat formatFromPath(const std::filesystem::path& path);

/// The peak memory reading the file takes, from its header: PCL's copy of the data (twice, and the file, for
/// binary_compressed) and pomeseg's cloud (positions, colours, scalar fields). Within 5 % of the growth of the peak
/// resident memory measured between 5 M- and 20 M-point files (docs/reliability.md).
[[nodiscard]] std::uint64_t estimatedReadBytes(const CloudFileInfo& info);

/// Validates the header only (fast, reads at most the first MiB and the file size).
[[nodiscard]] CloudFileInfo readCloudHeader(const std::filesystem::path& path, const ReadLimits& limits = {});

/// Reads a whole PCD or PLY file. Throws core::InputError naming the file and what is wrong when
/// the file is missing, unreadable, truncated, malformed, or holds no point with finite coordinates, and before
/// reading any point data when estimatedReadBytes plus the process's resident memory is above the memory ceiling
/// (options.limits.maxMemoryBytes, else core::memoryCeiling()).
///
/// Threading: safe to call concurrently on different files.
[[nodiscard]] LoadedCloud readCloud(const std::filesystem::path& path, const CloudReadOptions& options = {});

}  // namespace pomeseg::io
