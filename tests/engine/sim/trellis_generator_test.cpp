#include "engine/sim/trellis_generator.h"

#include "engine/core/error.h"
#include "engine/sim/scene_spec.h"
#include "tests/support/eigen_matchers.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <set>

namespace pomeseg::sim {
namespace {

TEST(TrellisGenerator, TheDemoSceneHasWhatThePaperDescribes) {
  const SceneSpec spec = loadPreset("trellis-demo", test::datasets());
  const Scene scene = generateScene(spec, 1);
  EXPECT_EQ(scene.apples.size(), 25U);
  EXPECT_EQ(scene.count(ObjectClass::Apple), 25U);
  EXPECT_EQ(scene.count(ObjectClass::Post), 2U);
  EXPECT_EQ(scene.count(ObjectClass::Wire), 4U);
  EXPECT_GT(scene.count(ObjectClass::Leaf), 1000U);
  EXPECT_GT(scene.count(ObjectClass::Branch), 20U);
  EXPECT_EQ(scene.count(ObjectClass::Background), 2U);
  // Apples are the first instances: label == id == 1..25, each with an apple object.
  for (std::size_t i = 0; i < scene.apples.size(); ++i) {
    const AppleTruth& a = scene.apples[i];
    EXPECT_EQ(a.instanceId, i + 1);
    ASSERT_NE(scene.objectByInstance(a.instanceId), nullptr);
    EXPECT_EQ(scene.objectByInstance(a.instanceId)->cls, ObjectClass::Apple);
    EXPECT_GE(a.radius, 0.035 * 0.95);
    EXPECT_LE(a.radius, 0.045 * 1.05);
    // Inside the 1.5 m x 1.5 m section, on the camera side of the wires.
    EXPECT_LT(std::abs(a.centre.y()), 0.75);
    EXPECT_GT(a.centre.z(), -0.55);
    EXPECT_LT(a.centre.z(), 1.1);
    EXPECT_LT(a.centre.x(), spec.planeX);
  }
  std::set<std::uint16_t> ids;
  for (const auto& o : scene.objects) {
    EXPECT_TRUE(ids.insert(o.instanceId).second) << "duplicate id " << o.instanceId;
    EXPECT_NE(o.instanceId, 0);
  }
}

TEST(TrellisGenerator, ApplesNeverInterpenetrateAndClustersTouch) {
  const Scene scene = generateScene(loadPreset("trellis-dense", test::datasets()), 3);
  int touching = 0;
  for (std::size_t i = 0; i < scene.apples.size(); ++i) {
    for (std::size_t j = i + 1; j < scene.apples.size(); ++j) {
      const auto& a = scene.apples[i];
      const auto& b = scene.apples[j];
      const double gap = (a.centre - b.centre).norm() - a.radius - b.radius;
      EXPECT_GT(gap, -0.006) << "apples " << a.instanceId << " and " << b.instanceId << " overlap";
      if (a.cluster >= 0 && a.cluster == b.cluster && gap < 0.004) {
        ++touching;
      }
    }
  }
  EXPECT_GE(touching, 10) << "trellis-dense should have many touching pairs";
  std::set<int> clusters;
  for (const auto& a : scene.apples) {
    if (a.cluster >= 0) {
      clusters.insert(a.cluster);
    }
  }
  EXPECT_GE(clusters.size(), 5U);
}

TEST(TrellisGenerator, DeterministicForASeed) {
  const SceneSpec spec = loadPreset("trellis-demo", test::datasets());
  const Scene a = generateScene(spec, 7);
  const Scene b = generateScene(spec, 7);
  const Scene c = generateScene(spec, 8);
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (std::size_t i = 0; i < a.shapes.size(); ++i) {
    ASSERT_EQ(a.shapes[i].a, b.shapes[i].a) << "shape " << i;
    ASSERT_EQ(a.shapes[i].radii, b.shapes[i].radii) << "shape " << i;
  }
  EXPECT_NE(a.apples[0].centre, c.apples[0].centre);
}

TEST(TrellisGenerator, ImpossibleSpecsFailClearly) {
  SceneSpec spec;
  spec.width = 0.2;
  spec.height = 0.2;
  spec.appleCount = 500;
  spec.leafCount = 0;
  try {
    (void)generateScene(spec, 1);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no room"), std::string::npos) << e.what();
  }
}

/// Leaves whose disc lies within 5 mm of an apple's skin, facing the camera side.
std::size_t leavesLyingOnApples(const Scene& scene) {
  std::size_t n = 0;
  for (const Shape& s : scene.shapes) {
    if (s.kind != ShapeKind::EllipticDisc || scene.objects[s.object].cls != ObjectClass::Leaf) {
      continue;
    }
    for (const AppleTruth& a : scene.apples) {
      const double gap = (s.a.cast<double>() - a.centre).norm() - a.radii.maxCoeff();
      const bool tangent =
          std::abs(s.axes.col(2).cast<double>().dot((s.a.cast<double>() - a.centre).normalized())) > 0.99;
      if (gap > 0.0 && gap < 0.005 && tangent && s.a.x() < a.centre.x()) {
        ++n;
        break;
      }
    }
  }
  return n;
}

TEST(TrellisGenerator, LeavesLieOnApplesAsOftenAsTheSceneSays) {
  SceneSpec spec = loadPreset("trellis-demo", test::datasets());
  spec.leavesOnApples = 1.0;
  const Scene every = generateScene(spec, 4);
  EXPECT_EQ(leavesLyingOnApples(every), every.apples.size()) << "one leaf on each apple";
  spec.leavesOnApples = 0.0;
  EXPECT_EQ(leavesLyingOnApples(generateScene(spec, 4)), 0U) << "other leaves keep clear of apples";
  spec.leavesOnApples = 0.3;
  std::size_t lying = 0;
  std::size_t apples = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const Scene scene = generateScene(spec, seed);
    lying += leavesLyingOnApples(scene);
    apples += scene.apples.size();
  }
  EXPECT_NEAR(static_cast<double>(lying) / static_cast<double>(apples), 0.3, 0.08) << lying << " of " << apples;
}

TEST(TrellisGenerator, SingleApple) {
  const Scene scene = generateScene(loadPreset("single-apple", test::datasets()), 1);
  ASSERT_EQ(scene.apples.size(), 1U);
  EXPECT_APPROX(scene.apples[0].centre, Eigen::Vector3d(0.82, 0.0, 0.35));
  EXPECT_EQ(scene.count(ObjectClass::Leaf), 0U);
}

}  // namespace
}  // namespace pomeseg::sim
