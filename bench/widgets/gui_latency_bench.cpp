// How long the GUI thread goes without handling events: a 10 ms timer's longest gap between ticks, in a shown main
// window, while a simulated active scan and its sampler run on the worker (the figure docs/gui.md quotes, target
// <= 50 ms while sampling), against the same window idle in the same run as the reference.
// Run: xvfb-run -a pomeseg-bench-gui-latency [--benchmark_format=json]
#include "widgets/scan/scan_panels.h"
#include "widgets/scan/scan_session.h"
#include "widgets/scan/scan_supervisor.h"
#include "widgets/window/main_window.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QTimer>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

namespace {

using pomeseg::widgets::MainWindow;

/// The gaps between the ticks of a 10 ms timer while `run` keeps the event loop busy until `done()` is true.
class GapProbe {
 public:
  GapProbe() {
    QObject::connect(&timer_, &QTimer::timeout, [this] {
      const qint64 now = clock_.elapsed();
      gaps_.push_back(static_cast<double>(now - last_));
      if (sampling) {
        samplingGaps_.push_back(static_cast<double>(now - last_));
      }
      last_ = now;
    });
    timer_.setInterval(10);
    clock_.start();
    timer_.start();
  }
  bool sampling = false;
  [[nodiscard]] static double worst(const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  }
  [[nodiscard]] static double percentile(std::vector<double> v, double q) {
    if (v.empty()) {
      return 0.0;
    }
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  }
  void report(benchmark::State& state) const {
    state.counters["worst_gap_ms"] = worst(gaps_);
    state.counters["p99_gap_ms"] = percentile(gaps_, 0.99);
    state.counters["ticks"] = static_cast<double>(gaps_.size());
    if (!samplingGaps_.empty()) {
      state.counters["worst_gap_sampling_ms"] = worst(samplingGaps_);
      state.counters["p99_gap_sampling_ms"] = percentile(samplingGaps_, 0.99);
    }
  }

 private:
  QTimer timer_;
  QElapsedTimer clock_;
  qint64 last_ = 0;
  std::vector<double> gaps_;
  std::vector<double> samplingGaps_;
};

/// A shown main window on the simulated demo orchard, loaded.
void showDemo(MainWindow& window) {
  window.resize(1280, 800);
  window.show();
  QEventLoop loop;
  QObject::connect(&window, &MainWindow::loadFinished, &loop, &QEventLoop::quit);
  QObject::connect(&window, &MainWindow::loadFailed, &loop, &QEventLoop::quit);
  window.openDemo();
  QTimer::singleShot(120000, &loop, &QEventLoop::quit);
  loop.exec();
}

/// The reference: the same window idle for two seconds.
void BM_EventLoopGapIdle(benchmark::State& state) {
  MainWindow window;
  showDemo(window);
  for (auto _ : state) {
    GapProbe probe;
    QEventLoop loop;
    QTimer::singleShot(2000, &loop, &QEventLoop::quit);
    loop.exec();
    probe.report(state);
  }
}

/// A 3-view active scan of trellis-dense with previews, real-time arm motion and the sampler (60 sweeps).
void BM_EventLoopGapDuringScan(benchmark::State& state) {
  MainWindow window;
  showDemo(window);
  pomeseg::widgets::ScanSettings settings = window.scan()->panel()->settings();
  settings.preset = QStringLiteral("trellis-dense");
  settings.views = 3;
  settings.seed = 2;
  settings.sweeps = 60;
  for (auto _ : state) {
    GapProbe probe;
    QObject::connect(window.scan()->session(), &pomeseg::widgets::ScanSession::sweepDone,
                     [&probe] { probe.sampling = true; });
    QEventLoop loop;
    QObject::connect(window.scan(), &pomeseg::widgets::ScanSupervisor::scanFinished, &loop, &QEventLoop::quit);
    QObject::connect(window.scan(), &pomeseg::widgets::ScanSupervisor::scanFailed, &loop, &QEventLoop::quit);
    QTimer::singleShot(300000, &loop, &QEventLoop::quit);
    if (!window.scan()->start(settings)) {
      state.SkipWithError("the scan did not start");
      return;
    }
    loop.exec();
    probe.report(state);
  }
}

BENCHMARK(BM_EventLoopGapIdle)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_EventLoopGapDuringScan)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("pomeseg-bench"));
  QApplication::setApplicationName(QStringLiteral("pomeseg-bench"));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
