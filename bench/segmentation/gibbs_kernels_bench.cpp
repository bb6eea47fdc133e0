// Kernels of the DP-GPIS sampler: scoring a part against a component (trial block append vs a
// dense refactor, the same-run reference), removing a part (rank-one updates vs a refactor), the
// sphere refit, and whole sweeps at fixed density.
// Run: pomeseg-bench-gibbs [--benchmark_format=json]
#include "engine/segmentation/gpis_component.h"
#include "engine/segmentation/incremental_cholesky.h"
#include "engine/segmentation/part_observation_set.h"
#include "engine/segmentation/part_observations.h"
#include "engine/segmentation/sampler.h"
#include "engine/segmentation/synthetic_parts.h"

#include <Eigen/Cholesky>
#include <benchmark/benchmark.h>

#include <memory>

namespace {

using namespace pomeseg::segmentation;

/// One apple's parts plus one more part to score, from the synthetic field.
struct ComponentFixture {
  GpisModel model;
  SyntheticField field;
  std::unique_ptr<PartObservationSet> observations;
  std::vector<std::uint32_t> appleParts;

  explicit ComponentFixture(int partsInComponent) {
    SyntheticFieldOptions options;
    options.parts = 400;
    options.leafShare = 0.0;
    options.partSpacing = 0.012;  // dense parts, so one apple has enough of them
    field = makeSyntheticField(options);
    observations = std::make_unique<PartObservationSet>(observationsFromParts(field.parts, field.viewpoint), model);
    for (std::uint32_t i = 0; i < field.partApple.size() && static_cast<int>(appleParts.size()) <= partsInComponent;
         ++i) {
      if (field.partApple[i] == 0) {
        appleParts.push_back(i);
      }
    }
  }
  [[nodiscard]] GpisComponent component(bool naive) const {
    GpisComponent c(model, *observations, naive);
    for (std::size_t k = 0; k + 1 < appleParts.size(); ++k) {
      c.add(appleParts[k]);
    }
    return c;
  }
};

void scorePart(benchmark::State& state, bool naive) {
  const ComponentFixture fixture(static_cast<int>(state.range(0)));
  const GpisComponent c = fixture.component(naive);
  const std::uint32_t probe = fixture.appleParts.back();
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.predictiveLogLikelihood(probe));
  }
  state.counters["observations"] = static_cast<double>(c.observationCount());
}
void BM_ScorePartIncremental(benchmark::State& s) {
  scorePart(s, false);
}
void BM_ScorePartNaive(benchmark::State& s) {
  scorePart(s, true);
}
BENCHMARK(BM_ScorePartIncremental)->Arg(4)->Arg(12)->Arg(24);
BENCHMARK(BM_ScorePartNaive)->Arg(4)->Arg(12)->Arg(24);

void removeAndAdd(benchmark::State& state, bool naive) {
  const ComponentFixture fixture(static_cast<int>(state.range(0)));
  GpisComponent c = fixture.component(naive);
  const std::uint32_t first = fixture.appleParts.front();  // the worst case: every row after it moves
  for (auto _ : state) {
    c.remove(first);
    c.add(first);
  }
  state.counters["observations"] = static_cast<double>(c.observationCount());
}
void BM_RemoveAddIncremental(benchmark::State& s) {
  removeAndAdd(s, false);
}
void BM_RemoveAddNaive(benchmark::State& s) {
  removeAndAdd(s, true);
}
BENCHMARK(BM_RemoveAddIncremental)->Arg(4)->Arg(12)->Arg(24);
BENCHMARK(BM_RemoveAddNaive)->Arg(4)->Arg(12)->Arg(24);

void BM_RefitSphere(benchmark::State& state) {
  const ComponentFixture fixture(static_cast<int>(state.range(0)));
  GpisComponent c = fixture.component(false);
  for (auto _ : state) {
    c.refitSphere();
  }
}
BENCHMARK(BM_RefitSphere)->Arg(4)->Arg(12)->Arg(24);

void BM_DenseCholeskyReference(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd c = a * a.transpose() + Eigen::MatrixXd::Identity(n, n) * static_cast<double>(n);
  for (auto _ : state) {
    const Eigen::LLT<Eigen::MatrixXd> llt(c);
    benchmark::DoNotOptimize(llt.matrixLLT().data());
  }
}
BENCHMARK(BM_DenseCholeskyReference)->Arg(16)->Arg(48)->Arg(96);

void BM_TrialAppend(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  const Eigen::Index m = 4;
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(n + m, n + m);
  const Eigen::MatrixXd c = a * a.transpose() + Eigen::MatrixXd::Identity(n + m, n + m) * static_cast<double>(n + m);
  IncrementalCholesky chol;
  chol.append(Eigen::MatrixXd(0, n), c.topLeftCorner(n, n));
  Eigen::MatrixXd l21;
  Eigen::MatrixXd l22;
  for (auto _ : state) {
    benchmark::DoNotOptimize(trialAppend(chol, c.topRightCorner(n, m), c.bottomRightCorner(m, m), l21, l22));
  }
}
BENCHMARK(BM_TrialAppend)->Arg(16)->Arg(48)->Arg(96);

void BM_Sweep(benchmark::State& state) {
  SyntheticFieldOptions options;
  options.parts = static_cast<int>(state.range(0));
  const SyntheticField field = makeSyntheticField(options);
  const SamplerConfig config;
  const PartObservationSet observations(observationsFromParts(field.parts, field.viewpoint), config.model);
  GibbsChain chain(observations, config, 1);
  for (int s = 0; s < 10; ++s) {
    chain.sweep();
  }
  for (auto _ : state) {
    chain.sweep();
  }
  state.counters["parts_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations() * state.range(0)), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep)->Arg(250)->Arg(1000)->Arg(4000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
