/// @brief RayCaster: ray-scene intersection over a bounding volume hierarchy (the simulator's renderer core).
#pragma once

#include "engine/sim/scene.h"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

namespace pomeseg::sim {

struct Ray {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  Eigen::Vector3f direction = Eigen::Vector3f::UnitZ();  ///< unit length
  float tMax = 1e30F;
};

struct Hit {
  float t = 0.F;             ///< distance along the (unit) ray
  std::uint32_t object = 0;  ///< index into Scene::objects
  Eigen::Vector3f point = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  ///< unit, facing the ray's origin
  Eigen::Vector3f local = Eigen::Vector3f::Zero();    ///< point in the shape's frame (for textures)
};

/// Intersects rays with a scene's shapes (through a BVH) and planes.
/// Threading: intersect() is const and thread-safe; the scene must outlive the caster and must not
/// change while it is used.
class RayCaster {
 public:
  explicit RayCaster(const Scene& scene);

  [[nodiscard]] std::optional<Hit> intersect(const Ray& ray) const;
  [[nodiscard]] const Scene& scene() const { return scene_; }
  [[nodiscard]] std::size_t nodeCount() const { return nodes_.size(); }

 private:
  struct Node {
    Eigen::Vector3f lo = Eigen::Vector3f::Zero();
    Eigen::Vector3f hi = Eigen::Vector3f::Zero();
    std::uint32_t first = 0;  ///< leaf: first index into order_; inner: right child
    std::uint32_t count = 0;  ///< leaf: number of shapes; inner: 0
  };
  std::uint32_t build(std::uint32_t begin, std::uint32_t end, std::vector<Eigen::Vector3f>& lo,
                      std::vector<Eigen::Vector3f>& hi, std::vector<Eigen::Vector3f>& centre);

  const Scene& scene_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;  ///< shape indices in leaf order
};

/// Intersection of a ray with one shape: distance along the ray (> 1e-5), or a negative number.
[[nodiscard]] float intersectShape(const Shape& shape, const Ray& ray);
/// Fills point, normal and local coordinates of a hit at distance t on `shape`.
void describeHit(const Shape& shape, const Ray& ray, float t, Hit& hit);

}  // namespace pomeseg::sim
