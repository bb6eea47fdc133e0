// The scan docks: a complete simulated scan driven from the main window, live samples, results,
// planner states, camera images, entropy colouring with its colour bar, errors and stop.
#include "widgets/scan_supervisor.h"

#include "tests/support/gui_test_main.h"
#include "tests/support/test_paths.h"
#include "widgets/main_window.h"
#include "widgets/pipeline_settings.h"
#include "widgets/point_cloud_view.h"

#include <QDockWidget>
#include <QElapsedTimer>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTest>
#include <QTimer>

#include <gtest/gtest.h>

#include <iostream>

namespace pomeseg::test {
namespace {

using widgets::MainWindow;
using widgets::ScanDisplay;
using widgets::ScanSettings;
using widgets::ScanSupervisor;

class ScanSupervisorTest : public VtkCleanTest {
 protected:
  void SetUp() override {
    VtkCleanTest::SetUp();
    QSettings().clear();
  }
  void TearDown() override {
    QSettings().clear();
    VtkCleanTest::TearDown();
  }
};

/// Saves a widget's image for inspection and returns it.
QImage grabPanel(QWidget* widget, const QString& name) {
  const QImage image = widget->grab().toImage();
  image.save(QString::fromStdString((failureArtifacts() / ("scan_" + name.toStdString() + ".png")).string()));
  return image;
}

/// How many distinct colours (coarsely quantised) an image holds: a blank panel has one or two.
int distinctColours(const QImage& image) {
  QSet<QRgb> colours;
  for (int y = 0; y < image.height(); y += 2) {
    for (int x = 0; x < image.width(); x += 2) {
      colours.insert(image.pixel(x, y) & 0xF0F0F0U);
    }
  }
  return static_cast<int>(colours.size());
}

TEST_F(ScanSupervisorTest, RunsACompleteSimulatedScanWithoutBlockingTheWindow) {
  MainWindow window;
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ScanSupervisor* scan = window.scan();
  ASSERT_NE(scan, nullptr);
  for (const char* dock : {"ScanDock", "CameraDock", "SamplerDock", "ApplesDock", "PlannersDock"}) {
    EXPECT_NE(window.findChild<QDockWidget*>(QString::fromLatin1(dock)), nullptr) << dock;
  }
  ScanSettings settings;
  settings.preset = QStringLiteral("trellis-dense");
  settings.views = 3;
  settings.seed = 2;
  settings.sweeps = 45;
  settings.selection = QStringLiteral("information");
  scan->panel()->setSettings(settings);

  // Event-loop latency: a 10 ms timer measures the longest gap between its ticks.
  QElapsedTimer clock;
  qint64 last = 0;
  qint64 worst = 0;
  qint64 worstSampling = 0;
  bool sampling = false;
  QObject::connect(scan->session(), &widgets::ScanSession::sweepDone, [&] { sampling = true; });
  QTimer probe;
  probe.setInterval(10);
  QObject::connect(&probe, &QTimer::timeout, [&] {
    const qint64 now = clock.elapsed();
    worst = std::max(worst, now - last);
    if (sampling) {
      worstSampling = std::max(worstSampling, now - last);
    }
    last = now;
  });
  QSignalSpy finished(scan, &ScanSupervisor::scanFinished);
  QSignalSpy failed(scan, &ScanSupervisor::scanFailed);
  std::size_t candidateMarkers = 0;
  std::size_t trajectoryLines = 0;
  QObject::connect(scan->session(), &widgets::ScanSession::viewCaptured, [&](const widgets::ViewUpdate& v) {
    if (v.index >= 1) {
      candidateMarkers = std::max(candidateMarkers, v.overlay.markers.size());
      trajectoryLines = std::max(trajectoryLines, v.overlay.lines.size());
    }
  });
  clock.start();
  probe.start();
  QTest::mouseClick(scan->panel()->startButton(), Qt::LeftButton);
  EXPECT_TRUE(scan->session()->isRunning());
  EXPECT_FALSE(scan->panel()->startButton()->isEnabled());
  EXPECT_TRUE(scan->panel()->stopButton()->isEnabled());
  ASSERT_TRUE(finished.wait(240000) || !failed.isEmpty()) << "no result within 4 minutes";
  probe.stop();
  ASSERT_TRUE(failed.isEmpty()) << failed.first().first().toString().toStdString();
  std::cout << "[ measured ] event-loop latency: worst gap " << worst << " ms between 10 ms ticks over the whole scan, "
            << worstSampling << " ms while the sampler ran\n";
  // Loose bounds: this catches a GUI thread that does the work itself (gaps of seconds) without
  // failing on a loaded machine; the figures to quote are measured idle (README).
  EXPECT_LT(worst, 2000) << "the window stalled";
  EXPECT_LT(worstSampling, 1000) << "the window stalled while the sampler ran";

  EXPECT_TRUE(scan->panel()->startButton()->isEnabled());
  EXPECT_GT(scan->apples()->table()->rowCount(), 1);
  EXPECT_GE(scan->planners()->table()->rowCount(), 3);  // start view + 2 moves, with their attempts
  EXPECT_FALSE(scan->camera()->colorImage().isNull());
  EXPECT_FALSE(scan->camera()->depthImage().isNull());
  EXPECT_GT(scan->chainPlot()->samples(), 45U);
  EXPECT_NE(scan->panel()->statusText().indexOf(QStringLiteral("apple")), -1)
      << scan->panel()->statusText().toStdString();
  ASSERT_TRUE(scan->outcome().entropy);
  // The 3D view's overlay: candidates while scanning; frustums, the arm and apple surfaces at the end.
  EXPECT_GT(candidateMarkers, 10U);
  EXPECT_GT(trajectoryLines, 3U * 8U);  // three frustums and more: the chosen pose and the trajectory
  const widgets::SceneOverlay& overlay = window.view()->overlay();
  EXPECT_EQ(overlay.lines.size(), 3U * 8U);  // one frustum per view
  EXPECT_EQ(overlay.thickLines.size(), 8U);  // the arm's links
  EXPECT_EQ(overlay.meshes.size(), scan->outcome().apples.size());
  EXPECT_TRUE(scan->surfaceColorBar()->isVisible());
  window.view()->renderImage().save(QString::fromStdString((failureArtifacts() / "scan_view_overlay.png").string()));

  EXPECT_GT(distinctColours(grabPanel(scan->camera(), QStringLiteral("camera"))), 20);
  EXPECT_GT(distinctColours(grabPanel(scan->chainPlot(), QStringLiteral("sampler"))), 3);
  EXPECT_GT(distinctColours(grabPanel(scan->apples(), QStringLiteral("apples"))), 2);
  EXPECT_GT(distinctColours(grabPanel(scan->planners(), QStringLiteral("planners"))), 2);

  // Entropy colouring: the colour bar appears and the rendered view holds both ends of the scale
  // (counted on the parts alone: the apple surfaces would cover them).
  window.view()->setOverlay({});
  scan->show(ScanDisplay::Entropy);
  EXPECT_TRUE(scan->colorBar()->isVisible());
  EXPECT_GT(distinctColours(grabPanel(scan->colorBar(), QStringLiteral("colorbar"))), 10);
  const QImage view = window.view()->renderImage();
  view.save(QString::fromStdString((failureArtifacts() / "scan_entropy_view.png").string()));
  const core::Rgb8 low = widgets::scalarColor(0.0);
  int lowPixels = 0;
  int highPixels = 0;
  for (int y = 0; y < view.height(); ++y) {
    for (int x = 0; x < view.width(); ++x) {
      const QColor c = view.pixelColor(x, y);
      const auto near = [&](const core::Rgb8& t) {
        return std::abs(c.red() - t.r) < 25 && std::abs(c.green() - t.g) < 25 && std::abs(c.blue() - t.b) < 25;
      };
      lowPixels += near(low) ? 1 : 0;
      // The upper fifth of the scale (t ≥ 0.8).
      bool upper = false;
      for (double t = 0.8; t <= 1.0001 && !upper; t += 0.04) {
        upper = near(widgets::scalarColor(t));
      }
      highPixels += upper ? 1 : 0;
    }
  }
  EXPECT_GT(lowPixels, 100);
  EXPECT_GT(highPixels, 20) << "the most uncertain parts are drawn at the top of the scale";
  std::cout << "[ measured ] entropy view: " << lowPixels << " pixels at the low end, " << highPixels
            << " in the top fifth\n";

  // Selecting an apple focuses the view on it.
  const widgets::CameraPose before = window.view()->cameraPose();
  scan->apples()->table()->selectRow(0);
  const widgets::CameraPose after = window.view()->cameraPose();
  EXPECT_GT((after.focalPoint - before.focalPoint).norm(), 1e-6);
  EXPECT_NEAR((after.focalPoint - scan->outcome().apples.front().centre).norm(), 0.0, 1e-6);
}

TEST_F(ScanSupervisorTest, AnUnreachableArmdIsAVisibleErrorAndTheScanCanBeRestarted) {
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ScanSupervisor* scan = window.scan();
  ScanSettings settings;
  settings.armd = QStringLiteral("127.0.0.1:1");
  settings.views = 2;
  QSignalSpy failed(scan, &ScanSupervisor::scanFailed);
  ASSERT_TRUE(scan->start(settings));
  ASSERT_TRUE(failed.wait(30000));
  EXPECT_NE(failed.first().first().toString().indexOf(QStringLiteral("pomeseg-armd at 127.0.0.1:1")), -1);
  EXPECT_NE(scan->panel()->statusText().indexOf(QStringLiteral("Scan failed")), -1);
  EXPECT_TRUE(scan->panel()->startButton()->isEnabled());
  EXPECT_FALSE(scan->session()->isRunning());
}

TEST_F(ScanSupervisorTest, StopEndsAScanPromptlyAndPauseHoldsIt) {
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ScanSupervisor* scan = window.scan();
  ScanSettings settings;
  settings.views = 6;
  QSignalSpy failed(scan, &ScanSupervisor::scanFailed);
  QSignalSpy finished(scan, &ScanSupervisor::scanFinished);
  ASSERT_TRUE(scan->start(settings));
  QTest::mouseClick(scan->panel()->pauseButton(), Qt::LeftButton);
  EXPECT_TRUE(scan->session()->isPaused());
  QTest::qWait(1500);
  QTest::mouseClick(scan->panel()->pauseButton(), Qt::LeftButton);
  EXPECT_FALSE(scan->session()->isPaused());
  QTest::qWait(300);
  QElapsedTimer clock;
  clock.start();
  QTest::mouseClick(scan->panel()->stopButton(), Qt::LeftButton);
  ASSERT_TRUE(failed.wait(20000)) << "finished: " << finished.size() << ", running: " << scan->session()->isRunning();
  EXPECT_TRUE(finished.isEmpty());
  EXPECT_LT(clock.elapsed(), 15000);
  EXPECT_NE(scan->panel()->statusText().indexOf(QStringLiteral("Stopped")), -1)
      << scan->panel()->statusText().toStdString();
  EXPECT_TRUE(scan->panel()->startButton()->isEnabled());
}

TEST_F(ScanSupervisorTest, EscapeStopsTheScanFromAnywhereInTheWindow) {
  MainWindow window;
  window.show();
  window.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
  ScanSupervisor* scan = window.scan();
  ScanSettings settings;
  settings.views = 6;
  QSignalSpy failed(scan, &ScanSupervisor::scanFailed);
  ASSERT_TRUE(scan->start(settings));
  QTest::qWait(500);
  QTest::keyClick(window.view(), Qt::Key_Escape);
  ASSERT_TRUE(failed.wait(20000));
  EXPECT_NE(scan->panel()->statusText().indexOf(QStringLiteral("Stopped")), -1);
}

TEST_F(ScanSupervisorTest, ScanSettingsSurviveARestart) {
  {
    MainWindow window;
    ScanSettings s;
    s.preset = QStringLiteral("trellis-dense");
    s.views = 7;
    s.selection = QStringLiteral("information");
    s.planner = QStringLiteral("chomp");
    s.armd = QStringLiteral("127.0.0.1:5000");
    s.sweeps = 300;
    s.alpha = 1.25;
    window.scan()->panel()->setSettings(s);
    window.saveSettings();
  }
  MainWindow again;
  const ScanSettings back = again.scan()->panel()->settings();
  EXPECT_EQ(back.preset, QStringLiteral("trellis-dense"));
  EXPECT_EQ(back.views, 7);
  EXPECT_EQ(back.selection, QStringLiteral("information"));
  EXPECT_EQ(back.planner, QStringLiteral("chomp"));
  EXPECT_EQ(back.armd, QStringLiteral("127.0.0.1:5000"));
  EXPECT_EQ(back.sweeps, 300);
  EXPECT_DOUBLE_EQ(back.alpha, 1.25);
}

TEST_F(ScanSupervisorTest, TheHeightColouringHasAColourBarWithTheCloudsRange) {
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  auto cloud = std::make_shared<core::PointCloud>();
  for (int i = 0; i <= 100; ++i) {
    cloud->points.emplace_back(0.01F * i, 0.0F, -0.2F + 0.01F * i);
  }
  window.view()->setCloud(cloud);
  window.setColorMode(widgets::ColorMode::Height);
  (void)window.view()->renderImage();
  QTest::qWait(100);
  const auto range = window.view()->heightRange();
  ASSERT_TRUE(range.has_value());
  EXPECT_NEAR(range->first, -0.2, 1e-5);
  EXPECT_NEAR(range->second, 0.8, 1e-5);
  EXPECT_TRUE(window.heightColorBar()->isVisible());
  window.setColorMode(widgets::ColorMode::Uniform);
  (void)window.view()->renderImage();
  QTest::qWait(100);
  EXPECT_FALSE(window.view()->heightRange().has_value());
  EXPECT_FALSE(window.heightColorBar()->isVisible());
}

TEST(PipelineSettings, TheDefaultsParseAndBadDocumentsNameTheirFault) {
  QString error;
  const auto defaults = widgets::parsePipelineSettings(widgets::defaultPipelineSettingsJson(), error);
  ASSERT_TRUE(defaults.has_value()) << error.toStdString();
  EXPECT_EQ(defaults->segmentation.method, "dp-gpis");
  EXPECT_FALSE(widgets::parsePipelineSettings(QStringLiteral("{"), error).has_value());
  EXPECT_NE(error.indexOf(QStringLiteral("not valid JSON")), -1) << error.toStdString();
  EXPECT_FALSE(widgets::parsePipelineSettings(QStringLiteral("[1]"), error).has_value());
  EXPECT_FALSE(
      widgets::parsePipelineSettings(QStringLiteral(R"({"segmentation": {"no_such_key": 1}})"), error).has_value());
  EXPECT_NE(error.indexOf(QStringLiteral("no_such_key")), -1) << error.toStdString();
}

TEST_F(ScanSupervisorTest, TheSettingsDialogKeepsAnInvalidDocumentOpenWithItsError) {
  widgets::PipelineSettingsDialog dialog(QString{});
  dialog.show();
  EXPECT_FALSE(dialog.json().isEmpty());  // starts from the defaults
  auto* editor = dialog.findChild<QPlainTextEdit*>();
  ASSERT_NE(editor, nullptr);
  editor->setPlainText(QStringLiteral(R"({"segmentation": {"sampler": {"sweeps": "many"}}})"));
  dialog.accept();
  EXPECT_TRUE(dialog.isVisible());
  EXPECT_FALSE(dialog.error().isEmpty());
  editor->setPlainText(widgets::defaultPipelineSettingsJson());
  dialog.accept();
  EXPECT_FALSE(dialog.isVisible());
  EXPECT_EQ(dialog.result(), QDialog::Accepted);
}

TEST_F(ScanSupervisorTest, ABadPipelineDocumentFailsTheScanWithItsReason) {
  MainWindow window;
  ScanSettings settings;
  settings.views = 2;
  settings.pipelineJson = QStringLiteral(R"({"no_such_stage": {}})");
  QSignalSpy failed(window.scan(), &ScanSupervisor::scanFailed);
  ASSERT_TRUE(window.scan()->start(settings));
  ASSERT_TRUE(failed.wait(10000));
  EXPECT_NE(failed.first().first().toString().indexOf(QStringLiteral("no_such_stage")), -1)
      << failed.first().first().toString().toStdString();
}

}  // namespace
}  // namespace pomeseg::test
