// The collapsed Gibbs sampler: invariants, determinism (whatever the threads), the live sink,
// the stop token, and agreement with the naive reference.
#include "engine/segmentation/sampler.h"

#include "engine/segmentation/part_observation_set.h"
#include "engine/segmentation/part_observations.h"
#include "engine/segmentation/synthetic_parts.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>

namespace pomeseg::segmentation {
namespace {

struct Field {
  SyntheticField field;
  SamplerConfig config;
  std::unique_ptr<PartObservationSet> observations;

  explicit Field(int parts, std::uint64_t seed = 3) {
    SyntheticFieldOptions options;
    options.parts = parts;
    options.seed = seed;
    field = makeSyntheticField(options);
    observations =
        std::make_unique<PartObservationSet>(observationsFromParts(field.parts, field.viewpoint), config.model);
  }
};

TEST(GibbsChain, EverySweepKeepsCountsConsistentAndNoEmptyComponents) {
  const Field f(150);
  GibbsChain chain(*f.observations, f.config, 9);
  for (int sweep = 0; sweep < 25; ++sweep) {
    ASSERT_TRUE(chain.sweep());
    ASSERT_TRUE(chain.consistent()) << "after sweep " << sweep;
    const Sample s = chain.sample(0, sweep);
    ASSERT_EQ(s.assignment.size(), 150U);
    ASSERT_EQ(s.components, chain.componentCount());
    int assigned = 0;
    for (std::size_t label = 0; label < s.sizes.size(); ++label) {
      EXPECT_GT(s.sizes[label], 0) << "empty label " << label;
      assigned += s.sizes[label];
    }
    EXPECT_EQ(assigned + chain.backgroundCount(), 150);
    // Labels are numbered by first appearance: the first assigned part has label 0, and so on.
    std::int32_t next = 0;
    for (const std::int32_t a : s.assignment) {
      if (a >= 0) {
        ASSERT_LE(a, next);
        next = std::max(next, a + 1);
      }
    }
    EXPECT_TRUE(std::isfinite(s.logJoint));
  }
}

TEST(GibbsChain, FindsTheApplesOfASyntheticField) {
  const Field f(120);
  GibbsChain chain(*f.observations, f.config, 1);
  for (int sweep = 0; sweep < 40; ++sweep) {
    chain.sweep();
  }
  const Sample s = chain.sample(0, 40);
  // Each apple's parts mostly share one label, and that label holds no other apple's parts.
  for (std::size_t a = 0; a < f.field.apples.size(); ++a) {
    std::map<std::int32_t, int> labels;
    int parts = 0;
    for (std::size_t i = 0; i < s.assignment.size(); ++i) {
      if (f.field.partApple[i] == static_cast<std::int32_t>(a)) {
        ++parts;
        ++labels[s.assignment[i]];
      }
    }
    const auto main = std::max_element(labels.begin(), labels.end(),
                                       [](const auto& x, const auto& y) { return x.second < y.second; });
    ASSERT_NE(main->first, -1) << "apple " << a << " went to the background";
    EXPECT_GE(main->second, parts * 8 / 10) << "apple " << a;
    for (std::size_t i = 0; i < s.assignment.size(); ++i) {
      if (s.assignment[i] == main->first) {
        EXPECT_EQ(f.field.partApple[i], static_cast<std::int32_t>(a)) << "part " << i << " joined apple " << a;
      }
    }
  }
}

TEST(GibbsChain, TheLogJointRisesFromTheAllBackgroundStart) {
  const Field f(120);
  GibbsChain chain(*f.observations, f.config, 2);
  const double start = chain.logJoint();
  for (int sweep = 0; sweep < 20; ++sweep) {
    chain.sweep();
  }
  EXPECT_GT(chain.logJoint(), start + 100.0);
}

TEST(GibbsChain, NaiveReferenceDrawsTheSameChain) {
  // Same seed, same scores to rounding: the naive sampler (dense refactor, every component
  // scored) must walk the same path as the incremental one.
  const Field f(80);
  GibbsChain fast(*f.observations, f.config, 4);
  GibbsChain naive(*f.observations, f.config, 4);
  naive.setNaiveReference(true);
  for (int sweep = 0; sweep < 8; ++sweep) {
    fast.sweep();
    naive.sweep();
    const Sample a = fast.sample(0, sweep);
    const Sample b = naive.sample(0, sweep);
    ASSERT_EQ(a.assignment, b.assignment) << "sweep " << sweep;
    EXPECT_NEAR(a.logJoint, b.logJoint, 1e-6 * std::abs(a.logJoint));
  }
}

TEST(RunSampler, SameSeedSameSamplesWhateverTheThreadCount) {
  const Field f(100);
  SamplerConfig config = f.config;
  config.sweeps = 20;
  config.burnIn = 10;
  config.chains = 3;
  config.seed = 42;
  config.threads = 1;
  const SamplerRun one = runSampler(*f.observations, config);
  config.threads = 3;
  const SamplerRun three = runSampler(*f.observations, config);
  ASSERT_EQ(one.samples.size(), 30U);
  ASSERT_EQ(one.samples.size(), three.samples.size());
  for (std::size_t i = 0; i < one.samples.size(); ++i) {
    EXPECT_EQ(one.samples[i].chain, three.samples[i].chain);
    EXPECT_EQ(one.samples[i].sweep, three.samples[i].sweep);
    EXPECT_EQ(one.samples[i].assignment, three.samples[i].assignment);
    EXPECT_EQ(one.samples[i].logJoint, three.samples[i].logJoint);
  }
  EXPECT_EQ(one.logJointTrace, three.logJointTrace);
  // Chains differ from each other (distinct seeds), and another seed gives another run.
  EXPECT_NE(one.logJointTrace[0], one.logJointTrace[1]);
  config.seed = 43;
  const SamplerRun other = runSampler(*f.observations, config);
  EXPECT_NE(other.logJointTrace, one.logJointTrace);
}

TEST(RunSampler, EmitsEverySweepOfEveryChainAndKeepsTheThinnedTail) {
  const Field f(60);
  SamplerConfig config = f.config;
  config.sweeps = 12;
  config.burnIn = 4;
  config.thin = 2;
  config.chains = 2;
  std::mutex m;
  std::set<std::pair<int, int>> seen;
  const SamplerRun run = runSampler(*f.observations, config, [&](const Sample& s) {
    const std::lock_guard lock(m);
    EXPECT_TRUE(seen.emplace(s.chain, s.sweep).second) << "duplicate sample";
    EXPECT_EQ(s.assignment.size(), 60U);
  });
  EXPECT_EQ(seen.size(), 24U);
  EXPECT_EQ(run.sweepsDone, 12);
  EXPECT_FALSE(run.stopped);
  ASSERT_EQ(run.samples.size(), 8U);  // sweeps 4, 6, 8, 10 of each chain
  for (const auto& s : run.samples) {
    EXPECT_GE(s.sweep, 4);
    EXPECT_EQ((s.sweep - 4) % 2, 0);
  }
  EXPECT_EQ(run.logJointTrace[0].size(), 12U);
  EXPECT_EQ(run.componentTrace[1].size(), 12U);
  EXPECT_GT(run.secondsPerSweep, 0.0);
}

TEST(RunSampler, StopTokenEndsEveryChainWithinOneSweep) {
  const Field f(200);
  SamplerConfig config = f.config;
  config.sweeps = 1000;
  config.burnIn = 0;
  config.chains = 2;
  std::stop_source stop;
  std::atomic<int> emitted{0};
  const SamplerRun run = runSampler(
      *f.observations, config,
      [&](const Sample&) {
        if (++emitted == 3) {
          stop.request_stop();
        }
      },
      stop.get_token());
  EXPECT_TRUE(run.stopped);
  EXPECT_LE(run.sweepsDone, 3);
  // At most one more sample per chain after the request (the sweep in progress may not finish).
  EXPECT_LE(emitted.load(), 3 + 2);
  EXPECT_EQ(run.samples.size(), static_cast<std::size_t>(emitted.load()));
}

TEST(RunSampler, EmptyAndSinglePartInputsAreValid) {
  SamplerConfig config;
  config.sweeps = 5;
  config.burnIn = 0;
  const PartObservationSet none({}, config.model);
  const SamplerRun empty = runSampler(none, config);
  EXPECT_EQ(empty.samples.size(), 10U);
  for (const auto& s : empty.samples) {
    EXPECT_TRUE(s.assignment.empty());
    EXPECT_EQ(s.components, 0);
  }
  PartObservation one;
  one.points = {Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0.005, 0, 0.5)};
  one.centroid = one.points.front();
  const PartObservationSet single({one}, config.model);
  const SamplerRun run = runSampler(single, config);
  ASSERT_FALSE(run.samples.empty());
  for (const auto& s : run.samples) {
    ASSERT_EQ(s.assignment.size(), 1U);
    EXPECT_LE(s.components, 1);
  }
}

}  // namespace
}  // namespace pomeseg::segmentation
