#include "engine/io/cloud_reader.h"

#include "engine/core/error.h"
#include "engine/core/memory_ceiling.h"
#include "engine/io/ascii_body_check.h"
#include "engine/io/pcd_header.h"
#include "engine/io/pcl_cloud_conversion.h"
#include "engine/io/pcl_silence.h"
#include "engine/io/ply_header.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cctype>

namespace pomeseg::io {

const std::vector<std::string>& cloudFileExtensions() {
  static const std::vector<std::string> extensions{".pcd", ".ply"};
  return extensions;
}

CloudFormat formatFromPath(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".pcd") {
    return CloudFormat::Pcd;
  }
  if (ext == ".ply") {
    return CloudFormat::Ply;
  }
  throw core::InputError(path.string(), "unknown point cloud format '" + ext + "' (expected .pcd or .ply)");
}

CloudFileInfo readCloudHeader(const std::filesystem::path& path, const ReadLimits& limits) {
  return formatFromPath(path) == CloudFormat::Pcd ? readPcdHeader(path, limits) : readPlyHeader(path, limits);
}

std::uint64_t estimatedReadBytes(const CloudFileInfo& info) {
  const std::uint64_t n = info.points;
  std::uint64_t pcl = n * info.pointStep();
  if (info.encoding == "binary_compressed") {
    pcl = 2 * pcl + info.fileSize;  // the compressed bytes, their decompressed copy and the unpacked blob
  }
  std::uint64_t ours = n * sizeof(float) * 3;
  for (const auto& f : info.fields) {
    if (f.name == "rgb" || f.name == "rgba") {
      ours += n * 3;
    } else if (f.name != "x" && f.name != "y" && f.name != "z" && f.name != "_" && f.count == 1) {
      ours += n * sizeof(float);
    }
  }
  return pcl + ours;
}

namespace {

void refuseAboveMemoryCeiling(const CloudFileInfo& info, const ReadLimits& limits, std::uint64_t extraBytesPerPoint) {
  core::refuseAboveMemoryCeiling(estimatedReadBytes(info) + info.points * extraBytesPerPoint, info.path.string(),
                                 "reading its " + std::to_string(info.points) + " points",
                                 limits.maxMemoryBytes
                                     ? core::MemoryCeiling{*limits.maxMemoryBytes, "the reader's limit"}
                                     : core::memoryCeiling());
}

}  // namespace

LoadedCloud readCloud(const std::filesystem::path& path, const CloudReadOptions& options) {
  detail::silencePclConsole();
  LoadedCloud loaded;
  loaded.info = readCloudHeader(path, options.limits);
  refuseAboveMemoryCeiling(loaded.info, options.limits, options.extraBytesPerPoint);
  if (loaded.info.encoding == "ascii") {
    detail::checkAsciiBody(loaded.info);
  }

  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int status = -1;
  try {
    if (loaded.info.format == CloudFormat::Pcd) {
      int version = 0;
      pcl::PCDReader reader;
      status = reader.read(path.string(), blob, origin, orientation, version);
    } else {
      int version = 0;
      pcl::PLYReader reader;
      status = reader.read(path.string(), blob, origin, orientation, version);
    }
  } catch (const std::bad_alloc&) {
    throw core::InputError(path.string(),
                           "not enough memory to read " + std::to_string(loaded.info.points) + " points");
  } catch (const std::exception& e) {
    throw core::InputError(path.string(),
                           std::string("malformed ") + formatName(loaded.info.format) + " data: " + e.what());
  }
  if (status < 0) {
    throw core::InputError(path.string(), std::string("malformed ") + formatName(loaded.info.format) +
                                              " data (bad values or fewer points than the header declares)");
  }
  if (static_cast<std::uint64_t>(blob.width) * blob.height != loaded.info.points) {
    throw core::InputError(path.string(), "the data holds " + std::to_string(std::uint64_t{blob.width} * blob.height) +
                                              " points, the header declares " + std::to_string(loaded.info.points));
  }

  detail::ConversionResult converted;
  try {
    converted = detail::fromPcl(blob, options.keepNonFinite);
  } catch (const std::exception& e) {
    throw core::InputError(path.string(), e.what());
  }
  loaded.cloud = std::move(converted.cloud);
  loaded.nonFinitePoints = converted.nonFinite;
  loaded.warnings = std::move(converted.warnings);

  if (loaded.info.points == 0) {
    throw core::InputError(path.string(), "contains no points");
  }
  if (loaded.nonFinitePoints == loaded.info.points) {
    throw core::InputError(path.string(), "has no point with finite coordinates (all " +
                                              std::to_string(loaded.info.points) + " are NaN or infinite)");
  }
  return loaded;
}

}  // namespace pomeseg::io
