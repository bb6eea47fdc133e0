/// @brief Conversion between pcl::PCLPointCloud2 and core::PointCloud (io-internal: keeps PCL out of headers).
#pragma once

#include "engine/core/point_cloud.h"

#include <string>
#include <vector>

namespace pcl {
struct PCLPointCloud2;
}

namespace pomeseg::io::detail {

struct ConversionResult {
  core::PointCloud cloud;
  std::uint64_t nonFinite = 0;
  std::vector<std::string> warnings;
};

/// Copies coordinates, colour (rgb / rgba) and single-valued fields. Points with non-finite
/// coordinates are dropped unless `keepNonFinite`.
[[nodiscard]] ConversionResult fromPcl(const pcl::PCLPointCloud2& blob, bool keepNonFinite);

/// Builds a blob with float x y z, packed rgb (when present) and one float field per scalar field.
void toPcl(const core::PointCloud& cloud, pcl::PCLPointCloud2& blob);

}  // namespace pomeseg::io::detail
