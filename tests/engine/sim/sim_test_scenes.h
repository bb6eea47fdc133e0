/// @brief Tiny hand-built scenes for sensor-model tests (a wall, a tilted plate, a step edge).
#pragma once

#include "engine/core/pose.h"
#include "engine/sim/scene.h"
#include "engine/sim/sr300_simulator.h"

#include <Eigen/Geometry>

#include <memory>

namespace pomeseg::sim::test {

/// A flat elliptic plate (a "leaf" shape, 4 m across) whose centre is `distance` in front of the
/// camera, turned by `tiltDeg` about the vertical, with albedo `albedo`.
inline std::shared_ptr<const Scene> plateScene(double distance, double tiltDeg = 0.0, float albedo = 0.4F) {
  auto scene = std::make_shared<Scene>();
  scene->objects.push_back(
      {1, ObjectClass::Background, makeMaterial(Pattern::Metal, Eigen::Vector3f::Constant(albedo), 0.F), "plate"});
  Shape plate;
  plate.kind = ShapeKind::EllipticDisc;
  plate.a = Eigen::Vector3f(static_cast<float>(distance), 0.F, 0.F);
  const Eigen::Matrix3f turn =
      Eigen::AngleAxisf(static_cast<float>(tiltDeg * M_PI / 180.0), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  plate.axes.col(0) = turn * Eigen::Vector3f::UnitY();
  plate.axes.col(1) = Eigen::Vector3f::UnitZ();
  plate.axes.col(2) = turn * Eigen::Vector3f::UnitX();
  plate.radii = Eigen::Vector3f(2.F, 2.F, 0.F);
  plate.object = 0;
  scene->shapes.push_back(plate);
  scene->sunDirection = Eigen::Vector3f(-1.F, 0.F, 0.F);  // frontal light: uniform shading
  return scene;
}

/// The simple white light without sun effects (no shadows, washout, white balance or exposure drift): the depth
/// model's own figures are measured under it.
inline Illumination indoorLight() {
  Illumination light;
  light.realistic = false;
  return light;
}

/// The SR300's depth noise without its correlated ripple, biases and calibration errors: the independent per-pixel
/// part alone (its σ = k·z² is measured under it).
inline SensorNoise independentNoise() {
  SensorNoise n;
  n.correlatedNoiseRatio = 0.0;
  n.rangeBiasK = 0.0;
  n.incidenceBiasK = 0.0;
  n.colorShiftU = 0;
  n.colorShiftV = 0;
  n.focalError = 0.0;
  n.principalPointErrorU = 0.0;
  n.principalPointErrorV = 0.0;
  return n;
}

/// The camera at the origin looking along +x (image up = +z).
inline core::Pose frontCamera() {
  return core::lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
}

}  // namespace pomeseg::sim::test
