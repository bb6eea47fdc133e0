// segmentParts end to end on synthetic supervoxels: two touching apples among leaves, the
// baseline, degenerate inputs, the stop token, configuration and the run-folder outputs.
#include "engine/segmentation/segmentation.h"

#include "engine/core/error.h"
#include "engine/core/progress.h"
#include "engine/eval/detection_metrics.h"
#include "engine/segmentation/synthetic_parts.h"
#include "tests/support/eigen_matchers.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <fstream>
#include <numbers>
#include <numeric>
#include <set>

namespace pomeseg::segmentation {
namespace {

/// Two apples 90 mm apart (radii 35–45 mm: touching or nearly) with leaf patches around them.
SyntheticField twoApples(int voxelsPerPart = 12) {
  SyntheticFieldOptions options;
  options.parts = 40;
  options.voxelsPerPart = voxelsPerPart;
  options.leafShare = 0.25;
  options.appleSpacing = 0.09;
  options.seed = 5;
  return makeSyntheticField(options);
}

SegmentationConfig quickConfig() {
  SegmentationConfig c;
  c.sampler.sweeps = 60;
  c.sampler.burnIn = 20;
  c.sampler.chains = 2;
  return c;
}

const AppleEstimate* nearest(const std::vector<AppleEstimate>& apples, const Sphere& truth) {
  const AppleEstimate* best = nullptr;
  for (const auto& a : apples) {
    if (best == nullptr || (a.centre - truth.centre).norm() < (best->centre - truth.centre).norm()) {
      best = &a;
    }
  }
  return best;
}

TEST(SegmentParts, TwoTouchingApplesAreSegmentedCorrectly) {
  const SyntheticField field = twoApples();
  ASSERT_EQ(field.apples.size(), 2U);
  const SegmentationResult r =
      segmentParts(field.parts, field.map, SensorViewpoints{field.viewpoint, {}}, quickConfig());
  ASSERT_EQ(r.apples.size(), 2U) << (r.warnings.empty() ? "" : r.warnings.front());
  std::set<int> used;
  for (std::size_t t = 0; t < field.apples.size(); ++t) {
    const AppleEstimate* a = nearest(r.apples, field.apples[t]);
    ASSERT_NE(a, nullptr);
    EXPECT_TRUE(used.insert(a->id).second) << "both apples matched one estimate";
    EXPECT_LT((a->centre - field.apples[t].centre).norm(), 0.005) << "apple " << t;
    EXPECT_NEAR(a->radius, field.apples[t].radius, 0.003) << "apple " << t;
    EXPECT_LE(a->radiusLow, a->radius);
    EXPECT_GE(a->radiusHigh, a->radius);
    EXPECT_GE(a->probability, 0.85);
    // Its parts are this apple's parts: all of them belong to it, and most of the apple is there.
    int truthParts = 0;
    for (const auto apple : field.partApple) {
      truthParts += apple == static_cast<std::int32_t>(t) ? 1 : 0;
    }
    for (const auto p : a->partIds) {
      EXPECT_EQ(field.partApple[p], static_cast<std::int32_t>(t)) << "part " << p << " of apple " << t;
    }
    EXPECT_GE(static_cast<int>(a->partIds.size()), truthParts * 8 / 10);
  }
  // Entropy and background probability are defined for every part.
  ASSERT_EQ(r.posterior.entropy.size(), field.parts.parts.size());
  std::size_t certain = 0;
  for (std::size_t i = 0; i < r.posterior.entropy.size(); ++i) {
    EXPECT_LE(r.posterior.entropy[i], std::log2(static_cast<double>(r.posterior.objects.size()) + 2.0) + 1e-9);
    certain += r.posterior.entropy[i] < 0.1 ? 1 : 0;
    EXPECT_GE(r.posterior.associationProbability[i], 0.9) << "part " << i;
  }
  // Most parts' association is certain (27 of 40 here); the rest are in doubt by a few samples, in which they sit where
  // the apples touch or split off as a fragment too small to be an apple (read as background).
  EXPECT_GE(certain, r.posterior.entropy.size() * 3 / 5);
  EXPECT_LT(certain, r.posterior.entropy.size()) << "touching apples leave some parts in doubt";
  ASSERT_EQ(r.surfaces.size(), 2U);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(SegmentParts, BaselineFindsTheSameTwoApplesOnTheRedPoints) {
  const SyntheticField field = twoApples(60);  // the baseline clusters points: a map as dense as a real one
  core::PointCloud red;
  for (std::size_t i = 0; i < field.map.size(); ++i) {
    if (field.map.colors[i].r > 150) {
      red.points.push_back(field.map.points[i]);
      red.colors.push_back(field.map.colors[i]);
    }
  }
  red.width = static_cast<std::uint32_t>(red.size());
  SegmentationConfig config = quickConfig();
  config.method = "baseline";
  const SegmentationResult r = segmentParts(field.parts, red, SensorViewpoints{field.viewpoint, {}}, config);
  EXPECT_EQ(r.method, "baseline");
  ASSERT_EQ(r.apples.size(), 2U);
  for (const auto& truth : field.apples) {
    const AppleEstimate* a = nearest(r.apples, truth);
    EXPECT_LT((a->centre - truth.centre).norm(), 0.006);
    EXPECT_NEAR(a->radius, truth.radius, 0.004);
  }
}

TEST(SegmentParts, TheBaselineGetsDpGpissFiltersASphereInFrontOfItsSurfaceIsNoApple) {
  const SyntheticField field = twoApples(60);
  core::PointCloud red;
  for (std::size_t i = 0; i < field.map.size(); ++i) {
    if (field.map.colors[i].r > 150) {
      red.points.push_back(field.map.points[i]);
      red.colors.push_back(field.map.colors[i]);
    }
  }
  red.width = static_cast<std::uint32_t>(red.size());
  SegmentationConfig config = quickConfig();
  config.method = "baseline";
  // Seen from the other side, the same caps are bowls: each sphere lies between the sensor and its surface.
  const Eigen::Vector3d behind = 2.0 * field.apples[0].centre - field.viewpoint;
  const SegmentationResult flipped = segmentParts(field.parts, red, SensorViewpoints{behind, {}}, config);
  EXPECT_TRUE(flipped.apples.empty());
  ASSERT_FALSE(flipped.warnings.empty());
  EXPECT_NE(flipped.warnings.back().find("in front of the surface"), std::string::npos);
  // And the reporting radius window applies to it as to DP-GPIS.
  config.maxReportedRadius = 0.03;
  const SegmentationResult small = segmentParts(field.parts, red, SensorViewpoints{field.viewpoint, {}}, config);
  for (const auto& a : small.apples) {
    EXPECT_LE(a.radius, 0.03);
  }
  EXPECT_LT(small.apples.size(), 2U) << "the 35-45 mm apples are outside the window";
}

/// Parts on a sphere's camera-facing cap (outward normals), or on a flat patch in front of it (normals all along -x).
std::vector<PartObservation> capParts(const Eigen::Vector3d& centre, double radius, bool flat) {
  std::vector<PartObservation> parts;
  for (int i = -2; i <= 2; ++i) {
    for (int k = -2; k <= 2; ++k) {
      PartObservation o;
      o.part = static_cast<std::uint32_t>(parts.size());
      const Eigen::Vector3d dir = Eigen::Vector3d(-1.0, 0.25 * i, 0.25 * k).normalized();
      o.centroid = flat ? Eigen::Vector3d(centre.x() - radius, centre.y() + 0.012 * i, centre.z() + 0.012 * k)
                        : Eigen::Vector3d(centre + radius * dir);
      o.normal = flat ? Eigen::Vector3d(-1.0, 0.0, 0.0) : dir;
      o.points = {o.centroid, o.centroid + 0.001 * Eigen::Vector3d::UnitY()};
      parts.push_back(o);
    }
  }
  return parts;
}

TEST(SegmentParts, TheShapeFilterKeepsSphericalCapsAndDropsFlatPatches) {
  const Eigen::Vector3d centre(0.85, 0.0, 0.3);
  std::vector<std::uint32_t> all(25);
  std::iota(all.begin(), all.end(), 0U);
  const SegmentationConfig config;
  AppleEstimate cap;
  cap.centre = centre;
  cap.radius = 0.04;
  measureSphereFit(capParts(centre, 0.04, false), all, cap);
  EXPECT_NEAR(cap.normalAgreement, 1.0, 1e-9);
  EXPECT_LT(cap.fitRms, 0.001);
  EXPECT_TRUE(looksLikeASphere(cap, config));
  // A flat patch of leaves 5 cm across, "fitted" by the same sphere: its corners stand off it, its normals do not
  // spread out like a sphere's.
  AppleEstimate patch = cap;
  measureSphereFit(capParts(centre, 0.04, true), all, patch);
  EXPECT_GT(patch.fitRms, config.maxFitRms);
  EXPECT_FALSE(looksLikeASphere(patch, config));
  // Normals pointing inwards (a concave bowl) disagree entirely.
  auto bowl = capParts(centre, 0.04, false);
  for (auto& o : bowl) {
    o.normal = -o.normal;
  }
  AppleEstimate concave = cap;
  measureSphereFit(bowl, all, concave);
  EXPECT_NEAR(concave.normalAgreement, -1.0, 1e-9);
  EXPECT_FALSE(looksLikeASphere(concave, config));
}

/// Parts tiling the directions of a sphere with polar angle (from −x) up to `maxPolarDegrees`: 4 points each, 10°
/// apart.
std::vector<PartObservation> tiledParts(const Eigen::Vector3d& centre, double radius, double maxPolarDegrees) {
  std::vector<PartObservation> parts;
  const double step = 10.0 * std::numbers::pi / 180.0;
  for (double polar = 0.0; polar <= maxPolarDegrees * std::numbers::pi / 180.0 + 1e-9; polar += 2.0 * step) {
    const int around =
        polar < 1e-9 ? 1 : static_cast<int>(std::ceil(2.0 * std::numbers::pi * std::sin(polar) / (2.0 * step)));
    for (int k = 0; k < around; ++k) {
      const double azimuth = 2.0 * std::numbers::pi * k / around;
      PartObservation o;
      o.part = static_cast<std::uint32_t>(parts.size());
      const auto direction = [&](double p, double a) {
        return Eigen::Vector3d(-std::cos(p), std::sin(p) * std::cos(a), std::sin(p) * std::sin(a));
      };
      o.centroid = centre + radius * direction(polar, azimuth);
      o.normal = direction(polar, azimuth);
      for (const auto& [dp, da] : {std::pair{step, 0.0}, std::pair{-step, 0.0}, std::pair{0.0, step}}) {
        const double p = std::abs(polar + dp);
        o.points.push_back(centre + radius * direction(p, azimuth + (polar > 1e-9 ? da / std::sin(polar) : da)));
      }
      o.points.push_back(o.centroid);
      parts.push_back(std::move(o));
    }
  }
  return parts;
}

TEST(SegmentParts, TheSeenFractionIsTheShareOfTheSphereItsPartsCover) {
  const Eigen::Vector3d centre(0.85, 0.0, 0.3);
  for (const double polar : {180.0, 90.0, 60.0, 30.0}) {
    const auto parts = tiledParts(centre, 0.04, polar);
    std::vector<std::uint32_t> all(parts.size());
    std::iota(all.begin(), all.end(), 0U);
    AppleEstimate apple;
    apple.centre = centre;
    apple.radius = 0.04;
    measureSphereFit(parts, all, apple);
    // The rings are 20° apart and the parts' points reach 10° past the last one: a cap of polar angle θ covers
    // (1 − cos θ) / 2 of the sphere.
    const double lastRing = 20.0 * std::floor(polar / 20.0 + 1e-9);
    const double reach = std::min(180.0, lastRing + 10.0) * std::numbers::pi / 180.0;
    EXPECT_NEAR(apple.seenFraction, (1.0 - std::cos(reach)) / 2.0, 0.05) << "parts up to " << polar << "°";
  }
  AppleEstimate none;
  measureSphereFit({}, {}, none);
  EXPECT_EQ(none.seenFraction, 0.0);
}

TEST(SegmentParts, NoPartsGiveNoApplesAndSayWhy) {
  const SegmentationResult r =
      segmentParts(perception::PartSet{}, core::PointCloud{}, SensorViewpoints{}, quickConfig());
  EXPECT_TRUE(r.apples.empty());
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("no parts"), std::string::npos);
  const test::TempDir dir;
  writeSegmentation(dir.path(), r, nlohmann::json{{"parts", nlohmann::json::array()}});
  const auto apples = eval::readApples(dir / "apples.json");
  EXPECT_TRUE(apples.empty());
}

TEST(SegmentParts, OnePartIsNotAnApple) {
  SyntheticField field = twoApples();
  field.parts.parts.resize(1);
  const SegmentationResult r =
      segmentParts(field.parts, field.map, SensorViewpoints{field.viewpoint, {}}, quickConfig());
  EXPECT_TRUE(r.apples.empty());
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("no apples"), std::string::npos);
  ASSERT_EQ(r.posterior.entropy.size(), 1U);
  EXPECT_EQ(r.posterior.object[0], -1);
}

TEST(SegmentParts, OnlyLeavesGiveNoApples) {
  for (const std::uint64_t seed : {1U, 2U, 3U, 4U}) {
    SyntheticFieldOptions options;
    options.parts = 40;
    options.leafShare = 1.0;
    options.seed = seed;
    const SyntheticField leaves = makeSyntheticField(options);
    ASSERT_TRUE(leaves.apples.empty());
    const SegmentationResult r =
        segmentParts(leaves.parts, leaves.map, SensorViewpoints{leaves.viewpoint, {}}, quickConfig());
    EXPECT_TRUE(r.apples.empty()) << r.apples.size() << " apples among leaves, seed " << seed;
    ASSERT_FALSE(r.warnings.empty());
    EXPECT_NE(r.warnings.front().find("no apples"), std::string::npos);
  }
}

TEST(SegmentParts, StopRequestCancelsWithinASweep) {
  const SyntheticField field = twoApples();
  SegmentationConfig config = quickConfig();
  config.sampler.sweeps = 100000;
  std::stop_source stop;
  std::atomic<int> samples = 0;  // the sink is called from every chain's thread
  EXPECT_THROW(
      (void)segmentParts(field.parts, field.map, SensorViewpoints{field.viewpoint, {}}, config, {}, stop.get_token(),
                         [&](const Sample&) {
                           if (++samples == 5) {
                             stop.request_stop();
                           }
                         }),
      core::Cancelled);
  EXPECT_LT(samples, 10);
}

TEST(SegmentParts, ProgressIsMonotoneAndEndsAtOne) {
  struct Recorder final : core::ProgressSink {
    std::vector<double> fractions;
    std::mutex m;
    void report(std::string_view, double f, std::string_view) override {
      const std::lock_guard lock(m);
      fractions.push_back(f);
    }
  } recorder;
  const SyntheticField field = twoApples();
  SegmentationConfig config = quickConfig();
  config.sampler.threads = 1;  // one chain at a time: the relayed fraction is monotone
  (void)segmentParts(field.parts, field.map, SensorViewpoints{field.viewpoint, {}}, config,
                     core::Progress(recorder, "segment"));
  ASSERT_GT(recorder.fractions.size(), 10U);
  EXPECT_TRUE(std::is_sorted(recorder.fractions.begin(), recorder.fractions.end()));
  EXPECT_DOUBLE_EQ(recorder.fractions.back(), 1.0);
}

TEST(SegmentParts, WritesTheRunFolderFiles) {
  const SyntheticField field = twoApples();
  const SegmentationResult r =
      segmentParts(field.parts, field.map, SensorViewpoints{field.viewpoint, {}}, quickConfig());
  nlohmann::json parts = nlohmann::json::array();
  for (const auto& p : field.parts.parts) {
    parts.push_back({{"id", p.id}});
  }
  const test::TempDir dir;
  writeSegmentation(dir.path(), r, nlohmann::json{{"parts", parts}});
  const auto apples = eval::readApples(dir / "apples.json");
  ASSERT_EQ(apples.size(), r.apples.size());
  std::ifstream in(dir / "segmentation.json");
  const auto seg = nlohmann::json::parse(in);
  EXPECT_EQ(seg.at("method"), "dp-gpis");
  ASSERT_EQ(seg.at("parts").size(), field.parts.parts.size());
  for (const auto& p : seg.at("parts")) {
    EXPECT_TRUE(p.contains("entropy"));
    EXPECT_TRUE(p.contains("cluster"));
    EXPECT_TRUE(p.contains("apple"));
    EXPECT_TRUE(p.contains("background_probability"));
  }
  EXPECT_EQ(seg.at("samples").at("traces").size(), 2U);
  EXPECT_EQ(seg.at("objects").size(), r.apples.size());
  EXPECT_FALSE(seg.at("coassociation").empty());
  for (const auto& a : r.apples) {
    EXPECT_TRUE(std::filesystem::exists(dir / "surfaces" / (std::to_string(a.id) + ".ply")));
  }
}

TEST(SegmentationConfig, RoundTripsAndRejectsBadSettings) {
  SegmentationConfig c;
  c.sampler.sweeps = 77;
  c.method = "baseline";
  c.minPartsPerObject = 4;
  c.minPointsPerObject = 55;
  const SegmentationConfig back = segmentationConfigFromJson(segmentationConfigToJson(c), "test");
  EXPECT_EQ(back.sampler.sweeps, 77);
  EXPECT_EQ(back.method, "baseline");
  EXPECT_EQ(back.minPartsPerObject, 4);
  EXPECT_EQ(back.minPointsPerObject, 55U);
  EXPECT_THROW((void)segmentationConfigFromJson(nlohmann::json{{"min_points_per_object", -1}}, "cfg.json"),
               core::InputError);
  EXPECT_THROW((void)segmentationConfigFromJson(nlohmann::json{{"min_points_per_object", 2.5}}, "cfg.json"),
               core::InputError);
  EXPECT_THROW((void)segmentationConfigFromJson(nlohmann::json{{"sweepz", 3}}, "cfg.json"), core::InputError);
  EXPECT_THROW((void)segmentationConfigFromJson(nlohmann::json{{"method", "kmeans"}}, "cfg.json"), core::InputError);
  EXPECT_THROW((void)segmentationConfigFromJson(nlohmann::json{{"sweeps", -1}}, "cfg.json"), core::InputError);
  EXPECT_THROW((void)segmentationConfigFromJson(nlohmann::json{{"concentration", "a lot"}}, "cfg.json"),
               core::InputError);
  EXPECT_THROW((void)segmentationConfigFromJson(nlohmann::json::array(), "cfg.json"), core::InputError);
  try {
    (void)segmentationConfigFromJson(nlohmann::json{{"sweepz", 3}}, "cfg.json");
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sweepz"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cfg.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace pomeseg::segmentation

namespace pomeseg::segmentation {
namespace {

TEST(PartViewpoints, NormalsFaceTheCameraThatSawThePart) {
  // Two parts with the same unoriented normal (+x), one seen from a camera at +x (view 3), the
  // other from a camera at −x (view 7): the normals must point to their own cameras.
  perception::PartSet parts;
  core::PointCloud map;
  std::vector<float> views;
  for (std::uint32_t i = 0; i < 2; ++i) {
    perception::Part part;
    part.id = i;
    part.centroid = Eigen::Vector3f(0.0F, 0.1F * static_cast<float>(i), 0.5F);
    part.normal = Eigen::Vector3f::UnitX();
    for (int k = 0; k < 3; ++k) {
      part.points.push_back(static_cast<std::uint32_t>(map.points.size()));
      map.points.push_back(part.centroid);
      views.push_back(i == 0 ? 3.0F : 7.0F);
    }
    parts.parts.push_back(part);
  }
  map.fields.push_back({"view", views});
  SensorViewpoints viewpoints;
  viewpoints.fallback = Eigen::Vector3d(0, 0, -1);
  viewpoints.cameraCentres = {{3, Eigen::Vector3d(1, 0, 0.5)}, {7, Eigen::Vector3d(-1, 0.1, 0.5)}};
  const auto where = partViewpoints(parts, map, viewpoints);
  ASSERT_EQ(where.size(), 2U);
  EXPECT_EQ(where[0], Eigen::Vector3d(1, 0, 0.5));
  EXPECT_APPROX_WITHIN(where[1], Eigen::Vector3d(-1, 0.1, 0.5), 1e-12);
  const auto observations = observationsFromParts(parts, where);
  EXPECT_GT(observations[0].normal.x(), 0.99);
  EXPECT_LT(observations[1].normal.x(), -0.99);
  // Without a view field (one cloud) every part uses the fallback.
  map.fields.clear();
  const auto fallback = partViewpoints(parts, map, viewpoints);
  EXPECT_EQ(fallback[0], viewpoints.fallback);
  EXPECT_EQ(fallback[1], viewpoints.fallback);
  // Unknown view numbers fall back too; an empty viewpoint list does not crash.
  map.fields.push_back({"view", std::vector<float>(6, 42.0F)});
  EXPECT_EQ(partViewpoints(parts, map, viewpoints)[0], viewpoints.fallback);
  EXPECT_EQ(observationsFromParts(parts, std::vector<Eigen::Vector3d>{}).size(), 2U);
}

}  // namespace
}  // namespace pomeseg::segmentation
