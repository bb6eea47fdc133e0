// Free-space evidence: a sphere whose silhouette the camera saw through is not a fruit; an apple seen on its front,
// or hidden behind a leaf, is.
#include "engine/segmentation/free_space.h"

#include "engine/core/error.h"
#include "engine/core/random.h"
#include "engine/segmentation/free_space_map.h"
#include "engine/segmentation/gpis_component.h"
#include "engine/segmentation/segmentation.h"
#include "engine/segmentation/shape_sampler.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>

namespace pomeseg::segmentation {
namespace {

const Sphere kApple{Eigen::Vector3d(0.0, 0.0, 1.0), 0.04};

/// Points on a grid of rays from the origin (the camera) over ±`halfAngle` rad about `axis`, each ending where
/// `depth` says (NaN: no return).
core::PointCloud raysTo(const std::function<double(const Eigen::Vector3d&)>& depth, double halfAngle = 0.1,
                        const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
  core::PointCloud cloud;
  const Eigen::Vector3d w = axis.normalized();
  const Eigen::Vector3d u = w.unitOrthogonal();
  const Eigen::Vector3d v = w.cross(u);
  const int n = 81;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double ax = -halfAngle + 2.0 * halfAngle * i / (n - 1);
      const double ay = -halfAngle + 2.0 * halfAngle * j / (n - 1);
      const Eigen::Vector3d d = (std::tan(ax) * u + std::tan(ay) * v + w).normalized();
      const double range = depth(d);
      if (std::isfinite(range)) {
        cloud.points.push_back((range * d).cast<float>());
      }
    }
  }
  return cloud;
}

/// Where a ray from the origin enters `s` (NaN: it misses).
double entry(const Eigen::Vector3d& d, const Sphere& s) {
  const double dv = d.dot(s.centre);
  const double disc = s.radius * s.radius - s.centre.squaredNorm() + dv * dv;
  return disc < 0.0 ? NAN : dv - std::sqrt(disc);
}

constexpr double kWall = 1.3;  ///< m: the canopy behind

TEST(FreeSpace, AnAppleSeenOnItsFrontIsNotSeenThrough) {
  const core::PointCloud cloud = raysTo([](const Eigen::Vector3d& d) {
    const double e = entry(d, kApple);
    return std::isfinite(e) ? e : kWall;
  });
  const auto evidence = freeSpaceEvidence({kApple}, cloud, SensorViewpoints{}, FreeSpaceOptions{});
  ASSERT_EQ(evidence.size(), 1U);
  EXPECT_GT(evidence[0].rays, 100);
  EXPECT_EQ(evidence[0].seenThrough, 0);
}

TEST(FreeSpace, ASphereWhereTheCameraSawTheCanopyBehindIsSeenThrough) {
  // Only a small leaf at the sphere's front; the rest of its silhouette shows the wall behind.
  const core::PointCloud cloud = raysTo([](const Eigen::Vector3d& d) {
    const double e = entry(d, kApple);
    const bool leaf = std::isfinite(e) && std::abs(d.x()) < 0.01 && std::abs(d.y()) < 0.01;
    return leaf ? e : kWall;
  });
  const auto evidence = freeSpaceEvidence({kApple}, cloud, SensorViewpoints{}, FreeSpaceOptions{});
  EXPECT_GT(evidence[0].fraction(), 0.7) << evidence[0].seenThrough << " of " << evidence[0].rays;
}

TEST(FreeSpace, AnAppleBehindALeafOrWithoutReturnsIsNotSeenThrough) {
  // The left half of the silhouette hidden by a leaf 10 cm in front, the right half gave no depth (a dark skin).
  const core::PointCloud cloud = raysTo([](const Eigen::Vector3d& d) {
    const double e = entry(d, kApple);
    if (!std::isfinite(e)) {
      return kWall;
    }
    return d.x() < 0.0 ? e - 0.1 : NAN;
  });
  const auto evidence = freeSpaceEvidence({kApple}, cloud, SensorViewpoints{}, FreeSpaceOptions{});
  EXPECT_GT(evidence[0].rays, 50);
  EXPECT_EQ(evidence[0].seenThrough, 0);
}

