#include "engine/annotation/region_fill.h"

#include "engine/perception/point_search.h"
#include "engine/perception/supervoxels.h"

#include <cmath>

namespace pomeseg::annotation {

std::optional<std::vector<std::int32_t>> partsField(const core::PointCloud& cloud) {
  const core::ScalarField* part = cloud.field("part");
  if (part == nullptr || part->values.size() != cloud.size()) {
    return std::nullopt;
  }
  std::vector<std::int32_t> out(cloud.size(), -1);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float v = part->values[i];
    out[i] = std::isfinite(v) && v >= 0.0F ? static_cast<std::int32_t>(std::lround(v)) : -1;
  }
  return out;
}

std::vector<std::int32_t> supervoxelsOf(const core::PointCloud& cloud) {
  return perception::extractSupervoxels(cloud, perception::SupervoxelOptions{}).pointPart;
}

std::vector<std::uint32_t> partRegion(const std::vector<std::int32_t>& pointPart, std::uint32_t seed) {
  if (seed >= pointPart.size()) {
    return {};
  }
  const std::int32_t part = pointPart[seed];
  if (part < 0) {
    return {seed};
  }
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < pointPart.size(); ++i) {
    if (pointPart[i] == part) {
      out.push_back(static_cast<std::uint32_t>(i));
    }
  }
  return out;
}

RegionFiller::RegionFiller(const core::PointCloud& cloud)
    : points_(cloud.points), search_(std::make_unique<perception::PointSearch>(cloud.points)) {}

RegionFiller::~RegionFiller() = default;

std::vector<std::uint32_t> RegionFiller::fill(std::uint32_t seed, const core::PointLabels& labels,
                                              const RegionFillOptions& options) const {
  if (seed >= points_.size() || !points_[seed].allFinite()) {
    return {};
  }
  const bool restrict = options.sameLabel && labels.size() == points_.size();
  const auto sameLabel = [&](std::uint32_t i) {
    return !restrict || (labels.classes[i] == labels.classes[seed] && labels.instances[i] == labels.instances[seed]);
  };
  std::vector<char> reached(points_.size(), 0);
  std::vector<std::uint32_t> frontier{seed};
  std::vector<std::uint32_t> region{seed};
  reached[seed] = 1;
  std::vector<std::uint32_t> near;
  while (!frontier.empty() && region.size() < options.maxPoints) {
    const std::uint32_t p = frontier.back();
    frontier.pop_back();
    search_->withinRadius(points_[p], options.radius, near);
    for (const std::uint32_t q : near) {
      if (reached[q] == 0 && sameLabel(q)) {
        reached[q] = 1;
        region.push_back(q);
        frontier.push_back(q);
      }
    }
  }
  std::vector<std::uint32_t> out;
  out.reserve(region.size());
  for (std::size_t i = 0; i < reached.size(); ++i) {
    if (reached[i] != 0) {
      out.push_back(static_cast<std::uint32_t>(i));
    }
  }
  return out;
}

}  // namespace pomeseg::annotation
