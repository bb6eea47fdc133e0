// Posterior summaries from hand-made samples: label switching, the Binder point estimate,
// entropy, object statistics and the credible interval.
#include "engine/segmentation/posterior.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pomeseg::segmentation {
namespace {

Sample makeSample(std::vector<std::int32_t> assignment, std::vector<Sphere> spheres) {
  Sample s;
  s.assignment = std::move(assignment);
  s.spheres = std::move(spheres);
  s.components = static_cast<int>(s.spheres.size());
  s.sizes.assign(s.spheres.size(), 0);
  for (const auto a : s.assignment) {
    if (a >= 0) {
      ++s.sizes[static_cast<std::size_t>(a)];
    }
  }
  return s;
}

const Sphere kA{Eigen::Vector3d(0, 0, 0.5), 0.04};
const Sphere kB{Eigen::Vector3d(0.1, 0, 0.5), 0.038};

TEST(Posterior, LabelSwitchingDoesNotInflateEntropy) {
  // The same partition with the labels swapped in every other sample.
  std::vector<Sample> samples;
  for (int t = 0; t < 10; ++t) {
    if (t % 2 == 0) {
      samples.push_back(makeSample({0, 0, 0, 1, 1, 1, -1}, {kA, kB}));
    } else {
      samples.push_back(makeSample({1, 1, 1, 0, 0, 0, -1}, {kB, kA}));
    }
  }
  const Posterior p = summarise(samples, 7, 3);
  ASSERT_EQ(p.objects.size(), 2U);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_NEAR(p.entropy[i], 0.0, 1e-12) << "part " << i;
  }
  EXPECT_EQ(p.object[6], -1);
  EXPECT_DOUBLE_EQ(p.backgroundProbability[6], 1.0);
  for (const auto& o : p.objects) {
    EXPECT_DOUBLE_EQ(o.probability, 1.0);
    EXPECT_NEAR(o.radiusStd, 0.0, 1e-15);
  }
  // Co-association: 1 within a fruit, absent (< 0.01) across.
  for (const auto& [i, j, prob] : p.coassociation) {
    EXPECT_TRUE((i < 3) == (j < 3)) << i << "," << j;
    EXPECT_FLOAT_EQ(prob, 1.0F);
  }
  EXPECT_EQ(p.coassociation.size(), 6U);
}

TEST(Posterior, AnUncertainPartHasOneBitAndCertainOnesNone) {
  // Part 3 joins fruit A in half the samples and fruit B in the other half.
  std::vector<Sample> samples;
  for (int t = 0; t < 8; ++t) {
    const std::int32_t p3 = t % 2 == 0 ? 0 : 1;
    samples.push_back(makeSample({0, 0, 0, p3, 1, 1, 1}, {kA, kB}));
  }
  const Posterior p = summarise(samples, 7, 3);
  EXPECT_NEAR(p.entropy[3], 1.0, 1e-12);
  for (const std::size_t i : {0U, 1U, 2U, 4U, 5U, 6U}) {
    EXPECT_NEAR(p.entropy[i], 0.0, 1e-12);
  }
}

TEST(Posterior, PointEstimateMinimisesBinderLoss) {
  // Seven samples merge the two fruits' parts {0,1,2} and {3,4,5} apart, three merge them all:
  // the split partition is the Binder-optimal one.
  std::vector<Sample> samples;
  for (int t = 0; t < 7; ++t) {
    samples.push_back(makeSample({0, 0, 0, 1, 1, 1}, {kA, kB}));
  }
  for (int t = 0; t < 3; ++t) {
    samples.push_back(makeSample({0, 0, 0, 0, 0, 0}, {kA}));
  }
  const Posterior p = summarise(samples, 6, 3);
  ASSERT_GE(p.chosenSample, 0);
  EXPECT_LT(p.chosenSample, 7);
  EXPECT_EQ(p.objects.size(), 2U);
  EXPECT_NE(p.cluster[0], p.cluster[3]);
  // A merged fruit spans both clusters evenly, so it stands for neither ("another fruit"): every
  // part is in its own cluster 70% of the time, elsewhere 30%, symmetrically.
  const double h = -(0.7 * std::log2(0.7) + 0.3 * std::log2(0.3));
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(p.entropy[i], h, 1e-9) << "part " << i;
  }
}

