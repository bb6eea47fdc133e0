#include "engine/segmentation/synthetic_parts.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>

namespace pomeseg::segmentation {
namespace {

struct PartDraft {
  Eigen::Vector3d centre;
  Eigen::Vector3d normal;
  std::vector<Eigen::Vector3d> points;
  std::int32_t apple = -1;
};

// Directions on the visible cap (polar angle ≤ 75° from +z), about `spacing` apart on a sphere of
// radius r: rings of constant polar angle.
std::vector<Eigen::Vector3d> capDirections(double radius, double spacing) {
  std::vector<Eigen::Vector3d> out{Eigen::Vector3d::UnitZ()};
  const double step = spacing / radius;
  for (double theta = step; theta <= 75.0 * std::numbers::pi / 180.0; theta += step) {
    const double ring = 2.0 * std::numbers::pi * radius * std::sin(theta);
    const int count = std::max(3, static_cast<int>(std::lround(ring / spacing)));
    for (int k = 0; k < count; ++k) {
      const double phi = (2.0 * std::numbers::pi * k) / count + theta;  // stagger the rings
      out.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    }
  }
  return out;
}

}  // namespace

SyntheticField makeSyntheticField(const SyntheticFieldOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int leafParts = static_cast<int>(std::lround(options.parts * std::clamp(options.leafShare, 0.0, 1.0)));
  const int appleParts = options.parts - leafParts;

  std::vector<PartDraft> drafts;
  SyntheticField field;
  // Apples, row by row on a square grid, until their parts are placed.
  const double meanCapParts = static_cast<double>(capDirections(0.04, options.partSpacing).size());
  const int applesNeeded = std::max(0, static_cast<int>(std::ceil(appleParts / meanCapParts)));
  const int columns = std::max(1, static_cast<int>(std::ceil(std::sqrt(std::max(1, applesNeeded)))));
  int placed = 0;
  for (int a = 0; placed < appleParts; ++a) {
    Sphere apple;
    apple.radius = 0.035 + 0.01 * unit(rng);
    apple.centre = Eigen::Vector3d((a % columns) * options.appleSpacing + 0.01 * gauss(rng),
                                   (a / columns) * options.appleSpacing + 0.01 * gauss(rng), 0.005 * gauss(rng));
    field.apples.push_back(apple);
    const Eigen::Vector3d tilt = Eigen::Vector3d(0.15 * gauss(rng), 0.15 * gauss(rng), 1.0).normalized();
    const Eigen::Quaterniond toTilt = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), tilt);
    for (const auto& d0 : capDirections(apple.radius, options.partSpacing)) {
      if (placed == appleParts) {
        break;
      }
      const Eigen::Vector3d d = toTilt * d0;
      PartDraft part;
      part.apple = static_cast<std::int32_t>(field.apples.size() - 1);
      part.normal = d;
      part.centre = apple.centre + apple.radius * d;
      const Eigen::Vector3d u = d.unitOrthogonal();
      const Eigen::Vector3d v = d.cross(u);
      for (int k = 0; k < options.voxelsPerPart; ++k) {
        const double s = 0.5 * options.partSpacing * (unit(rng) - 0.5) * 2.0;
        const double t = 0.5 * options.partSpacing * (unit(rng) - 0.5) * 2.0;
        const Eigen::Vector3d onSphere =
            apple.centre + apple.radius * (d + (s * u + t * v) / apple.radius).normalized();
        const Eigen::Vector3d n = (onSphere - apple.centre).normalized();
        part.points.push_back(onSphere + options.surfaceNoise * gauss(rng) * n);
      }
      drafts.push_back(std::move(part));
      ++placed;
    }
  }
  // Leaves: flat patches in the field's extent, a few centimetres in front of the apple plane.
  Eigen::Vector2d lo(-0.06, -0.06);
  Eigen::Vector2d hi(0.06, 0.06);
  for (const auto& apple : field.apples) {
    lo = lo.cwiseMin(apple.centre.head<2>() - Eigen::Vector2d::Constant(0.06));
    hi = hi.cwiseMax(apple.centre.head<2>() + Eigen::Vector2d::Constant(0.06));
  }
  // At most one leaf per 3 cm x 3 cm of field (a leafy but not stacked canopy).
  const double minSide = 0.03 * std::sqrt(static_cast<double>(leafParts));
  for (int axis = 0; axis < 2; ++axis) {
    const double grow = std::max(0.0, minSide - (hi[axis] - lo[axis]));
    lo[axis] -= 0.5 * grow;
    hi[axis] += 0.5 * grow;
  }
  for (int l = 0; l < leafParts; ++l) {
    PartDraft leaf;
    for (int attempt = 0; attempt < 50; ++attempt) {
      leaf.centre = Eigen::Vector3d(lo.x() + unit(rng) * (hi.x() - lo.x()), lo.y() + unit(rng) * (hi.y() - lo.y()),
                                    0.02 + 0.05 * unit(rng));
      const bool clear = std::none_of(field.apples.begin(), field.apples.end(), [&](const Sphere& apple) {
        return (leaf.centre - apple.centre).norm() < apple.radius + 0.015;
      });
      if (clear) {
        break;
      }
    }
    leaf.normal = Eigen::Vector3d(0.6 * gauss(rng), 0.6 * gauss(rng), 1.0).normalized();
    const Eigen::Vector3d u = leaf.normal.unitOrthogonal();
    const Eigen::Vector3d v = leaf.normal.cross(u);
    const double size = 0.02 + 0.01 * unit(rng);
    for (int k = 0; k < options.voxelsPerPart; ++k) {
      const double s = size * (unit(rng) - 0.5);
      const double t = 0.5 * size * (unit(rng) - 0.5);
      leaf.points.push_back(leaf.centre + s * u + t * v + 0.5 * options.surfaceNoise * gauss(rng) * leaf.normal);
    }
    drafts.push_back(std::move(leaf));
  }
  // Interleave apples and leaves deterministically so part ids carry no class information.
  std::shuffle(drafts.begin(), drafts.end(), rng);

  double top = 0.0;
  for (const auto& apple : field.apples) {
    top = std::max(top, apple.centre.z() + apple.radius);
  }
  const Eigen::Vector2d middle = 0.5 * (lo + hi);
  field.viewpoint = Eigen::Vector3d(middle.x(), middle.y(), top + options.viewDistance);
  field.parts.options.voxelResolution = 0.004;
  field.parts.options.seedResolution = options.partSpacing;
  for (std::size_t i = 0; i < drafts.size(); ++i) {
    const auto& draft = drafts[i];
    perception::Part part;
    part.id = static_cast<std::uint32_t>(i);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : draft.points) {
      mean += p;
    }
    mean /= static_cast<double>(std::max<std::size_t>(1, draft.points.size()));
    part.centroid = mean.cast<float>();
    part.normal = draft.normal.cast<float>();
    part.meanColor = draft.apple >= 0 ? core::Rgb8{180, 30, 35} : core::Rgb8{60, 120, 40};
    for (const auto& p : draft.points) {
      part.points.push_back(static_cast<std::uint32_t>(field.map.points.size()));
      part.voxels.push_back(p.cast<float>());
      field.map.points.push_back(p.cast<float>());
      field.map.colors.push_back(part.meanColor);
      field.parts.pointPart.push_back(static_cast<std::int32_t>(i));
    }
    field.partApple.push_back(draft.apple);
    field.parts.parts.push_back(std::move(part));
  }
  field.map.width = static_cast<std::uint32_t>(field.map.points.size());
  // Adjacency: parts whose centres are closer than 1.5 part spacings.
  for (std::size_t i = 0; i < drafts.size(); ++i) {
    for (std::size_t j = i + 1; j < drafts.size(); ++j) {
      if ((drafts[i].centre - drafts[j].centre).norm() < 1.5 * options.partSpacing) {
        field.parts.adjacency.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
      }
    }
  }
  return field;
}

double appleAccuracy(const std::vector<std::int32_t>& assignment, const std::vector<std::int32_t>& partApple) {
  std::map<std::int32_t, std::map<std::int32_t, int>> votes;  // apple -> label -> parts
  int appleParts = 0;
  for (std::size_t i = 0; i < partApple.size() && i < assignment.size(); ++i) {
    if (partApple[i] >= 0) {
      ++appleParts;
      if (assignment[i] >= 0) {
        ++votes[partApple[i]][assignment[i]];
      }
    }
  }
  int inMain = 0;
  for (const auto& [apple, labels] : votes) {
    inMain += std::max_element(labels.begin(), labels.end(), [](const auto& a, const auto& b) {
                return a.second < b.second;
              })->second;
  }
  return appleParts > 0 ? static_cast<double>(inMain) / appleParts : 0.0;
}

}  // namespace pomeseg::segmentation
