/// @brief Known clouds for the annotation tests: a grey wall, and two spheres in front of it with suggested labels.
#pragma once

#include "engine/annotation/run_labels.h"
#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <vector>

namespace pomeseg::test {

/// A dense grey wall (z up, facing the default camera along +x) of n x n points.
inline std::shared_ptr<core::PointCloud> wall(int n) {
  auto c = std::make_shared<core::PointCloud>();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      c->points.emplace_back(1.0F, -0.5F + static_cast<float>(i) / (n - 1), -0.5F + static_cast<float>(j) / (n - 1));
      c->colors.push_back({120, 120, 120});
    }
  }
  c->width = static_cast<std::uint32_t>(c->size());
  return c;
}

/// A wall (4 parts) with two spheres in front of it (2 parts each: front and back halves).
struct TwoAppleScene {
  std::shared_ptr<core::PointCloud> cloud;
  std::vector<std::int32_t> parts;
  std::vector<std::uint32_t> a, b;  ///< the spheres' points
  core::PointLabels suggestions;    ///< sphere a = apple instance 1 (0.2 bits), b = instance 2 (0.8 bits)
};

constexpr float kRadius = 0.04F;
inline const Eigen::Vector3f kCentreA(0.9F, -0.2F, 0.0F);
inline const Eigen::Vector3f kCentreB(0.9F, 0.2F, 0.0F);

inline TwoAppleScene twoApples(std::vector<int> partApple = {-1, -1, -1, -1, 0, 0, 1, 1}) {
  TwoAppleScene s;
  s.cloud = wall(200);
  for (const auto& p : s.cloud->points) {
    s.parts.push_back((p.y() < 0.0F ? 0 : 1) + (p.z() < 0.0F ? 0 : 2));
  }
  const int n = 3000;
  for (int sphere = 0; sphere < 2; ++sphere) {
    const Eigen::Vector3f centre = sphere == 0 ? kCentreA : kCentreB;
    for (int i = 0; i < n; ++i) {  // a Fibonacci sphere: even spacing (≈ 2.6 mm)
      const double z = 1.0 - 2.0 * (i + 0.5) / n;
      const double r = std::sqrt(1.0 - z * z);
      const double phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
      const Eigen::Vector3f d(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                              static_cast<float>(z));
      (sphere == 0 ? s.a : s.b).push_back(static_cast<std::uint32_t>(s.cloud->size()));
      s.cloud->points.push_back(centre + kRadius * d);
      s.cloud->colors.push_back({200, 40, 40});
      s.parts.push_back(4 + 2 * sphere + (d.x() < 0.0F ? 0 : 1));
    }
  }
  s.cloud->width = static_cast<std::uint32_t>(s.cloud->size());
  s.cloud->fields.push_back({"part", std::vector<float>(s.parts.begin(), s.parts.end())});
  s.suggestions = annotation::labelsFromParts(s.parts, partApple, {0.05F, 0.5F, 0.02F, 0.0F, 0.2F, 0.2F, 0.8F, 0.8F},
                                              core::ClassTable::standard());
  return s;
}

}  // namespace pomeseg::test
