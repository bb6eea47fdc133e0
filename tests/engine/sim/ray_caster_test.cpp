#include "engine/sim/ray_caster.h"

#include "engine/core/random.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/trellis_generator.h"
#include "tests/support/test_paths.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace pomeseg::sim {
namespace {

Ray rayFrom(Eigen::Vector3f origin, Eigen::Vector3f direction) {
  Ray r;
  r.origin = origin;
  r.direction = direction.normalized();
  return r;
}

TEST(RayShapes, EllipsoidCapsuleDiscAnalytic) {
  Shape sphere;
  sphere.kind = ShapeKind::Ellipsoid;
  sphere.a = Eigen::Vector3f(1, 0, 0);
  sphere.radii = Eigen::Vector3f(0.04F, 0.04F, 0.04F);
  EXPECT_NEAR(intersectShape(sphere, rayFrom({0, 0, 0}, {1, 0, 0})), 0.96F, 1e-5F);
  EXPECT_LT(intersectShape(sphere, rayFrom({0, 0.05F, 0}, {1, 0, 0})), 0.F);
  EXPECT_LT(intersectShape(sphere, rayFrom({0, 0, 0}, {-1, 0, 0})), 0.F);  // behind the origin

  Shape flat = sphere;  // an ellipsoid flattened along z, rotated 90° about y: thin along x
  flat.radii = Eigen::Vector3f(0.05F, 0.05F, 0.02F);
  flat.axes = Eigen::AngleAxisf(static_cast<float>(M_PI / 2), Eigen::Vector3f::UnitY()).toRotationMatrix();
  EXPECT_NEAR(intersectShape(flat, rayFrom({0, 0, 0}, {1, 0, 0})), 0.98F, 1e-5F);
  Hit hit;
  describeHit(flat, rayFrom({0, 0, 0}, {1, 0, 0}), 0.98F, hit);
  EXPECT_NEAR(hit.normal.x(), -1.F, 1e-4F);

  Shape capsule;
  capsule.kind = ShapeKind::Capsule;
  capsule.a = Eigen::Vector3f(1, -1, 0);
  capsule.b = Eigen::Vector3f(1, 1, 0);
  capsule.radius = 0.01F;
  EXPECT_NEAR(intersectShape(capsule, rayFrom({0, 0.3F, 0}, {1, 0, 0})), 0.99F, 1e-5F);
  EXPECT_NEAR(intersectShape(capsule, rayFrom({1, 2, 0}, {0, -1, 0})), 0.99F, 1e-5F);  // end cap
  EXPECT_LT(intersectShape(capsule, rayFrom({0, 1.2F, 0}, {1, 0, 0})), 0.F);

  Shape disc;
  disc.kind = ShapeKind::EllipticDisc;
  disc.a = Eigen::Vector3f(0.5F, 0, 0);
  disc.axes.col(0) = Eigen::Vector3f::UnitY();
  disc.axes.col(1) = Eigen::Vector3f::UnitZ();
  disc.axes.col(2) = Eigen::Vector3f::UnitX();
  disc.radii = Eigen::Vector3f(0.04F, 0.01F, 0);
  EXPECT_NEAR(intersectShape(disc, rayFrom({0, 0.03F, 0}, {1, 0, 0})), 0.5F, 1e-5F);
  EXPECT_LT(intersectShape(disc, rayFrom({0, 0, 0.015F}, {1, 0, 0})), 0.F);  // outside the minor axis
}

TEST(RayCasterTest, BvhAgreesWithBruteForceOnTheDemoScene) {
  const Scene scene = generateScene(loadPreset("trellis-demo", test::datasets()), 1);
  const RayCaster caster(scene);
  EXPECT_GT(caster.nodeCount(), 100U);
  core::Rng rng(5);
  for (int i = 0; i < 2000; ++i) {
    const Ray ray = rayFrom(
        Eigen::Vector3f(0.3F, static_cast<float>(rng.uniform(-0.5, 0.5)), static_cast<float>(rng.uniform(-0.2, 0.9))),
        Eigen::Vector3f(1.F, static_cast<float>(rng.uniform(-0.6, 0.6)), static_cast<float>(rng.uniform(-0.5, 0.5))));
    float best = 1e30F;
    std::int64_t bestShape = -1;
    for (std::size_t s = 0; s < scene.shapes.size(); ++s) {
      const float t = intersectShape(scene.shapes[s], ray);
      if (t > 0.F && t < best) {
        best = t;
        bestShape = static_cast<std::int64_t>(s);
      }
    }
    const auto hit = caster.intersect(ray);
    ASSERT_TRUE(hit.has_value());  // the wall catches everything
    if (bestShape >= 0 && best < hit->t + 1e-6F) {
      EXPECT_NEAR(hit->t, best, 1e-5F) << "ray " << i;
      // Where two objects meet (a leaf on an apple, a stem in its cavity) either may be first within a micrometre.
      bool hitIsFirst = false;
      for (const auto& shape : scene.shapes) {
        const float t = intersectShape(shape, ray);
        hitIsFirst = hitIsFirst || (shape.object == hit->object && t > 0.F && std::abs(t - best) < 1e-5F);
      }
      EXPECT_TRUE(hitIsFirst) << "ray " << i << ": object " << hit->object << " at " << hit->t << ", nearest "
                              << scene.shapes[static_cast<std::size_t>(bestShape)].object << " at " << best;
    } else {
      EXPECT_EQ(scene.objects[hit->object].cls, ObjectClass::Background) << "ray " << i;
    }
  }
}

TEST(RayCasterTest, EmptySceneHitsNothing) {
  const Scene scene;
  const RayCaster caster(scene);
  EXPECT_FALSE(caster.intersect(rayFrom({0, 0, 0}, {1, 0, 0})).has_value());
}

}  // namespace
}  // namespace pomeseg::sim
