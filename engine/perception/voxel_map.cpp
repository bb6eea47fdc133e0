#include "engine/perception/voxel_map.h"

#include "engine/core/error.h"
#include "engine/core/random.h"

#include <algorithm>
#include <cmath>

namespace pomeseg::perception {
namespace {

std::uint64_t key(const Eigen::Vector3f& p, double inv) {
  const auto cell = [&](float x) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x * inv)) + (1LL << 20)) & 0x1FFFFFULL;
  };
  return cell(p.x()) | (cell(p.y()) << 21U) | (cell(p.z()) << 42U);
}

}  // namespace

VoxelMap::VoxelMap(double voxelSize, std::vector<std::string> categoricalFields)
    : voxelSize_(voxelSize), fields_(std::move(categoricalFields)) {
  if (!(voxelSize > 0.0) || !std::isfinite(voxelSize)) {
    throw core::InputError("voxel size", "must be a positive number of metres, got " + std::to_string(voxelSize));
  }
}

std::uint32_t VoxelMap::findOrInsert(std::uint64_t k) {
  constexpr std::uint64_t kEmpty = ~0ULL;  // never a key: keys use 63 bits
  if ((voxels_.size() + 1) * 2 > keys_.size()) {
    std::vector<std::uint64_t> oldKeys = std::move(keys_);
    std::vector<std::uint32_t> oldSlots = std::move(slots_);
    const std::size_t capacity = std::max<std::size_t>(1024, oldKeys.size() * 2);
    keys_.assign(capacity, kEmpty);
    slots_.assign(capacity, 0);
    for (std::size_t i = 0; i < oldKeys.size(); ++i) {
      if (oldKeys[i] != kEmpty) {
        std::size_t h = static_cast<std::size_t>(core::mix64(oldKeys[i])) & (capacity - 1);
        while (keys_[h] != kEmpty) {
          h = (h + 1) & (capacity - 1);
        }
        keys_[h] = oldKeys[i];
        slots_[h] = oldSlots[i];
      }
    }
  }
  const std::size_t mask = keys_.size() - 1;
  std::size_t h = static_cast<std::size_t>(core::mix64(k)) & mask;
  while (keys_[h] != kEmpty) {
    if (keys_[h] == k) {
      return slots_[h];
    }
    h = (h + 1) & mask;
  }
  keys_[h] = k;
  slots_[h] = static_cast<std::uint32_t>(voxels_.size());
  voxels_.emplace_back();
  votes_.resize(votes_.size() + kept_.size() * kCandidates);
  return slots_[h];
}

void VoxelMap::clear() {
  keys_.clear();
  slots_.clear();
  voxels_.clear();
  votes_.clear();
}

void VoxelMap::add(const core::PointCloud& cloud) {
  if (!initialised_ && !cloud.empty()) {
    for (const auto& name : fields_) {
      if (cloud.field(name) != nullptr) {
        kept_.push_back(name);
      }
    }
    initialised_ = true;
  }
  if (!initialised_) {
    return;
  }
  std::vector<const core::ScalarField*> sources;
  for (const auto& name : kept_) {
    sources.push_back(cloud.field(name));
  }
  const std::size_t perVoxel = kept_.size() * kCandidates;
  const double inv = 1.0 / voxelSize_;
  voxels_.reserve(voxels_.size() + cloud.size() / 3);
  votes_.reserve(votes_.capacity() / std::max<std::size_t>(1, perVoxel) < voxels_.capacity()
                     ? voxels_.capacity() * perVoxel
                     : votes_.capacity());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite()) {
      continue;
    }
    const std::uint32_t slot = findOrInsert(key(p, inv));
    Voxel& v = voxels_[slot];
    v.sum += p.cast<double>();
    ++v.count;
    if (cloud.hasColors()) {
      const auto& c = cloud.colors[i];
      v.colorSum += Eigen::Vector3f(c.r, c.g, c.b);
      ++v.colorCount;
      anyColor_ = true;
    }
    for (std::size_t f = 0; f < sources.size(); ++f) {
      if (sources[f] == nullptr) {
        continue;
      }
      const auto value = static_cast<std::int64_t>(std::lround(sources[f]->values[i]));
      Vote* votes = &votes_[slot * perVoxel + f * kCandidates];
      Vote* empty = nullptr;
      bool counted = false;
      for (int c = 0; c < kCandidates && !counted; ++c) {
        if (votes[c].count > 0 && votes[c].value == value) {
          ++votes[c].count;
          counted = true;
        } else if (votes[c].count == 0 && empty == nullptr) {
          empty = &votes[c];
        }
      }
      if (!counted) {
        if (empty != nullptr) {
          *empty = {value, 1};
        } else {  // Misra–Gries: every candidate loses one vote
          for (int c = 0; c < kCandidates; ++c) {
            --votes[c].count;
          }
        }
      }
    }
  }
}

core::PointCloud VoxelMap::toCloud() const {
  core::PointCloud out;
  out.points.reserve(voxels_.size());
  if (anyColor_) {
    out.colors.reserve(voxels_.size());
  }
  for (const auto& name : kept_) {
    out.fields.push_back({name, {}});
    out.fields.back().values.reserve(voxels_.size());
  }
  const std::size_t perVoxel = kept_.size() * kCandidates;
  for (std::size_t slot = 0; slot < voxels_.size(); ++slot) {
    const Voxel& v = voxels_[slot];
    out.points.push_back((v.sum / v.count).cast<float>());
    if (anyColor_) {
      const Eigen::Vector3f c = v.colorCount > 0 ? Eigen::Vector3f(v.colorSum / static_cast<float>(v.colorCount))
                                                 : Eigen::Vector3f::Constant(128.F);
      out.colors.push_back({static_cast<std::uint8_t>(std::lround(c.x())),
                            static_cast<std::uint8_t>(std::lround(c.y())),
                            static_cast<std::uint8_t>(std::lround(c.z()))});
    }
    for (std::size_t f = 0; f < kept_.size(); ++f) {
      const Vote* votes = &votes_[slot * perVoxel + f * kCandidates];
      std::int64_t best = 0;
      std::uint32_t bestCount = 0;
      for (int c = 0; c < kCandidates; ++c) {
        if (votes[c].count > bestCount || (votes[c].count == bestCount && bestCount > 0 && votes[c].value < best)) {
          best = votes[c].value;
          bestCount = votes[c].count;
        }
      }
      out.fields[f].values.push_back(static_cast<float>(best));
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
