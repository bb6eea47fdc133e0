#include "engine/sim/visibility.h"

#include <cmath>
#include <numbers>

namespace pomeseg::sim {

std::vector<double> appleVisibleFractions(const RayCaster& caster, const core::CameraIntrinsics& intrinsics,
                                          const std::vector<core::Pose>& cameras, double minRange, double maxRange,
                                          int samplesPerApple) {
  const Scene& scene = caster.scene();
  std::vector<double> fractions;
  fractions.reserve(scene.apples.size());
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (const AppleTruth& apple : scene.apples) {
    const Shape& shape = scene.shapes[apple.shape];
    int seen = 0;
    for (int i = 0; i < samplesPerApple; ++i) {
      // Fibonacci sphere, mapped onto the ellipsoid; the normal is the ellipsoid's.
      const double z = 1.0 - 2.0 * (i + 0.5) / samplesPerApple;
      const double r = std::sqrt(1.0 - z * z);
      const Eigen::Vector3f unit(static_cast<float>(r * std::cos(i * golden)),
                                 static_cast<float>(r * std::sin(i * golden)), static_cast<float>(z));
      const Eigen::Vector3f local = unit.cwiseProduct(shape.radii);
      const Eigen::Vector3d point = (shape.a + shape.axes * local).cast<double>();
      const Eigen::Vector3d normal = (shape.axes * unit.cwiseQuotient(shape.radii)).normalized().cast<double>();
      for (const core::Pose& camera : cameras) {
        const Eigen::Vector3d toCamera = camera.translation() - point;
        if (normal.dot(toCamera) <= 0.0) {
          continue;
        }
        const Eigen::Vector3d inCamera = camera.inverse() * point;
        if (inCamera.z() < minRange || inCamera.z() > maxRange) {
          continue;
        }
        const Eigen::Vector2d pixel = intrinsics.project(inCamera);
        if (pixel.x() < -0.5 || pixel.y() < -0.5 || pixel.x() > intrinsics.width - 0.5 ||
            pixel.y() > intrinsics.height - 0.5) {
          continue;
        }
        const double distance = toCamera.norm();
        Ray ray;
        ray.origin = camera.translation().cast<float>();
        ray.direction = (-toCamera / distance).cast<float>();
        ray.tMax = static_cast<float>(distance + 0.01);
        const auto hit = caster.intersect(ray);
        if (hit && scene.objects[hit->object].instanceId == apple.instanceId && std::abs(hit->t - distance) < 0.002) {
          ++seen;
          break;
        }
      }
    }
    fractions.push_back(static_cast<double>(seen) / samplesPerApple);
  }
  return fractions;
}

}  // namespace pomeseg::sim