TEST(Posterior, ObjectsNeedTheMinimumNumberOfParts) {
  std::vector<Sample> samples(4, makeSample({0, 0, 1, 1, 1, -1}, {kA, kB}));
  const Posterior p = summarise(samples, 6, 3);
  ASSERT_EQ(p.objects.size(), 1U);
  EXPECT_EQ(p.objects[0].parts, (std::vector<std::uint32_t>{2, 3, 4}));
  EXPECT_EQ(p.object[0], -1);  // in a two-part cluster: no object
  EXPECT_EQ(p.cluster[0], 0);
  EXPECT_EQ(p.cluster[5], -1);
}

TEST(Posterior, ApplePositionStatisticsAndCredibleInterval) {
  std::vector<Sample> samples;
  for (int t = 0; t < 21; ++t) {
    Sphere s = kA;
    s.radius = 0.035 + 0.0005 * t;  // 35 .. 45 mm, uniform
    s.centre.x() = 0.001 * (t - 10);
    samples.push_back(makeSample({0, 0, 0, 0}, {s}));
  }
  // In the last five samples the fruit has shrunk to two parts: it does not exist there.
  for (int t = 0; t < 5; ++t) {
    samples.push_back(makeSample({0, 0, -1, -1}, {kA}));
  }
  const Posterior p = summarise(samples, 4, 3);
  ASSERT_EQ(p.objects.size(), 1U);
  const ObjectEstimate& o = p.objects[0];
  EXPECT_NEAR(o.probability, 21.0 / 26.0, 1e-12);
  EXPECT_NEAR(o.radius, 0.040, 1e-12);
  EXPECT_NEAR(o.radiusLow, 0.0355, 1e-9);
  EXPECT_NEAR(o.radiusHigh, 0.0445, 1e-9);
  EXPECT_NEAR(o.centre.x(), 0.0, 1e-12);
  EXPECT_NEAR(o.centreStd.x(), std::sqrt(770.0 / 20.0) * 0.001, 1e-9);  // Σ (t−10)² over 0..20 = 770
  EXPECT_NEAR(o.radiusStd, 0.5 * o.centreStd.x(), 1e-9);
}

TEST(Posterior, TheFramesOwnErrorWidensTheCentreIntervalsAndNotTheRadius) {
  // A fruit that never moves: its centre interval in the map's frame is a point; with the frame's error of 2 mm per
  // axis the centre in the base frame has a normal interval of ±1.645 σ (90 %) and ±0.674 σ (50 %).
  std::vector<Sample> samples(40, makeSample({0, 0, 0}, {kA}));
  const Posterior inMap = summarise(samples, 3, 3);
  const Posterior inBase = summarise(samples, 3, 3, 0.002);
  ASSERT_EQ(inMap.objects.size(), 1U);
  ASSERT_EQ(inBase.objects.size(), 1U);
  const ObjectEstimate& m = inMap.objects[0];
  const ObjectEstimate& b = inBase.objects[0];
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(m.centreHigh[axis] - m.centreLow[axis], 0.0, 1e-12);
    EXPECT_NEAR(b.centreHigh[axis] - kA.centre[axis], 1.645 * 0.002, 0.0002) << "axis " << axis;
    EXPECT_NEAR(kA.centre[axis] - b.centreLow[axis], 1.645 * 0.002, 0.0002) << "axis " << axis;
    EXPECT_NEAR(b.centreQ75[axis] - b.centreQ25[axis], 2.0 * 0.674 * 0.002, 0.0002) << "axis " << axis;
    EXPECT_NEAR(b.centreStd[axis], 0.002, 1e-12);
  }
  EXPECT_NEAR(b.centre.x(), m.centre.x(), 1e-12) << "the point estimate does not move";
  EXPECT_EQ(b.radiusLow, m.radiusLow);
  EXPECT_EQ(b.radiusHigh, m.radiusHigh);
}

