#include "engine/segmentation/free_space_map.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

namespace pomeseg::segmentation {
namespace {

constexpr float kNothing = std::numeric_limits<float>::infinity();
constexpr double kMinAxisCosine = 0.2;  ///< directions further than ~78° from a camera's mean direction are dropped
constexpr int kMaxCellsAcross = 16;
constexpr int kMaxGridSide = 4096;

}  // namespace

FreeSpaceMap::FreeSpaceMap(const core::PointCloud& seen, const SensorViewpoints& viewpoints, const FreeSpaceTerm& term)
    : term_(term) {
  if (!term.enabled() || seen.empty() || !(term.cellTangent > 0.0)) {
    return;
  }
  const std::map<int, std::vector<Eigen::Vector3d>> byCamera = pointsByCamera(seen, viewpoints);
  for (const auto& [id, points] : byCamera) {
    Camera c;
    c.centre = id >= 0 ? viewpoints.cameraCentres.at(id) : viewpoints.fallback;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& p : points) {
      const Eigen::Vector3d d = p - c.centre;
      const double n = d.norm();
      if (n > 0.0) {
        sum += d / n;
      }
    }
    if (!(sum.norm() > 1e-9)) {
      continue;
    }
    c.axis = sum.normalized();
    const Eigen::Vector3d helper = std::abs(c.axis.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    c.right = c.axis.cross(helper).normalized();
    c.up = c.axis.cross(c.right);
    // The tangent-plane extent of the camera's points, then one cell per pitch (capped: a pathological spread).
    Eigen::AlignedBox2d extent;
    std::vector<Eigen::Vector3d> kept;  // (u, v, range)
    kept.reserve(points.size());
    for (const auto& p : points) {
      const Eigen::Vector3d d = p - c.centre;
      const double range = d.norm();
      const double along = d.dot(c.axis);
      if (!(range > 0.0) || along < kMinAxisCosine * range) {
        continue;
      }
      const Eigen::Vector2d uv(d.dot(c.right) / along, d.dot(c.up) / along);
      extent.extend(uv);
      kept.emplace_back(uv.x(), uv.y(), range);
    }
    if (kept.empty()) {
      continue;
    }
    const Eigen::Vector2d size = extent.sizes();
    const double pitch = std::max(term.cellTangent, size.maxCoeff() / kMaxGridSide);
    c.u0 = extent.min().x();
    c.v0 = extent.min().y();
    c.width = static_cast<int>(size.x() / pitch) + 1;
    c.height = static_cast<int>(size.y() / pitch) + 1;
    c.nearest.assign(static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height), kNothing);
    for (const auto& k : kept) {
      const int iu = std::min(c.width - 1, static_cast<int>((k.x() - c.u0) / pitch));
      const int iv = std::min(c.height - 1, static_cast<int>((k.y() - c.v0) / pitch));
      float& cell =
          c.nearest[static_cast<std::size_t>(iv) * static_cast<std::size_t>(c.width) + static_cast<std::size_t>(iu)];
      cell = std::min(cell, static_cast<float>(k.z()));
    }
    c.pitch = pitch;  // the term's pitch unless this camera's spread forced a coarser grid
    cameras_.push_back(std::move(c));
  }
}

void FreeSpaceMap::accumulate(const Camera& c, const Sphere& sphere, FreeSpaceEvidence& out) const {
  const Eigen::Vector3d toSphere = sphere.centre - c.centre;
  const double distance = toSphere.norm();
  if (!(distance > sphere.radius) || toSphere.dot(c.axis) <= kMinAxisCosine * distance) {
    return;  // the camera inside the sphere, or the sphere outside this camera's image
  }
  const Eigen::Vector3d axis = toSphere / distance;
  const double halfAngle = std::asin(sphere.radius / distance);
  const double coreAngle = term_.coreFraction * halfAngle;
  const double cosCore = std::cos(coreAngle);
  const double sinCore = std::sin(coreAngle);
  // The core's bounding box in the tangent plane: the image of its boundary at eight bearings, padded by a cell.
  Eigen::Vector3d side = axis.cross(c.up);
  if (side.norm() < 1e-9) {
    side = axis.cross(c.right);
  }
  side.normalize();
  const Eigen::Vector3d side2 = axis.cross(side);
  Eigen::AlignedBox2d core;
  for (int k = 0; k < 8; ++k) {
    const double bearing = k * 0.25 * std::numbers::pi;
    const Eigen::Vector3d d = cosCore * axis + sinCore * (std::cos(bearing) * side + std::sin(bearing) * side2);
    const double along = d.dot(c.axis);
    if (along <= 0.0) {
      return;
    }
    core.extend(Eigen::Vector2d(d.dot(c.right) / along, d.dot(c.up) / along));
  }
  const double uMin = core.min().x();
  const double uMax = core.max().x();
  const double vMin = core.min().y();
  const double vMax = core.max().y();
  const double pitch = c.pitch;
  const int i0 = std::max(0, static_cast<int>(std::floor((uMin - c.u0) / pitch)) - 1);
  const int i1 = std::min(c.width - 1, static_cast<int>(std::floor((uMax - c.u0) / pitch)) + 1);
  const int j0 = std::max(0, static_cast<int>(std::floor((vMin - c.v0) / pitch)) - 1);
  const int j1 = std::min(c.height - 1, static_cast<int>(std::floor((vMax - c.v0) / pitch)) + 1);
  if (i0 > i1 || j0 > j1) {
    return;
  }
  const int step = std::max(1, std::max(i1 - i0, j1 - j0) / kMaxCellsAcross);
  const double rr = sphere.radius * sphere.radius - distance * distance;
  for (int j = j0; j <= j1; j += step) {
    const double v = c.v0 + (j + 0.5) * pitch;
    for (int i = i0; i <= i1; i += step) {
      const float nearest =
          c.nearest[static_cast<std::size_t>(j) * static_cast<std::size_t>(c.width) + static_cast<std::size_t>(i)];
      if (nearest == kNothing) {
        continue;  // no return in this direction: no evidence either way
      }
      const double u = c.u0 + (i + 0.5) * pitch;
      const Eigen::Vector3d d = (c.axis + u * c.right + v * c.up).normalized();
      const double along = d.dot(axis);
      if (along < cosCore) {
        continue;
      }
      const double dv = d.dot(toSphere);
      const double disc = rr + dv * dv;
      if (disc < 0.0) {
        continue;
      }
      const double entry = dv - std::sqrt(disc);
      ++out.rays;
      out.seenThrough += nearest > entry + term_.margin ? 1 : 0;
    }
  }
}

FreeSpaceEvidence FreeSpaceMap::evidence(const Sphere& sphere) const {
  FreeSpaceEvidence out;
  for (const Camera& c : cameras_) {
    accumulate(c, sphere, out);
  }
  return out;
}

double FreeSpaceMap::logLikelihood(const Sphere& sphere) const {
  if (cameras_.empty()) {
    return 0.0;
  }
  const FreeSpaceEvidence e = evidence(sphere);
  if (e.rays == 0) {
    return 0.0;
  }
  return std::min(static_cast<double>(e.rays), term_.independentRays) * e.fraction() * std::log(term_.passProbability);
}

}  // namespace pomeseg::segmentation
