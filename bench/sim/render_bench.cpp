// Frames per second of the simulated SR300 (ray casting + noise model, 640x480) on the shipped
// scenes, with an empty scene as the same-run reference (per-pixel overhead only).
// Run: pomeseg-bench-sim [--benchmark_format=json]
#include "engine/sim/scene_spec.h"
#include "engine/sim/session_simulation.h"
#include "engine/sim/sr300_simulator.h"
#include "engine/sim/trellis_generator.h"

#include <benchmark/benchmark.h>

#include <memory>

namespace {

using namespace pomeseg;

std::shared_ptr<const sim::Scene> scene(const char* preset) {
  if (std::string(preset) == "empty") {
    return std::make_shared<const sim::Scene>();
  }
  return std::make_shared<const sim::Scene>(
      sim::generateScene(sim::loadPreset(preset, POMESEG_SOURCE_DATASETS_DIR), 1));
}

core::Pose scanPose() {
  return core::lookAt(Eigen::Vector3d(0.37, 0.0, 0.35), Eigen::Vector3d(1.0, 0.0, 0.35), Eigen::Vector3d::UnitZ());
}

void renderFrames(benchmark::State& state, const char* preset, bool noise) {
  sim::SensorNoise n;
  n.enabled = noise;
  const sim::Sr300Simulator sensor(scene(preset), core::sr300Intrinsics(), n);
  const int threads = static_cast<int>(state.range(0));
  std::uint64_t seed = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sensor.render(scanPose(), seed++, threads));
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["shapes"] = static_cast<double>(sensor.scene()->shapes.size());
}

void BM_RenderEmpty(benchmark::State& s) {
  renderFrames(s, "empty", true);
}
void BM_RenderTrellisDemo(benchmark::State& s) {
  renderFrames(s, "trellis-demo", true);
}
void BM_RenderTrellisDemoIdeal(benchmark::State& s) {
  renderFrames(s, "trellis-demo", false);
}
void BM_RenderTrellisDense(benchmark::State& s) {
  renderFrames(s, "trellis-dense", true);
}

void BM_SimulateFiveViews(benchmark::State& state) {
  const sim::SceneSpec spec = sim::loadPreset("trellis-demo", POMESEG_SOURCE_DATASETS_DIR);
  sim::SimulationOptions options;
  options.aim = sim::trueAim(spec);  // ideal aim: this measures the simulation's speed only
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim::simulateSession(spec, options));
  }
}

BENCHMARK(BM_RenderEmpty)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderTrellisDemo)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderTrellisDemoIdeal)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderTrellisDense)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SimulateFiveViews)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
