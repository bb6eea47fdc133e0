// Frame time of the 3D view (VTK offscreen render + read-back) for 100k and 1M points, at full
// detail (each pixel's nearest point; every point drawn as the reference) and at the level of
// detail used while the camera moves, with an empty view as the reference measured in the same run. Run: xvfb-run -a
// pomeseg-bench-view [--benchmark_format=json]
#include "widgets/annotation/annotation_supervisor.h"
#include "widgets/view/point_cloud_view.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QMainWindow>
#include <QMouseEvent>
#include <QTimer>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

namespace {

using pomeseg::core::PointCloud;
using pomeseg::widgets::PointCloudView;

/// A coloured cloud of `n` points on a noisy sphere shell with a ground plane: dense like a scan.
std::shared_ptr<const PointCloud> scanLikeCloud(std::size_t n) {
  auto cloud = std::make_shared<PointCloud>();
  std::mt19937 rng(1);
  std::normal_distribution<float> gauss(0.F, 1.F);
  std::uniform_real_distribution<float> u(-1.F, 1.F);
  cloud->points.reserve(n);
  cloud->colors.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f p;
    if (i % 3 == 0) {
      p = Eigen::Vector3f(u(rng), u(rng), -0.5F + 0.002F * gauss(rng));
    } else {
      p = Eigen::Vector3f(gauss(rng), gauss(rng), gauss(rng)).normalized() * 0.4F;
    }
    cloud->points.push_back(p);
    cloud->colors.push_back({static_cast<std::uint8_t>(128 + 120 * p.x()), static_cast<std::uint8_t>(128 + 120 * p.y()),
                             static_cast<std::uint8_t>(128 + 120 * p.z())});
  }
  cloud->width = static_cast<std::uint32_t>(n);
  return cloud;
}

std::unique_ptr<PointCloudView> makeView(std::size_t points) {
  auto view = std::make_unique<PointCloudView>();
  view->setFixedSize(800, 600);
  view->show();
  QApplication::processEvents();
  if (points > 0) {
    view->setCloud(scanLikeCloud(points));
  }
  (void)view->renderImage();  // first frame uploads the buffers
  return view;
}

void BM_FrameFullDetail(benchmark::State& state) {
  const auto view = makeView(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(view->renderImage());
  }
  state.counters["points"] = static_cast<double>(view->shownPoints());
  state.counters["drawn"] = static_cast<double>(view->drawnPoints());
}

/// A full-detail frame after the camera turned by a degree (as when a drag, a key or a review step ends): the pixels'
/// nearest points are chosen again before the frame.
void BM_FrameFullDetailAfterCameraMove(benchmark::State& state) {
  const auto view = makeView(static_cast<std::size_t>(state.range(0)));
  double step = 1.0;
  for (auto _ : state) {
    view->rotateCamera(step, 0.0);
    benchmark::DoNotOptimize(view->renderImage());
    step = -step;
  }
  state.counters["drawn"] = static_cast<double>(view->drawnPoints());
}

/// The reference for the two above: every point drawn, as before each pixel's nearest was chosen.
void BM_FrameFullDetailEveryPoint(benchmark::State& state) {
  const auto view = makeView(static_cast<std::size_t>(state.range(0)));
  view->setNearestPerPixelAbove(std::numeric_limits<std::size_t>::max());
  for (auto _ : state) {
    benchmark::DoNotOptimize(view->renderImage());
  }
  state.counters["drawn"] = static_cast<double>(view->drawnPoints());
}

/// Full-detail frames of 1M points at point size 1, 2 (the default) and 3 pixels.
void BM_FrameFullDetailPointSize(benchmark::State& state) {
  const auto view = makeView(1'000'000);
  view->setPointSize(static_cast<double>(state.range(0)));
  (void)view->renderImage();
  for (auto _ : state) {
    benchmark::DoNotOptimize(view->renderImage());
  }
}

