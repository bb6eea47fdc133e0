#include "engine/simrig/planning_scene_builder.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pomeseg::simrig {
namespace {

using sim::ObjectClass;
using sim::Scene;
using sim::SceneObject;
using sim::Shape;
using sim::ShapeKind;

void sampleShape(const Shape& s, double spacing, core::PointCloud& out) {
  const auto add = [&](const Eigen::Vector3f& p) { out.points.push_back(p); };
  switch (s.kind) {
    case ShapeKind::Ellipsoid: {
      const double r = s.radii.maxCoeff();
      const int rings = std::max(4, static_cast<int>(std::ceil(std::numbers::pi * r / spacing)));
      for (int i = 0; i <= rings; ++i) {
        const double theta = std::numbers::pi * i / rings;
        const int around =
            std::max(1, static_cast<int>(std::ceil(2 * std::numbers::pi * r * std::sin(theta) / spacing)));
        for (int k = 0; k < around; ++k) {
          const double phi = 2 * std::numbers::pi * k / around;
          const Eigen::Vector3f unit(static_cast<float>(std::sin(theta) * std::cos(phi)),
                                     static_cast<float>(std::sin(theta) * std::sin(phi)),
                                     static_cast<float>(std::cos(theta)));
          add(s.a + s.axes * unit.cwiseProduct(s.radii));
        }
      }
      break;
    }
    case ShapeKind::Capsule: {
      const Eigen::Vector3f axis = s.b - s.a;
      const double length = axis.norm();
      const int along = std::max(1, static_cast<int>(std::ceil(length / spacing)));
      const Eigen::Vector3f u = axis.normalized();
      const Eigen::Vector3f v = u.unitOrthogonal();
      const Eigen::Vector3f w = u.cross(v);
      const int around = std::max(3, static_cast<int>(std::ceil(2 * std::numbers::pi * s.radius / spacing)));
      for (int i = 0; i <= along; ++i) {
        const Eigen::Vector3f c = s.a + axis * (static_cast<float>(i) / along);
        for (int k = 0; k < around; ++k) {
          const double phi = 2 * std::numbers::pi * k / around;
          add(c + s.radius * (static_cast<float>(std::cos(phi)) * v + static_cast<float>(std::sin(phi)) * w));
        }
      }
      break;
    }
    case ShapeKind::Rectangle:  // boards are fixed obstacles (boxes), never canopy
      break;
    case ShapeKind::EllipticDisc: {
      const int nx = std::max(1, static_cast<int>(std::ceil(2 * s.radii.x() / spacing)));
      const int ny = std::max(1, static_cast<int>(std::ceil(2 * s.radii.y() / spacing)));
      for (int i = 0; i <= nx; ++i) {
        for (int k = 0; k <= ny; ++k) {
          const float x = -1.F + 2.F * static_cast<float>(i) / nx;
          const float y = -1.F + 2.F * static_cast<float>(k) / ny;
          if (x * x + y * y <= 1.F) {
            add(s.a + s.axes.col(0) * (x * s.radii.x()) + s.axes.col(1) * (y * s.radii.y()));
          }
        }
      }
      break;
    }
  }
}

}  // namespace

planning::PlanningScene planningSceneOf(const Scene& scene, const PlanningSceneOptions& options) {
  planning::PlanningScene out;
  for (const auto& plane : scene.planes) {
    const SceneObject& object = scene.objects[plane.object];
    if (plane.normal.z() > 0.9F) {
      out.floorZ = plane.point.z();
    } else if (std::abs(plane.normal.x()) > 0.9F && object.cls == ObjectClass::Background) {
      // The far wall: a slab behind its plane.
      const double x = plane.point.x();
      const double sign = plane.normal.x() < 0.F ? 1.0 : -1.0;
      out.obstacles.push_back(planning::Obstacle::box({x + sign * 0.25, 0.0, 0.0}, {0.5, 20.0, 10.0}));
    }
  }
  core::PointCloud canopy;
  for (const auto& shape : scene.shapes) {
    const ObjectClass cls = scene.objects[shape.object].cls;
    if (shape.kind == ShapeKind::Rectangle) {
      // A calibration board on its stand: a fixed obstacle 2 cm thick.
      out.obstacles.push_back(planning::Obstacle::box(
          shape.a.cast<double>(), {2.0 * shape.radii.x(), 2.0 * shape.radii.y(), 0.02}, shape.axes.cast<double>()));
    } else if ((cls == ObjectClass::Post || cls == ObjectClass::Wire) && shape.kind == ShapeKind::Capsule) {
      out.obstacles.push_back(
          planning::Obstacle::capsule(shape.a.cast<double>(), shape.b.cast<double>(), shape.radius));
    } else if (options.trueCanopy &&
               (cls == ObjectClass::Leaf || cls == ObjectClass::Branch || cls == ObjectClass::Apple)) {
      sampleShape(shape, options.sampleSpacing, canopy);
    }
  }
  if (!canopy.points.empty()) {
    out.addCanopy(canopy, options.canopyVoxel, 0.0);
  }
  return out;
}

}  // namespace pomeseg::simrig
