// A brush stroke on a 1M-point cloud: selecting the points under one brush dab (projection of
// every point, visibility against a depth image) and applying the label change as one undoable
// edit. The reference in the same run is the cost of touching every point once (a full label
// copy), which a stroke must stay close to. Run: pomeseg-bench-annotation [--benchmark_format=json]
#include "engine/annotation/label_document.h"
#include "engine/annotation/screen_selection.h"

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>

#include <random>

namespace {

using namespace pomeseg;

/// 1M points on a 2 m x 1.5 m canopy-like slab 1 m in front of a camera looking along +x.
const core::PointCloud& millionPoints() {
  static const core::PointCloud cloud = [] {
    core::PointCloud c;
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.0F, 1.0F);
    c.points.reserve(1'000'000);
    for (int i = 0; i < 1'000'000; ++i) {
      c.points.emplace_back(1.0F + 0.1F * u(rng), u(rng), 0.75F * u(rng));
    }
    c.width = 1'000'000;
    return c;
  }();
  return cloud;
}

annotation::ScreenProjection perspective(int width, int height) {
  // Camera at the origin looking along +x, z up; 60° vertical field of view; near 0.1, far 10.
  Eigen::Matrix4d view = Eigen::Matrix4d::Zero();
  view(0, 1) = -1.0;  // camera x = −world y
  view(1, 2) = 1.0;   // camera y = world z
  view(2, 0) = -1.0;  // camera looks down −z = world +x
  view(3, 3) = 1.0;
  const double f = 1.0 / std::tan(0.5 * 60.0 * 3.14159265358979 / 180.0);
  const double aspect = static_cast<double>(width) / height;
  const double n = 0.1;
  const double far = 10.0;
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  proj(0, 0) = f / aspect;
  proj(1, 1) = f;
  proj(2, 2) = (far + n) / (n - far);
  proj(2, 3) = 2.0 * far * n / (n - far);
  proj(3, 2) = -1.0;
  return {proj * view, width, height};
}

void BM_BrushDabSelect1M(benchmark::State& state) {
  const auto& cloud = millionPoints();
  const auto projection = perspective(1280, 800);
  annotation::SelectionShape brush;
  brush.path = {{640.0F, 400.0F}};
  brush.radius = 25.0F;
  annotation::DepthImage depth;
  depth.width = 1280;
  depth.height = 800;
  depth.depth.assign(static_cast<std::size_t>(1280) * 800, 1.0F);  // nothing occludes
  annotation::SelectionOptions options;
  options.visibleOnly = state.range(0) != 0;
  std::size_t selected = 0;
  for (auto _ : state) {
    const auto points = annotation::selectOnScreen(cloud, projection, brush, options, &depth);
    selected = points.size();
    benchmark::DoNotOptimize(points.data());
  }
  state.counters["selected"] = static_cast<double>(selected);
}

void BM_StrokeSelectAndApply1M(benchmark::State& state) {
  // A stroke of 10 dabs along a line, then one labelled edit (and its undo, to keep the state).
  const auto& cloud = millionPoints();
  const auto projection = perspective(1280, 800);
  annotation::LabelDocument doc(core::PointLabels::unlabelled(cloud.size()));
  annotation::SelectionShape brush;
  for (int k = 0; k < 10; ++k) {
    brush.path.emplace_back(400.0F + 40.0F * k, 400.0F);
  }
  brush.radius = 25.0F;
  std::size_t changed = 0;
  for (auto _ : state) {
    const auto points = annotation::selectOnScreen(cloud, projection, brush, {.visibleOnly = false});
    changed = doc.apply(points, {1, 3}, "brush");
    state.PauseTiming();
    doc.undo();
    state.ResumeTiming();
  }
  state.counters["points_changed"] = static_cast<double>(changed);
}

/// The reference: touching every label once (copying 1M labels).
void BM_ReferenceCopyAllLabels1M(benchmark::State& state) {
  const core::PointLabels labels = core::PointLabels::unlabelled(1'000'000);
  for (auto _ : state) {
    core::PointLabels copy = labels;
    benchmark::DoNotOptimize(copy.classes.data());
  }
}

BENCHMARK(BM_BrushDabSelect1M)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StrokeSelectAndApply1M)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReferenceCopyAllLabels1M)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
