#include "engine/sim/scene.h"

#include <algorithm>

namespace pomeseg::sim {

const char* className(ObjectClass cls) {
  switch (cls) {
    case ObjectClass::Background:
      return "background";
    case ObjectClass::Apple:
      return "apple";
    case ObjectClass::Leaf:
      return "leaf";
    case ObjectClass::Branch:
      return "branch";
    case ObjectClass::Wire:
      return "wire";
    case ObjectClass::Post:
      return "post";
  }
  return "background";
}

const SceneObject* Scene::objectByInstance(std::uint16_t id) const {
  const auto it =
      std::find_if(objects.begin(), objects.end(), [&](const SceneObject& o) { return o.instanceId == id; });
  return it == objects.end() ? nullptr : &*it;
}

std::size_t Scene::count(ObjectClass cls) const {
  return static_cast<std::size_t>(
      std::count_if(objects.begin(), objects.end(), [&](const SceneObject& o) { return o.cls == cls; }));
}

void shapeBounds(const Shape& s, Eigen::Vector3f& lo, Eigen::Vector3f& hi) {
  switch (s.kind) {
    case ShapeKind::Ellipsoid: {
      // Extent along each world axis of an ellipsoid R diag(r) S^2: sqrt(sum_j (R_ij r_j)^2).
      const Eigen::Matrix3f m = s.axes * s.radii.asDiagonal();
      const Eigen::Vector3f e = m.rowwise().norm();
      lo = s.a - e;
      hi = s.a + e;
      return;
    }
    case ShapeKind::Capsule:
      lo = s.a.cwiseMin(s.b) - Eigen::Vector3f::Constant(s.radius);
      hi = s.a.cwiseMax(s.b) + Eigen::Vector3f::Constant(s.radius);
      return;
    case ShapeKind::EllipticDisc:
    case ShapeKind::Rectangle: {
      const Eigen::Vector3f u = s.axes.col(0) * s.radii.x();
      const Eigen::Vector3f v = s.axes.col(1) * s.radii.y();
      const Eigen::Vector3f e = (u.cwiseAbs2() + v.cwiseAbs2()).cwiseSqrt();
      lo = s.a - e;
      hi = s.a + e;
      return;
    }
  }
}

}  // namespace pomeseg::sim
