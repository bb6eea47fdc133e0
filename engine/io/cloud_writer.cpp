#include "engine/io/cloud_writer.h"

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/pcd_header.h"
#include "engine/io/pcl_cloud_conversion.h"
#include "engine/io/pcl_silence.h"
#include "engine/io/ply_header.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <limits>

namespace pomeseg::io {

void writeCloud(const std::filesystem::path& path, const core::PointCloud& cloud, CloudEncoding encoding) {
  detail::silencePclConsole();
  if (!cloud.valid()) {
    throw core::InputError(path.string(), "refusing to write an inconsistent cloud (channel sizes differ)");
  }
  const CloudFormat format = formatFromPath(path);
  pcl::PCLPointCloud2 blob;
  detail::toPcl(cloud, blob);
  const Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  const Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();

  replaceFileAtomically(path, [&](const std::filesystem::path& tmp) {
    int status = 0;
    if (format == CloudFormat::Pcd) {
      pcl::PCDWriter writer;
      status = encoding == CloudEncoding::BinaryCompressed
                   ? writer.writeBinaryCompressed(tmp.string(), blob, origin, orientation)
               : encoding == CloudEncoding::Binary ? writer.writeBinary(tmp.string(), blob, origin, orientation)
                                                   : writer.writeASCII(tmp.string(), blob, origin, orientation, 8);
    } else {
      pcl::PLYWriter writer;
      status = writer.write(tmp.string(), blob, origin, orientation, encoding != CloudEncoding::Ascii, false);
    }
    if (status < 0) {
      throw core::InputError(path.string(), "cannot write the file (disk full or no permission?)");
    }
    // PCL's writers do not report every failed write (PLY's ignores a full disk or the file-size limit): the file
    // replaces the previous one only once its header reads back and its size holds every point.
    try {
      const ReadLimits unlimited{.maxPoints = std::numeric_limits<std::uint64_t>::max(),
                                 .maxFields = std::numeric_limits<std::uint32_t>::max(),
                                 .maxMemoryBytes = 0};
      const CloudFileInfo written =
          format == CloudFormat::Pcd ? readPcdHeader(tmp, unlimited) : readPlyHeader(tmp, unlimited);
      if (written.points == cloud.size()) {
        return;
      }
    } catch (const core::InputError&) {  // a torn header or a body shorter than its points
    }
    throw core::InputError(path.string(), "cannot write the file (disk full or file too large?)");
  });
}

}  // namespace pomeseg::io
