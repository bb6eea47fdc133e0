#include "engine/planning/distance_field.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace pomeseg::planning {
namespace {

constexpr float kFar = 1e20F;

/// Felzenszwalb & Huttenlocher's 1-D squared distance transform of f (in cells²), in place.
void squaredDistance1d(std::vector<float>& f, std::vector<float>& d, std::vector<int>& v, std::vector<float>& z) {
  const int n = static_cast<int>(f.size());
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<float>::infinity();
  z[1] = std::numeric_limits<float>::infinity();
  for (int q = 1; q < n; ++q) {
    float s = 0.0F;
    while (true) {
      const int p = v[static_cast<std::size_t>(k)];
      s = ((f[q] + static_cast<float>(q * q)) - (f[p] + static_cast<float>(p * p))) / static_cast<float>(2 * (q - p));
      if (s <= z[static_cast<std::size_t>(k)] && k > 0) {
        --k;
        continue;
      }
      break;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = s;
    z[static_cast<std::size_t>(k) + 1] = std::numeric_limits<float>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(k) + 1] < static_cast<float>(q)) {
      ++k;
    }
    const int p = v[static_cast<std::size_t>(k)];
    d[static_cast<std::size_t>(q)] = static_cast<float>((q - p) * (q - p)) + f[static_cast<std::size_t>(p)];
  }
  f.swap(d);
}

}  // namespace

DistanceField::DistanceField(const PlanningScene& scene, DistanceFieldOptions options) : options_(std::move(options)) {
  const auto start = std::chrono::steady_clock::now();
  const double h = options_.resolution;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::max(2, static_cast<int>(std::ceil((options_.max[a] - options_.min[a]) / h)));
  }
  const std::size_t total = static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  const auto index = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * dims_.y() + j) * dims_.x() + i; };
  const auto centre = [&](int i, int j, int k) {
    return Eigen::Vector3d(options_.min.x() + (i + 0.5) * h, options_.min.y() + (j + 0.5) * h,
                           options_.min.z() + (k + 0.5) * h);
  };

  // Canopy voxels: squared distance transform of an occupancy grid, in cells.
  std::vector<float> squared(total, kFar);
  bool anyCanopy = false;
  for (const auto& v : scene.canopy) {
    const Eigen::Vector3d c = ((v.cast<double>() - options_.min) / h);
    const Eigen::Vector3i cellIndex(static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y())),
                                    static_cast<int>(std::floor(c.z())));
    if ((cellIndex.array() < 0).any() || (cellIndex.array() >= dims_.array()).any()) {
      continue;
    }
    squared[index(cellIndex.x(), cellIndex.y(), cellIndex.z())] = 0.0F;
    anyCanopy = true;
  }
  if (anyCanopy) {
    const int longest = dims_.maxCoeff();
    std::vector<float> line(static_cast<std::size_t>(longest));
    std::vector<float> scratch(static_cast<std::size_t>(longest));
    std::vector<int> v(static_cast<std::size_t>(longest));
    std::vector<float> z(static_cast<std::size_t>(longest) + 1);
    for (int axis = 0; axis < 3; ++axis) {
      const int n = dims_[axis];
      const int a1 = (axis + 1) % 3;
      const int a2 = (axis + 2) % 3;
      line.resize(static_cast<std::size_t>(n));
      scratch.resize(static_cast<std::size_t>(n));
      for (int p = 0; p < dims_[a1]; ++p) {
        for (int q = 0; q < dims_[a2]; ++q) {
          Eigen::Vector3i c;
          c[a1] = p;
          c[a2] = q;
          for (int t = 0; t < n; ++t) {
            c[axis] = t;
            line[static_cast<std::size_t>(t)] = squared[index(c.x(), c.y(), c.z())];
          }
          squaredDistance1d(line, scratch, v, z);
          for (int t = 0; t < n; ++t) {
            c[axis] = t;
            squared[index(c.x(), c.y(), c.z())] = line[static_cast<std::size_t>(t)];
          }
        }
      }
    }
  }
  const double halfVoxel = 0.5 * scene.canopyVoxel;
  values_.assign(total, static_cast<float>(options_.maxDistance));
  for (int k = 0; k < dims_.z(); ++k) {
    for (int j = 0; j < dims_.y(); ++j) {
      for (int i = 0; i < dims_.x(); ++i) {
        const Eigen::Vector3d x = centre(i, j, k);
        double d = x.z() - scene.floorZ;
        for (const auto& o : scene.obstacles) {
          d = std::min(d, o.signedDistance(x));
        }
        const float s = squared[index(i, j, k)];
        if (s < kFar) {
          d = std::min(d, std::sqrt(static_cast<double>(s)) * h - halfVoxel);
        }
        values_[index(i, j, k)] = static_cast<float>(std::min(d, options_.maxDistance));
      }
    }
  }
  buildMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

double DistanceField::distance(const Eigen::Vector3d& x, Eigen::Vector3d* gradient) const {
  const double h = options_.resolution;
  Eigen::Vector3d g = (x - options_.min) / h - Eigen::Vector3d::Constant(0.5);
  // Clamp into the grid; add how far outside the point is (distance grows outside).
  Eigen::Vector3d clamped = g;
  for (int a = 0; a < 3; ++a) {
    clamped[a] = std::clamp(g[a], 0.0, static_cast<double>(dims_[a] - 1) - 1e-9);
  }
  const double outside = (g - clamped).norm() * h;
  const int i = static_cast<int>(clamped.x());
  const int j = static_cast<int>(clamped.y());
  const int k = static_cast<int>(clamped.z());
  const double fx = clamped.x() - i;
  const double fy = clamped.y() - j;
  const double fz = clamped.z() - k;
  const double c000 = cell(i, j, k);
  const double c100 = cell(i + 1, j, k);
  const double c010 = cell(i, j + 1, k);
  const double c110 = cell(i + 1, j + 1, k);
  const double c001 = cell(i, j, k + 1);
  const double c101 = cell(i + 1, j, k + 1);
  const double c011 = cell(i, j + 1, k + 1);
  const double c111 = cell(i + 1, j + 1, k + 1);
  const double c00 = c000 + fx * (c100 - c000);
  const double c10 = c010 + fx * (c110 - c010);
  const double c01 = c001 + fx * (c101 - c001);
  const double c11 = c011 + fx * (c111 - c011);
  const double c0 = c00 + fy * (c10 - c00);
  const double c1 = c01 + fy * (c11 - c01);
  const double value = c0 + fz * (c1 - c0);
  if (gradient != nullptr) {
    const double dx = (1 - fy) * (1 - fz) * (c100 - c000) + fy * (1 - fz) * (c110 - c010) +
                      (1 - fy) * fz * (c101 - c001) + fy * fz * (c111 - c011);
    const double dy = (1 - fx) * (1 - fz) * (c010 - c000) + fx * (1 - fz) * (c110 - c100) +
                      (1 - fx) * fz * (c011 - c001) + fx * fz * (c111 - c101);
    const double dz = c1 - c0;
    *gradient = Eigen::Vector3d(dx, dy, dz) / h;
    if (outside > 0.0) {
      *gradient += (g - clamped).normalized();
    }
  }
  return value + outside;
}

}  // namespace pomeseg::planning