TEST(FreeSpace, EachPointIsJudgedFromTheCameraOfItsView) {
  // The same apple seen from a camera to its side (view 1): from the origin the points of its side would lie beyond
  // the silhouette's near surface and look like free space.
  const Eigen::Vector3d side(1.0, 0.0, 0.6);
  core::PointCloud cloud = raysTo([](const Eigen::Vector3d& d) {
    const double e = entry(d, kApple);
    return std::isfinite(e) ? e : kWall;
  });
  core::ScalarField view{"view", std::vector<float>(cloud.size(), 0.0F)};
  const Sphere fromSide{kApple.centre - side, kApple.radius};  // the apple relative to the side camera
  const core::PointCloud sideCloud = raysTo(
      [&](const Eigen::Vector3d& d) {
        const double e = entry(d, fromSide);
        return std::isfinite(e) ? e : NAN;
      },
      0.05, fromSide.centre);
  for (const auto& p : sideCloud.points) {
    cloud.points.push_back(p + side.cast<float>());
    view.values.push_back(1.0F);
  }
  cloud.fields.push_back(view);
  SensorViewpoints viewpoints;
  viewpoints.cameraCentres[0] = Eigen::Vector3d::Zero();
  viewpoints.cameraCentres[1] = side;
  const auto evidence = freeSpaceEvidence({kApple}, cloud, viewpoints, FreeSpaceOptions{});
  EXPECT_EQ(evidence[0].seenThrough, 0) << "of " << evidence[0].rays;
  // Judged all from the origin instead, the side view's points land behind the near surface.
  cloud.fields.clear();
  const auto wrong = freeSpaceEvidence({kApple}, cloud, SensorViewpoints{}, FreeSpaceOptions{});
  EXPECT_GT(wrong[0].seenThrough, 0);
}

TEST(FreeSpace, ApplyFreeSpaceDropsOnlyApplesSeenThroughAndKeepsThoseWithoutEvidence) {
  SegmentationResult result;
  result.config.freeSpace.maxSeenThrough = 0.3;
  AppleEstimate real;
  real.id = 1;
  real.centre = kApple.centre;
  real.radius = kApple.radius;
  AppleEstimate phantom = real;
  phantom.id = 2;
  phantom.centre = Eigen::Vector3d(0.06, 0.0, 1.15);  // inside the canopy gap behind the apple's side
  AppleEstimate unseen = real;
  unseen.id = 3;
  unseen.centre = Eigen::Vector3d(0.0, 0.5, 1.0);  // outside the camera's view: no rays, no verdict
  result.apples = {real, phantom, unseen};
  const core::PointCloud cloud = raysTo([](const Eigen::Vector3d& d) {
    const double e = entry(d, kApple);
    return std::isfinite(e) ? e : kWall;
  });
  applyFreeSpace(result, cloud, SensorViewpoints{});
  ASSERT_EQ(result.apples.size(), 2U);
  EXPECT_EQ(result.apples[0].id, 1);
  EXPECT_EQ(result.apples[1].id, 3);
  EXPECT_EQ(result.apples[1].freeSpaceRays, 0);
  ASSERT_EQ(result.warnings.size(), 1U);
  EXPECT_NE(result.warnings[0].find("saw through"), std::string::npos) << result.warnings[0];
  // Off (the threshold 1): measured, nothing dropped.
  SegmentationResult off;
  off.config.freeSpace.maxSeenThrough = 1.0;
  off.apples = {real, phantom};
  applyFreeSpace(off, cloud, SensorViewpoints{});
  EXPECT_EQ(off.apples.size(), 2U);
  EXPECT_GT(off.apples[1].seenThrough, 0.3);
  // An empty cloud or NaN points: no evidence, nothing dropped, no crash.
  SegmentationResult empty;
  empty.config.freeSpace.maxSeenThrough = 0.3;
  empty.apples = {phantom};
  core::PointCloud nan;
  nan.points.assign(10, Eigen::Vector3f::Constant(NAN));
  applyFreeSpace(empty, nan, SensorViewpoints{});
  EXPECT_EQ(empty.apples.size(), 1U);
}