const Sphere kC{Eigen::Vector3d(0.2, 0, 0.5), 0.041};

TEST(Posterior, FruitTooSmallToBeAnAppleAreReadAsBackground) {
  // Labels: 0 = three parts of 40 points (an apple, sphere kB), 1 = three tiny parts (clutter by points), 2 = two parts
  // (clutter by parts); part 8 in the background.
  const Sample s = makeSample({1, 1, 1, 0, 0, 0, 2, 2, -1}, {kB, kA, kC});
  SummaryOptions options;
  options.minParts = 3;
  options.minPoints = 30;
  options.partPoints = {3, 4, 5, 40, 40, 40, 50, 50, 10};
  const std::vector<Sample> kept = withoutClutter({s}, options);
  ASSERT_EQ(kept.size(), 1U);
  EXPECT_EQ(kept[0].assignment, (std::vector<std::int32_t>{-1, -1, -1, 0, 0, 0, -1, -1, -1}));
  EXPECT_EQ(kept[0].components, 1);
  EXPECT_EQ(kept[0].sizes, (std::vector<std::int32_t>{3}));
  ASSERT_EQ(kept[0].spheres.size(), 1U);
  EXPECT_EQ(kept[0].spheres[0].radius, kB.radius);

  const Posterior p = summarise(std::vector<Sample>(4, s), 9, options);
  ASSERT_EQ(p.objects.size(), 1U);
  EXPECT_DOUBLE_EQ(p.objects[0].radius, kB.radius);
  for (const std::size_t clutter : {0U, 1U, 2U, 6U, 7U}) {
    EXPECT_EQ(p.cluster[clutter], -1) << "part " << clutter;
    EXPECT_DOUBLE_EQ(p.backgroundProbability[clutter], 1.0) << "part " << clutter;
    EXPECT_DOUBLE_EQ(p.associationProbability[clutter], 1.0) << "part " << clutter;
  }
  EXPECT_TRUE(p.coassociation.size() == 3U) << "only the apple's three pairs";

  // Without per-part points only the part count applies: the tiny fruit is an apple again.
  options.partPoints.clear();
  const std::vector<Sample> byParts = withoutClutter({s}, options);
  EXPECT_EQ(byParts[0].assignment, (std::vector<std::int32_t>{0, 0, 0, 1, 1, 1, -1, -1, -1}));
  EXPECT_EQ(byParts[0].spheres[0].radius, kA.radius) << "relabelled in order of first appearance";
}

TEST(Posterior, ClutterIsCountedFromTheAssignmentNotFromTheSampleSizes) {
  Sample bare;  // no sizes, and a label beyond the components: read as background, not a crash
  bare.assignment = {0, 0, 0, 5, -1};
  bare.spheres = {kA};
  bare.components = 1;
  SummaryOptions options;
  options.minParts = 3;
  const std::vector<Sample> kept = withoutClutter({bare}, options);
  EXPECT_EQ(kept[0].assignment, (std::vector<std::int32_t>{0, 0, 0, -1, -1}));
  EXPECT_EQ(kept[0].sizes, (std::vector<std::int32_t>{3}));
  EXPECT_EQ(kept[0].components, 1);
}

TEST(Posterior, NoSamplesOrNoPartsGiveAnEmptySummary) {
  const Posterior none = summarise({}, 5, 3);
  EXPECT_EQ(none.samples, 0U);
  EXPECT_EQ(none.entropy.size(), 5U);
  EXPECT_TRUE(none.objects.empty());
  const Posterior noParts = summarise({makeSample({}, {})}, 0, 3);
  EXPECT_TRUE(noParts.objects.empty());
  EXPECT_TRUE(noParts.entropy.empty());
}

}  // namespace
}  // namespace pomeseg::segmentation
