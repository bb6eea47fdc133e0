/// @brief PointCloud: the engine's plain value type for a point set with optional colour and scalar fields.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::core {

/// An 8-bit RGB colour.
struct Rgb8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend bool operator==(const Rgb8&, const Rgb8&) = default;
};

/// A named per-point scalar (e.g. "label", "intensity", "curvature"), one value per point.
struct ScalarField {
  enum class Storage { Float32, UInt32 };
  std::string name;
  std::vector<float> values;
  /// How files store it: UInt32 for ids (PCL's PointXYZRGBL `label` is a uint32); values are
  /// whole numbers below 2^24 then, exact in a float.
  Storage storage = Storage::Float32;
};

/// Axis-aligned bounds of a set of points; empty when no finite point was seen.
struct Bounds {
  Eigen::Vector3f min{Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity())};
  Eigen::Vector3f max{Eigen::Vector3f::Constant(-std::numeric_limits<float>::infinity())};

  [[nodiscard]] bool empty() const { return (min.array() > max.array()).any(); }
  [[nodiscard]] Eigen::Vector3f centre() const { return 0.5F * (min + max); }
  [[nodiscard]] Eigen::Vector3f extent() const {
    return empty() ? Eigen::Vector3f::Zero() : Eigen::Vector3f(max - min);
  }
  void extend(const Eigen::Vector3f& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
};

/// A point cloud. Invariant (checked by valid()): `colors` is empty or has one entry per point, and
/// every scalar field has one value per point. `width`/`height` describe an organised cloud
/// (width * height == size()); an unorganised cloud has height 1.
///
/// Threading: a plain value; share it between threads only as `const` (e.g. shared_ptr<const>).
struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<Rgb8> colors;
  std::vector<ScalarField> fields;
  std::uint32_t width = 0;
  std::uint32_t height = 1;

  [[nodiscard]] std::size_t size() const { return points.size(); }
  [[nodiscard]] bool empty() const { return points.empty(); }
  [[nodiscard]] bool hasColors() const { return !colors.empty(); }
  [[nodiscard]] bool isOrganized() const { return height > 1; }

  /// The scalar field called `name`, or nullptr.
  [[nodiscard]] const ScalarField* field(const std::string& name) const;

  /// True when the size invariants above hold.
  [[nodiscard]] bool valid() const;

  /// Bounds of the finite points.
  [[nodiscard]] Bounds bounds() const;

  /// Reserves room for `n` points in every present channel.
  void reserve(std::size_t n);
};

/// True when all three coordinates are finite.
[[nodiscard]] inline bool isFinitePoint(const Eigen::Vector3f& p) {
  return p.allFinite();
}

}  // namespace pomeseg::core