TEST(FreeSpace, ItsSettingsRoundTripAndBadOnesAreNamed) {
  SegmentationConfig config;
  config.freeSpace.margin = 0.03;
  config.freeSpace.maxSeenThrough = 0.4;
  config.shapeFreeSpace.passProbability = 0.5;
  config.shapeFreeSpace.independentRays = 40.0;
  const SegmentationConfig back = segmentationConfigFromJson(segmentationConfigToJson(config), "test");
  EXPECT_DOUBLE_EQ(back.freeSpace.margin, 0.03);
  EXPECT_DOUBLE_EQ(back.freeSpace.maxSeenThrough, 0.4);
  EXPECT_DOUBLE_EQ(back.shapeFreeSpace.passProbability, 0.5);
  EXPECT_DOUBLE_EQ(back.shapeFreeSpace.independentRays, 40.0);
  for (const auto& bad : {nlohmann::json{{"shape_free_space_pass_probability", 0.0}},
                          nlohmann::json{{"shape_free_space_pass_probability", "high"}},
                          nlohmann::json{{"shape_free_space_independent_rays", 0.5}}}) {
    try {
      (void)segmentationConfigFromJson(bad, "cfg.json");
      FAIL() << "accepted " << bad.dump();
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad.begin().key()), std::string::npos) << e.what();
    }
  }
  try {
    (void)segmentationConfigFromJson(nlohmann::json{{"max_seen_through", 1.5}}, "cfg.json");
    FAIL() << "accepted a share above 1";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_seen_through"), std::string::npos) << e.what();
  }
}

// --- The free-space factor of the sphere moves (FreeSpaceMap) ---

FreeSpaceTerm termOn() {
  FreeSpaceTerm t;
  t.passProbability = 0.05;
  return t;
}

/// The apple in front of the canopy, every ray returning.
core::PointCloud appleBeforeTheWall() {
  return raysTo([](const Eigen::Vector3d& d) {
    const double e = entry(d, kApple);
    return std::isfinite(e) ? e : kWall;
  });
}

TEST(FreeSpaceMap, TheTrueSphereIsNotSeenThroughALargerOneAndAWrongPlaceAre) {
  const core::PointCloud cloud = appleBeforeTheWall();
  const FreeSpaceMap map(cloud, SensorViewpoints{}, termOn());
  ASSERT_EQ(map.cameraCount(), 1U);
  const FreeSpaceEvidence truth = map.evidence(kApple);
  EXPECT_GT(truth.rays, 100);
  EXPECT_EQ(truth.seenThrough, 0);
  EXPECT_DOUBLE_EQ(map.logLikelihood(kApple), 0.0);
  // 20 mm larger, with the same front: its rim stands where the camera saw the canopy behind.
  const Sphere larger{Eigen::Vector3d(0.0, 0.0, 1.02), 0.06};
  const FreeSpaceEvidence big = map.evidence(larger);
  EXPECT_GT(big.fraction(), 0.3);
  EXPECT_LT(big.fraction(), 0.7);
  EXPECT_LT(map.logLikelihood(larger), -5.0);
  // Beside the apple, in front of the canopy: seen through everywhere; the factor is capped at independentRays rays.
  const Sphere beside{Eigen::Vector3d(0.07, 0.0, 1.0), 0.02};
  EXPECT_GT(map.evidence(beside).fraction(), 0.95);
  EXPECT_NEAR(map.logLikelihood(beside), termOn().independentRays * std::log(0.05), 1.5);
  // Behind the canopy: the rays ended on the canopy in front of it, no evidence against it.
  const Sphere hidden{Eigen::Vector3d(0.07, 0.0, 1.5), 0.04};
  EXPECT_GT(map.evidence(hidden).rays, 20);
  EXPECT_EQ(map.evidence(hidden).seenThrough, 0);
  // The grid agrees with the exact pass over the points (the post-filter's test) on the core it shares.
  FreeSpaceOptions exact;
  exact.coreFraction = termOn().coreFraction;
  exact.margin = termOn().margin;
  const auto byPoints = freeSpaceEvidence({larger}, cloud, SensorViewpoints{}, exact);
  EXPECT_NEAR(big.fraction(), byPoints[0].fraction(), 0.08);
}

TEST(FreeSpaceMap, NoReturnsOffOrEmptyGiveNoEvidence) {
  const core::PointCloud none = raysTo([](const Eigen::Vector3d&) { return NAN; });
  EXPECT_EQ(FreeSpaceMap(none, SensorViewpoints{}, termOn()).cameraCount(), 0U);
  EXPECT_DOUBLE_EQ(FreeSpaceMap(none, SensorViewpoints{}, termOn()).logLikelihood(kApple), 0.0);
  const core::PointCloud cloud = appleBeforeTheWall();
  FreeSpaceTerm offTerm;
  offTerm.passProbability = 1.0;
  const FreeSpaceMap off(cloud, SensorViewpoints{}, offTerm);
  EXPECT_EQ(off.cameraCount(), 0U);
  EXPECT_DOUBLE_EQ(off.logLikelihood(Sphere{Eigen::Vector3d(0.07, 0.0, 1.0), 0.02}), 0.0);
  // A camera inside the sphere, or a sphere behind the camera: no silhouette, no evidence.
  const FreeSpaceMap map(cloud, SensorViewpoints{}, termOn());
  EXPECT_EQ(map.evidence(Sphere{Eigen::Vector3d::Zero(), 0.05}).rays, 0);
  EXPECT_EQ(map.evidence(Sphere{Eigen::Vector3d(0.0, 0.0, -1.0), 0.04}).rays, 0);
  // NaN points are skipped, not binned.
  core::PointCloud withNan = cloud;
  withNan.points.push_back(Eigen::Vector3f(NAN, 0.0F, 1.0F));
  EXPECT_EQ(FreeSpaceMap(withNan, SensorViewpoints{}, termOn()).evidence(kApple).rays, map.evidence(kApple).rays);
}

