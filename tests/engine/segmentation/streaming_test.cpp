// A streaming posterior: the chains of the last view continue on the next view's parts (carryOver) and reach the
// same answer as a fresh run in a fraction of the sweeps.
#include "engine/core/error.h"
#include "engine/segmentation/part_observation_set.h"
#include "engine/segmentation/segmentation.h"
#include "engine/segmentation/synthetic_parts.h"

#include <gtest/gtest.h>

#include <iostream>
#include <map>

namespace pomeseg::segmentation {
namespace {

/// The parts of `all` whose centroid lies left of `x` (what an earlier view saw), renumbered.
perception::PartSet leftOf(const perception::PartSet& all, double x) {
  perception::PartSet out;
  out.options = all.options;
  for (const auto& p : all.parts) {
    if (p.centroid.x() < x) {
      perception::Part copy = p;
      copy.id = static_cast<std::uint32_t>(out.parts.size());
      out.parts.push_back(std::move(copy));
    }
  }
  return out;
}

/// Share of apple parts whose point-estimate object holds most of their apple (and no other apple's majority).
double appleAccuracy(const SegmentationResult& r, const std::vector<std::int32_t>& partApple) {
  std::map<std::int32_t, std::map<std::int32_t, int>> votes;  // apple -> object -> parts
  for (std::size_t i = 0; i < partApple.size() && i < r.posterior.object.size(); ++i) {
    if (partApple[i] >= 0) {
      ++votes[partApple[i]][r.posterior.object[i]];
    }
  }
  int right = 0;
  int total = 0;
  for (const auto& [apple, objects] : votes) {
    int best = 0;
    std::int32_t bestObject = -1;
    for (const auto& [object, n] : objects) {
      total += n;
      if (n > best && object >= 0) {
        best = n;
        bestObject = object;
      }
    }
    right += bestObject >= 0 ? best : 0;
  }
  return total > 0 ? static_cast<double>(right) / total : 0.0;
}

TEST(StreamingPosterior, ContinuingFromTheLastViewGivesTheFreshPosteriorInAThirdOfTheSweeps) {
  SyntheticFieldOptions options;
  options.parts = 220;
  options.seed = 4;
  const SyntheticField field = makeSyntheticField(options);
  const SensorViewpoints viewpoints{field.viewpoint, {}};
  SegmentationConfig fresh;
  fresh.surfaces = false;
  const SegmentationResult a = segmentParts(field.parts, field.map, viewpoints, fresh);
  // The last view saw two thirds of the field.
  double lo = 1e9;
  double hi = -1e9;
  for (const auto& p : field.parts.parts) {
    lo = std::min(lo, static_cast<double>(p.centroid.x()));
    hi = std::max(hi, static_cast<double>(p.centroid.x()));
  }
  const perception::PartSet earlier = leftOf(field.parts, lo + (hi - lo) * 2.0 / 3.0);
  ASSERT_LT(earlier.parts.size(), field.parts.parts.size());
  const SegmentationResult previous = segmentParts(earlier, field.map, viewpoints, fresh);
  ASSERT_FALSE(previous.run.finalStates.empty());
  const std::vector<Sample> starts = carryOver(previous, a.observations);
  ASSERT_EQ(starts.size(), previous.run.finalStates.size()) << "one start per chain";
  SegmentationConfig continuing = fresh;
  continuing.sampler.sweeps = 40;
  continuing.sampler.burnIn = 10;
  const SegmentationResult b = segmentPartsContinuing(field.parts, field.map, viewpoints, continuing, previous);
  const SegmentationResult shortFresh = segmentParts(field.parts, field.map, viewpoints, continuing);
  std::cout << "[ measured ] a fresh run of " << continuing.sampler.sweeps << " sweeps finds "
            << shortFresh.apples.size() << " apples, apple-part accuracy " << appleAccuracy(shortFresh, field.partApple)
            << "\n";
  std::cout << "[ measured ] fresh " << a.apples.size() << " apples in " << a.seconds << " s (" << fresh.sampler.sweeps
            << " sweeps); continued " << b.apples.size() << " apples in " << b.seconds << " s ("
            << continuing.sampler.sweeps << " sweeps); apple-part accuracy " << appleAccuracy(a, field.partApple)
            << " / " << appleAccuracy(b, field.partApple) << "\n";
  ASSERT_EQ(b.apples.size(), a.apples.size());
  for (const auto& x : a.apples) {
    const auto y = std::min_element(b.apples.begin(), b.apples.end(), [&](const auto& p, const auto& q) {
      return (p.centre - x.centre).norm() < (q.centre - x.centre).norm();
    });
    EXPECT_LT((y->centre - x.centre).norm(), 0.004);
    EXPECT_NEAR(y->radius, x.radius, 0.002);
    EXPECT_NEAR(y->probability, x.probability, 0.1);
  }
  EXPECT_GE(appleAccuracy(b, field.partApple), appleAccuracy(a, field.partApple) - 0.03);
  EXPECT_LT(b.seconds, a.seconds) << "a third of the sweeps from a state near the posterior";
  // No restart: the continued chain is at the posterior's log joint from its first sweep; a fresh one climbs to it.
  const double settled = a.run.logJointTrace[0].back();
  const double freshFirst = a.run.logJointTrace[0].front();
  const double continuedFirst = b.run.logJointTrace[0].front();
  std::cout << "[ measured ] log joint after the first sweep: fresh " << freshFirst << ", continued " << continuedFirst
            << "; settled " << settled << "\n";
  EXPECT_GT(continuedFirst, freshFirst + 0.5 * (settled - freshFirst));
  EXPECT_GT(continuedFirst, settled - 0.1 * std::abs(settled));
}

TEST(StreamingPosterior, AStateForOtherPartsIsRefused) {
  SyntheticFieldOptions options;
  options.parts = 30;
  const SyntheticField field = makeSyntheticField(options);
  const PartObservationSet set(observationsFromParts(field.parts, field.viewpoint), GpisModel{});
  GibbsChain chain(set, SamplerConfig{}, 1);
  EXPECT_THROW(chain.setState(std::vector<std::int32_t>(3, -1), {}), core::InputError);
  chain.setState(std::vector<std::int32_t>(set.size(), -1), {});  // everything in the background: valid
  EXPECT_EQ(chain.componentCount(), 0);
  EXPECT_TRUE(chain.consistent());
  std::vector<std::int32_t> two(set.size(), -1);
  two[0] = two[1] = 0;
  two[2] = 3;  // a label without a sphere: the part goes to the background
  chain.setState(two, {Sphere{set[0].centroid, 0.04}});
  EXPECT_EQ(chain.componentCount(), 1);
  EXPECT_EQ(chain.backgroundCount(), static_cast<int>(set.size()) - 2);
  EXPECT_TRUE(chain.consistent());
  EXPECT_TRUE(chain.sweep());
}

}  // namespace
}  // namespace pomeseg::segmentation
