#include "engine/perception/voxel_map.h"

#include "engine/core/error.h"

#include <cmath>

namespace pomeseg::perception {
namespace {

std::uint64_t key(const Eigen::Vector3f& p, double inv) {
  const auto cell = [&](float x) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x * inv)) + (1LL << 20)) & 0x1FFFFFULL; };
  return cell(p.x()) | (cell(p.y()) << 21U) | (cell(p.z()) << 42U);
}

}  // namespace

VoxelMap::VoxelMap(double voxelSize, std::vector<std::string> categoricalFields)
    : voxelSize_(voxelSize), fields_(std::move(categoricalFields)) {
  if (!(voxelSize > 0.0) || !std::isfinite(voxelSize)) {
    throw core::InputError("voxel size", "must be a positive number of metres, got " + std::to_string(voxelSize));
  }
}

void VoxelMap::add(const core::PointCloud& cloud) {
  if (!initialised_ && !cloud.empty()) {
    hasColor_ = cloud.hasColors();
    for (const auto& name : fields_) {
      fieldPresent_.push_back(cloud.field(name) != nullptr);
    }
    initialised_ = true;
  }
  if (!initialised_) {
    return;
  }
  std::vector<const core::ScalarField*> sources;
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    sources.push_back(fieldPresent_[f] ? cloud.field(fields_[f]) : nullptr);
  }
  const double inv = 1.0 / voxelSize_;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite()) {
      continue;
    }
    const std::uint64_t k = key(p, inv);
    auto [it, inserted] = voxels_.try_emplace(k);
    Voxel& v = it->second;
    if (inserted) {
      order_.push_back(k);
      v.votes.resize(fields_.size());
    }
    v.sum += p.cast<double>();
    if (hasColor_ && cloud.hasColors()) {
      const auto& c = cloud.colors[i];
      v.colorSum += Eigen::Vector3d(c.r, c.g, c.b);
    }
    ++v.count;
    for (std::size_t f = 0; f < sources.size(); ++f) {
      if (sources[f] != nullptr) {
        ++v.votes[f][static_cast<std::int64_t>(std::lround(sources[f]->values[i]))];
      }
    }
  }
}

core::PointCloud VoxelMap::toCloud() const {
  core::PointCloud out;
  out.points.reserve(voxels_.size());
  if (hasColor_) {
    out.colors.reserve(voxels_.size());
  }
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    if (fieldPresent_.size() > f && fieldPresent_[f]) {
      out.fields.push_back({fields_[f], {}});
    }
  }
  for (const std::uint64_t k : order_) {
    const Voxel& v = voxels_.at(k);
    out.points.push_back((v.sum / v.count).cast<float>());
    if (hasColor_) {
      const Eigen::Vector3d c = v.colorSum / v.count;
      out.colors.push_back({static_cast<std::uint8_t>(std::lround(c.x())), static_cast<std::uint8_t>(std::lround(c.y())),
                            static_cast<std::uint8_t>(std::lround(c.z()))});
    }
    std::size_t outField = 0;
    for (std::size_t f = 0; f < fields_.size(); ++f) {
      if (fieldPresent_.size() <= f || !fieldPresent_[f]) {
        continue;
      }
      std::int64_t best = 0;
      std::uint32_t bestCount = 0;
      for (const auto& [value, count] : v.votes[f]) {
        if (count > bestCount || (count == bestCount && value < best)) {
          best = value;
          bestCount = count;
        }
      }
      out.fields[outField++].values.push_back(static_cast<float>(best));
    }
  }
  out.width = static_cast<std::uint32_t>(out.points.size());
  out.height = 1;
  return out;
}

core::PointCloud voxelDownsample(const core::PointCloud& cloud, double voxelSize) {
  VoxelMap map(voxelSize);
  map.add(cloud);
  return map.toCloud();
}

}  // namespace pomeseg::perception