/// A cap of the apple within `polarDegrees` of the point facing the camera, cut into parts of four points.
std::vector<PartObservation> capOfTheApple(double polarDegrees) {
  std::vector<PartObservation> parts;
  const double maxPolar = polarDegrees * std::numbers::pi / 180.0;
  std::uint32_t id = 0;
  for (int ring = 0; ring <= 2; ++ring) {
    const double polar = maxPolar * ring / 2.0;
    const int around = ring == 0 ? 1 : 6 * ring;
    for (int k = 0; k < around; ++k) {
      const double azimuth = 2.0 * std::numbers::pi * k / around;
      PartObservation part;
      part.part = id++;
      for (int q = 0; q < 4; ++q) {
        const double p = std::max(0.0, polar + (q % 2 == 0 ? 0.03 : -0.03));
        const double a = azimuth + (q < 2 ? 0.2 : -0.2);
        const Eigen::Vector3d outward(std::sin(p) * std::cos(a), std::sin(p) * std::sin(a), -std::cos(p));
        part.points.push_back(kApple.centre + kApple.radius * outward);
      }
      part.centroid = part.points.front();
      part.normal = (part.centroid - kApple.centre).normalized();
      parts.push_back(std::move(part));
    }
  }
  return parts;
}

struct RadiusPosterior {
  double mean = 0.0;
  double upper = 0.0;  ///< 95th percentile
};

RadiusPosterior sampleRadius(const PartObservationSet& set, const ShapePrior& prior, std::uint64_t seed) {
  GpisComponent component(prior.model, set);
  for (std::uint32_t i = 0; i < set.size(); ++i) {
    component.add(i);
  }
  core::Rng rng(seed);
  ShapeMoves moves;
  std::vector<double> radii;
  for (int i = 0; i < 6000; ++i) {
    sampleSphere(component, prior, rng, 2, moves);
    if (i >= 1000) {
      radii.push_back(component.sphere().radius);
    }
  }
  std::sort(radii.begin(), radii.end());
  RadiusPosterior out;
  for (const double r : radii) {
    out.mean += r / static_cast<double>(radii.size());
  }
  out.upper = radii[radii.size() * 95 / 100];
  return out;
}

TEST(FreeSpaceMap, InTheSphereMovesItKeepsAPartlySeenFruitFromGrowingWhereTheCameraSawPast) {
  // A 25° cap leaves the radius loose: larger spheres through the same cap fit it as well.
  const PartObservationSet set(capOfTheApple(25.0), GpisModel{});
  ShapePrior prior;
  prior.centreVolume = 1e-3;
  const RadiusPosterior without = sampleRadius(set, prior, 11);
  const core::PointCloud cloud = appleBeforeTheWall();
  prior.freeSpace = std::make_shared<const FreeSpaceMap>(cloud, SensorViewpoints{}, termOn());
  const RadiusPosterior with = sampleRadius(set, prior, 11);
  std::cout << "[ measured ] radius mean / 95th percentile, mm: without free space " << without.mean * 1000 << " / "
            << without.upper * 1000 << ", with " << with.mean * 1000 << " / " << with.upper * 1000 << " (truth "
            << kApple.radius * 1000 << ")\n";
  // Spheres larger than the apple put their rim where the camera saw the canopy: the posterior loses them (smaller
  // ones stay as likely as the cap and the radius prior say: the parts cover only the cap).
  EXPECT_LT(with.upper, without.upper - 0.002);
  EXPECT_LT(with.mean, without.mean - 0.002);
  EXPECT_LT(with.upper, kApple.radius + 0.004);
  EXPECT_GT(with.upper, kApple.radius);  // the truth stays inside the interval
}

}  // namespace
}  // namespace pomeseg::segmentation