void BM_FrameWhileMoving(benchmark::State& state) {
  const auto view = makeView(static_cast<std::size_t>(state.range(0)));
  view->setLevelOfDetailBudget(200'000);
  // Hold the left button and move: every frame is drawn at reduced detail, as during a drag.
  const QPointF centre(400, 300);
  QMouseEvent press(QEvent::MouseButtonPress, centre, view->mapToGlobal(centre), Qt::LeftButton, Qt::LeftButton,
                    Qt::NoModifier);
  QApplication::sendEvent(view.get(), &press);
  double dx = 4.0;
  for (auto _ : state) {
    const QPointF p = centre + QPointF(dx, 0.0);
    QMouseEvent move(QEvent::MouseMove, p, view->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(view.get(), &move);
    view->repaint();
    dx = -dx;
  }
  state.counters["low_detail"] = view->lastFrameWasLowDetail() ? 1.0 : 0.0;
  QMouseEvent release(QEvent::MouseButtonRelease, centre, view->mapToGlobal(centre), Qt::LeftButton, Qt::NoButton,
                      Qt::NoModifier);
  QApplication::sendEvent(view.get(), &release);
}

void BM_SetCloud(benchmark::State& state) {
  auto view = makeView(0);
  const auto cloud = scanLikeCloud(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    view->setCloud(cloud);
    benchmark::DoNotOptimize(view->renderImage());
  }
}

/// A scan's map handed over again (as after each view): new data in the same view, then one frame.
void BM_UpdateCloudAndFrame(benchmark::State& state) {
  const auto view = makeView(static_cast<std::size_t>(state.range(0)));
  const auto cloud = scanLikeCloud(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    view->updateCloud(cloud);
    benchmark::DoNotOptimize(view->renderImage());
  }
}

/// One brush-stroke update on a 1M-point cloud in annotation mode, as the operator sees it: the
/// mouse-move handling (selection under the new segment, the preview colours written into the
/// VTK colour array) plus the reduced-detail frame drawn while the button is held.
/// An 800x600 view in a shown window (annotation needs a main window).
PointCloudView* viewIn(QMainWindow& window) {
  auto* view = new PointCloudView(&window);
  window.setCentralWidget(view);
  view->setFixedSize(800, 600);
  window.show();
  QApplication::processEvents();
  return view;
}

void BM_AnnotationStrokeUpdate1M(benchmark::State& state) {
  QMainWindow window;
  PointCloudView* view = viewIn(window);
  view->setCloud(scanLikeCloud(1'000'000));
  view->setLevelOfDetailBudget(200'000);
  (void)view->renderImage();
  pomeseg::widgets::AnnotationSupervisor annotation(&window, view, nullptr, nullptr);
  (void)annotation.begin();
  (void)view->renderImage();
  const QPointF start(300, 300);
  QMouseEvent press(QEvent::MouseButtonPress, start, view->mapToGlobal(start), Qt::LeftButton, Qt::LeftButton,
                    Qt::NoModifier);
  QApplication::sendEvent(view, &press);
  double x = 300.0;
  for (auto _ : state) {
    x = x > 500.0 ? 300.0 : x + 4.0;
    const QPointF p(x, 300.0 + 20.0 * std::sin(x / 30.0));
    QMouseEvent move(QEvent::MouseMove, p, view->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(view, &move);
    view->repaint();  // the frame the operator sees during the stroke
  }
  state.counters["low_detail"] = view->lastFrameWasLowDetail() ? 1.0 : 0.0;
  QMouseEvent release(QEvent::MouseButtonRelease, start, view->mapToGlobal(start), Qt::LeftButton, Qt::NoButton,
                      Qt::NoModifier);
  QApplication::sendEvent(view, &release);
  state.counters["labelled"] = static_cast<double>(annotation.session()->document().size());
}

/// The click tools and view filters on 1M points, as the operator sees them (the frame
/// included): 0 region fill (the 667k-point shell: the largest region there is), 1 supervoxel
/// fill (parts from the cloud's "part" field), 2 toggling "hide labelled", 3 one review step
/// (highlight + framing of a suggested object). The time is until the edit is shown; a region fill this big floods on
/// a worker, and gui_ms is the longest the GUI thread was held (the click, or applying the edit).
void BM_AnnotationTools1M(benchmark::State& state) {
  QMainWindow window;
  PointCloudView* view = viewIn(window);
  auto cloud = std::make_shared<PointCloud>(*scanLikeCloud(1'000'000));
  std::vector<std::int32_t> parts(cloud->size());
  for (std::size_t i = 0; i < cloud->size(); ++i) {  // 5 cm cells: a few hundred points per part
    const Eigen::Vector3f& p = cloud->points[i];
    parts[i] = static_cast<std::int32_t>(std::floor((p.x() + 1.0F) / 0.05F) + 40 * std::floor((p.y() + 1.0F) / 0.05F) +
                                         1600 * std::floor((p.z() + 1.0F) / 0.05F));
  }
  cloud->fields.push_back({"part", std::vector<float>(parts.begin(), parts.end())});
  view->setCloud(cloud);
  (void)view->renderImage();
  pomeseg::widgets::AnnotationSupervisor annotation(&window, view, nullptr, nullptr);
  (void)annotation.begin();
  const int mode = static_cast<int>(state.range(0));
  using Tool = pomeseg::widgets::AnnotationSupervisor::Tool;
  annotation.session()->setTool(mode == 0 ? Tool::RegionFill : Tool::SupervoxelFill);
  const QPointF centre(400.0 * view->devicePixelRatioF(), 300.0 * view->devicePixelRatioF());
  pomeseg::core::PointLabels suggestions = pomeseg::core::PointLabels::unlabelled(cloud->size());
  suggestions.entropy.assign(cloud->size(), 0.0F);
  for (std::size_t i = 0; i < cloud->size(); ++i) {  // 40 suggested objects around the shell
    if (i % 3 != 0) {
      suggestions.classes[i] = 1;
      suggestions.instances[i] = static_cast<std::uint16_t>(1 + (i / 3) % 40);
      suggestions.entropy[i] = static_cast<float>((i / 3) % 40) / 40.0F;
    }
  }
  if (mode == 3) {
    (void)annotation.session()->setSuggestions(suggestions, parts, QStringLiteral("bench"));
  } else {
    (void)annotation.fillAt(centre);  // builds the kd-tree / reads the parts once
  }
  std::size_t labelledByFill = 0;
  QObject::connect(annotation.session(), &pomeseg::widgets::AnnotationSession::fillFinished,
                   [&labelledByFill](std::size_t points) { labelledByFill = points; });
  // Runs the event loop until a region fill running on a worker is applied; the longest gap between ticks of a 5 ms
  // timer meanwhile (the edit applied at the end included), ms.
  const auto awaitFill = [&annotation] {
    double longestGapMs = 0.0;
    if (!annotation.session()->fillRunning()) {
      return longestGapMs;
    }
    QEventLoop loop;
    QObject::connect(annotation.session(), &pomeseg::widgets::AnnotationSession::fillFinished, &loop,
                     &QEventLoop::quit);
    QElapsedTimer sinceTick;
    QTimer tick;
    tick.setInterval(5);
    QObject::connect(&tick, &QTimer::timeout, [&] {
      longestGapMs = std::max(longestGapMs, static_cast<double>(sinceTick.nsecsElapsed()) / 1e6);
      sinceTick.restart();
    });
    sinceTick.start();
    tick.start();
    loop.exec();
    return std::max(longestGapMs, static_cast<double>(sinceTick.nsecsElapsed()) / 1e6);
  };
  (void)awaitFill();  // the first region fill floods on a worker too
  std::size_t changed = 0;
  bool hide = true;
  double longestGuiHoldMs = 0.0;
  for (auto _ : state) {
    if (mode <= 1) {
      QElapsedTimer click;
      click.start();
      changed = annotation.fillAt(centre);
      longestGuiHoldMs = std::max(longestGuiHoldMs, static_cast<double>(click.nsecsElapsed()) / 1e6);
      if (annotation.session()->fillRunning()) {  // a region fill of 1M points runs on a worker; the view stays live
        longestGuiHoldMs = std::max(longestGuiHoldMs, awaitFill());
        changed = labelledByFill;
      }
    } else if (mode == 2) {
      annotation.session()->setVisibility(hide ? pomeseg::widgets::AnnotationSupervisor::Visibility::HideLabelled
                                               : pomeseg::widgets::AnnotationSupervisor::Visibility::All);
      hide = !hide;
    } else if (!annotation.session()->reviewNext()) {
      (void)annotation.session()->reviewPrevious();
    }
    view->repaint();
  }
  state.counters["changed"] = static_cast<double>(changed);
  state.counters["shown"] = static_cast<double>(view->shownPoints());
  if (mode <= 1) {
    // The longest the GUI thread was held: the click, or a gap in the event loop while the fill ran and was applied.
    state.counters["gui_ms"] = longestGuiHoldMs;
  }
}

BENCHMARK(BM_FrameFullDetail)->Arg(0)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FrameFullDetailAfterCameraMove)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_FrameFullDetailEveryPoint)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FrameFullDetailPointSize)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FrameWhileMoving)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_UpdateCloudAndFrame)->Arg(100'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_AnnotationStrokeUpdate1M)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(20);
BENCHMARK(BM_AnnotationTools1M)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(6);
BENCHMARK(BM_SetCloud)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
