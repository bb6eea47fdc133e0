// QTest drives a complete simulated scan from the pomeseg program's --demo start-up: connect
// (the simulated arm), start, previewed moves, several views, the sampler, results, panels.
#include "app/gui/gui_launch.h"
#include "app/gui/gui_options.h"
#include "engine/core/color_map.h"
#include "engine/core/error.h"
#include "tests/support/gui_test_main.h"
#include "tests/support/image_compare.h"
#include "tests/support/test_paths.h"
#include "widgets/annotation/annotation_supervisor.h"
#include "widgets/scan/scan_panels.h"
#include "widgets/scan/scan_settings.h"
#include "widgets/scan/scan_supervisor.h"
#include "widgets/view/point_cloud_view.h"
#include "widgets/window/main_window.h"

#include <QApplication>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSet>
#include <QSettings>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTest>
#include <QTimer>

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>

namespace pomeseg::test {
namespace {

using widgets::MainWindow;
using widgets::ScanDisplay;
using widgets::ScanSettings;
using widgets::ScanSupervisor;

class DemoScanTest : public WindowTest {};

/// Saves a widget's image for inspection and returns it.
QImage grabPanel(QWidget* widget, const QString& name) {
  const QImage image = widget->grab().toImage();
  image.save(QString::fromStdString((failureArtifacts() / ("scan_" + name.toStdString() + ".png")).string()));
  return image;
}

TEST_F(DemoScanTest, QTestDrivesACompleteSimulatedScanFromTheDemoProgram) {
  // The program's own start-up, as `pomeseg --demo --preset trellis-dense --views 3 --seed 2`.
  const app::GuiOptions options = app::parseGuiOptions(
      {QStringLiteral("pomeseg"), QStringLiteral("--demo"), QStringLiteral("--preset"), QStringLiteral("trellis-dense"),
       QStringLiteral("--views"), QStringLiteral("3"), QStringLiteral("--seed"), QStringLiteral("2")});
  const std::unique_ptr<app::GuiLaunch> launch = app::launchGui(options);
  MainWindow& window = *launch->window;
  window.resize(1400, 900);
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  // The simulated orchard is shown first (the demo's own views), ready to scan.
  QSignalSpy loaded(&window, &MainWindow::loadFinished);
  ASSERT_TRUE(loaded.wait(120000)) << "the demo scene did not load";
  ASSERT_GT(window.view()->shownPoints(), 1000U);
  ScanSupervisor* scan = window.scan();
  ASSERT_NE(scan, nullptr);
  for (const char* dock : {"ScanDock", "CameraDock", "SamplerDock", "ApplesDock", "PlannersDock"}) {
    EXPECT_NE(window.findChild<QDockWidget*>(QString::fromLatin1(dock)), nullptr) << dock;
  }
  // The command line's scene is the Scan panel's; the operator picks the rest.
  ScanSettings settings = scan->panel()->settings();
  EXPECT_EQ(settings.preset, QStringLiteral("trellis-dense"));
  EXPECT_EQ(settings.views, 3);
  EXPECT_EQ(settings.seed, 2U);
  EXPECT_TRUE(settings.previewMoves) << "moves are previewed by default";
  EXPECT_TRUE(settings.realTimeArm) << "the simulated arm moves in real time by default";
  settings.sweeps = 45;
  settings.selection = planning::ViewSelection::Information;
  scan->panel()->setSettings(settings);

  // Each move is previewed (a ghost arm runs along the planned path), then executed while the
  // view follows the arm in real time.
  int previews = 0;
  std::size_t ghostLinks = 0;
  int armUpdates = 0;
  QObject::connect(scan->session(), &widgets::ScanSession::previewReady, [&](const widgets::MovePreviewUpdate& p) {
    ++previews;
    EXPECT_GT(p.duration(), 0.0);
    EXPECT_GE(p.positions.size(), 2U);
  });
  QObject::connect(scan->session(), &widgets::ScanSession::armMoved, [&](const robot::JointVector&) { ++armUpdates; });
  QTimer ghostProbe;
  ghostProbe.setInterval(50);
  QObject::connect(&ghostProbe, &QTimer::timeout, [&] {
    if (scan->preview()) {
      ghostLinks = std::max(ghostLinks, window.view()->armOverlay().thickLines.size());
    }
  });
  ghostProbe.start();

  QSignalSpy finished(scan, &ScanSupervisor::scanFinished);
  QSignalSpy failed(scan, &ScanSupervisor::scanFailed);
  // After each view the whole scene (map, arm, frustums, candidates) projects inside the view.
  int viewsInFrame = 0;
  int viewsSeen = 0;
  QObject::connect(scan->session(), &widgets::ScanSession::viewCaptured, [&](const widgets::ViewUpdate& v) {
    if (!v.map) {
      return;
    }
    ++viewsSeen;
    const core::Bounds box = scan->sceneBounds();
    const annotation::ScreenProjection projection = window.view()->screenProjection();
    bool inside = !box.empty();
    for (int corner = 0; corner < 8 && inside; ++corner) {
      const auto ndc = projection.ndc(Eigen::Vector3d((corner & 1) != 0 ? box.max.x() : box.min.x(),
                                                      (corner & 2) != 0 ? box.max.y() : box.min.y(),
                                                      (corner & 4) != 0 ? box.max.z() : box.min.z()));
      inside = ndc && ndc->cwiseAbs().maxCoeff() <= 1.02;
    }
    viewsInFrame += inside ? 1 : 0;
  });
  std::size_t candidateMarkers = 0;
  std::size_t trajectoryLines = 0;
  QObject::connect(scan->session(), &widgets::ScanSession::viewCaptured, [&](const widgets::ViewUpdate& v) {
    if (v.index >= 1) {
      candidateMarkers = std::max(candidateMarkers, v.overlay.markers.size());
      trajectoryLines = std::max(trajectoryLines, v.overlay.lines.size());
    }
  });
  QTest::mouseClick(scan->panel()->startButton(), Qt::LeftButton);
  EXPECT_TRUE(scan->session()->isRunning());
  EXPECT_FALSE(scan->panel()->startButton()->isEnabled());
  EXPECT_TRUE(scan->panel()->stopButton()->isEnabled());
  ASSERT_TRUE(finished.wait(240000) || !failed.isEmpty()) << "no result within 4 minutes";
  ASSERT_TRUE(failed.isEmpty()) << failed.first().first().toString().toStdString();
  // The event loop's latency is measured by a benchmark (pomeseg-bench-gui-latency), not asserted here.

  EXPECT_TRUE(scan->panel()->startButton()->isEnabled());
  EXPECT_GE(viewsSeen, 3);
  EXPECT_EQ(viewsInFrame, viewsSeen) << "the scene left the frame after some view";
  EXPECT_GT(scan->apples()->table()->rowCount(), 1);
  EXPECT_GE(scan->planners()->table()->rowCount(), 3);  // start view + 2 moves, with their attempts
  EXPECT_FALSE(scan->camera()->colorImage().isNull());
  EXPECT_FALSE(scan->camera()->depthImage().isNull());
  EXPECT_GT(scan->chainPlot()->samples(), 45U);
  EXPECT_EQ(scan->chainPlot()->burnIn(), widgets::runConfigOf(settings).segmentation.sampler.burnIn)
      << "the sweeps brought the run's burn-in";
  EXPECT_NE(scan->panel()->statusText().indexOf(QStringLiteral("apple")), -1)
      << scan->panel()->statusText().toStdString();
  ASSERT_TRUE(scan->outcome().entropy);
  // The 3D view's overlay: candidates while scanning; frustums, the arm and apple surfaces at the end.
  EXPECT_GT(candidateMarkers, 10U);
  EXPECT_GT(trajectoryLines, 3U * 8U);  // three frustums and more: the chosen pose and the trajectory
  const widgets::SceneOverlay& overlay = window.view()->overlay();
  EXPECT_EQ(overlay.lines.size(), 3U * 8U);                      // one frustum per view
  EXPECT_EQ(window.view()->armOverlay().thickLines.size(), 8U);  // the arm's links, where it stopped
  EXPECT_EQ(previews, 3) << "the start view and two moves";
  EXPECT_EQ(ghostLinks, 16U) << "the live arm and the preview's ghost";
  std::cout << "[ measured ] " << armUpdates << " arm poses drawn during the scan's moves\n";
  EXPECT_GT(armUpdates, 3 * 10) << "the arm is animated while it moves";
  EXPECT_EQ(overlay.meshes.size(), scan->outcome().apples.size());
  EXPECT_EQ(overlay.labels.size(), scan->outcome().apples.size()) << "each apple's id beside it";
  ASSERT_NE(window.view()->context(), nullptr) << "the filtered-out points as context";
  EXPECT_GT(window.view()->context()->size(), window.view()->cloud()->size()) << "the canopy outnumbers the apples";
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
  // The entropy's colour bar is in the view itself, not only at the bottom of the scrolled Scan dock.
  ASSERT_TRUE(window.view()->scalarBar().has_value());
  EXPECT_TRUE(window.view()->scalarBar()->title.contains(QStringLiteral("entropy")));
  EXPECT_NEAR(window.view()->scalarBar()->high, scan->outcome().entropyMax, 1e-9);
  EXPECT_GT(scalarBarPixels(view, core::ScalarPalette::Viridis), 150) << "no colour bar at the view's right edge";
  const core::Rgb8 low = core::viridis(0.0);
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
        upper = near(core::viridis(t));
      }
      highPixels += upper ? 1 : 0;
    }
  }
  EXPECT_GT(lowPixels, 100);
  // A few parts (often one, sometimes a small one seen edge-on: 4 pixels in one CI run) reach the top fifth; the
  // scale ends at the largest entropy, so that part is drawn there whatever its size.
  EXPECT_GT(highPixels, 0) << "the most uncertain parts are drawn at the top of the scale";
  std::cout << "[ measured ] entropy view: " << lowPixels << " pixels at the low end, " << highPixels
            << " in the top fifth\n";

  // The task layouts over a finished scan, at 1280 × 800 (their images are docs/images/layout_*.png).
  window.view()->setOverlay(scan->outcome().overlay);
  window.resize(1280, 800);
  scan->show(ScanDisplay::Objects);
  for (const auto& [layout, name] :
       {std::pair{widgets::TaskLayout::Scan, "scan"}, std::pair{widgets::TaskLayout::Review, "review"},
        std::pair{widgets::TaskLayout::Label, "label"}}) {
    window.applyLayout(layout);
    if (layout == widgets::TaskLayout::Label) {
      (void)window.annotation()->begin();
    }
    QTest::qWait(200);
    window.grab().save(
        QString::fromStdString((failureArtifacts() / (std::string("layout_") + name + ".png")).string()));
  }
  window.annotation()->end();
  window.resetLayout();

  // Selecting an apple focuses the view on it.
  const widgets::CameraPose before = window.view()->cameraPose();
  scan->apples()->table()->selectRow(0);
  const widgets::CameraPose after = window.view()->cameraPose();
  EXPECT_GT((after.focalPoint - before.focalPoint).norm(), 1e-6);
  EXPECT_NEAR((after.focalPoint - scan->outcome().apples.front().centre).norm(), 0.0, 1e-6);
}

TEST_F(DemoScanTest, TheProgramOffersWorkAnUnsavedSessionLeftBehind) {
  // A session labels with a box and quits without saving (the recovery files are its save on quit).
  {
    MainWindow second;
    second.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&second));
    auto cloud = std::make_shared<core::PointCloud>();
    for (int i = 0; i < 400; ++i) {
      cloud->points.emplace_back(1.0F, -0.2F + 0.001F * i, 0.0F);
      cloud->colors.push_back({100, 100, 100});
    }
    cloud->width = 400;
    second.view()->setCloud(cloud);
    (void)second.view()->renderImage();
    ASSERT_TRUE(second.annotation()->begin().isEmpty());
    second.annotation()->session()->setTool(widgets::AnnotationSupervisor::Tool::Box);
    QWidget* v = second.view();
    QTest::mousePress(v, Qt::LeftButton, Qt::NoModifier, QPoint(5, 5));
    QMouseEvent move(QEvent::MouseMove, QPointF(v->width() - 5, v->height() - 5),
                     v->mapToGlobal(QPointF(v->width() - 5, v->height() - 5)), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QApplication::sendEvent(v, &move);
    QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, QPoint(v->width() - 5, v->height() - 5));
    ASSERT_TRUE(second.annotation()->session()->document().modified());
    second.close();
  }
  // The program starts: it asks, the operator says Yes, the labels are back.
  // Answered whenever the question shows (a loaded machine may take a while to open it).
  QString question;
  QTimer answer;
  QObject::connect(&answer, &QTimer::timeout, [&] {
    if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
        box != nullptr && question.isEmpty()) {
      question = box->text();
      box->button(QMessageBox::Yes)->click();
    }
  });
  answer.start(20);
  const std::unique_ptr<app::GuiLaunch> launch = app::launchGui(app::parseGuiOptions({QStringLiteral("pomeseg")}));
  EXPECT_NE(question.indexOf(QStringLiteral("400 points")), -1) << question.toStdString();
  ASSERT_TRUE(launch->window->annotation()->active());
  EXPECT_EQ(launch->window->annotation()->session()->document().size(), 400U);
  const auto& classes = launch->window->annotation()->session()->document().labels().classes;
  EXPECT_GT(std::count(classes.begin(), classes.end(), std::uint16_t{1}), 100);
  // The status bar and the Cloud panel describe the recovered cloud, not "No cloud".
  (void)launch->window->view()->renderImage();
  auto* status = launch->window->findChild<QLabel*>(QStringLiteral("StatusPoints"));
  ASSERT_NE(status, nullptr);
  EXPECT_EQ(status->text(), QStringLiteral("400 points")) << status->text().toStdString();
  launch->window->annotation()->discardRecovery();
}

TEST(GuiOptions, ASceneFileInsteadOfThePreset) {
  const TempDir dir;
  writeFile(dir / "scene.json", readFile(datasets() / "scenes" / "single-apple.json"));
  const QString file = QString::fromStdString((dir / "scene.json").string());
  const app::GuiOptions options = app::parseGuiOptions({QStringLiteral("pomeseg"), QStringLiteral("--scene"), file});
  EXPECT_EQ(options.preset, file);
  EXPECT_TRUE(options.sceneGiven);
  EXPECT_THROW((void)app::parseGuiOptions({QStringLiteral("pomeseg"), QStringLiteral("--scene"),
                                           QString::fromStdString((dir / "none.json").string())}),
               core::InputError);
  EXPECT_THROW((void)app::parseGuiOptions({QStringLiteral("pomeseg"), QStringLiteral("--scene"), file,
                                           QStringLiteral("--preset"), QStringLiteral("trellis-demo")}),
               core::InputError);
}

TEST(GuiOptions, ScanListBindingsAndPresetsFromTheEngine) {
  EXPECT_TRUE(app::parseGuiOptions({QStringLiteral("pomeseg"), QStringLiteral("--scan")}).scan);
  EXPECT_TRUE(app::parseGuiOptions({QStringLiteral("pomeseg"), QStringLiteral("--list-bindings")}).listBindings);
  EXPECT_FALSE(app::parseGuiOptions({QStringLiteral("pomeseg")}).scan);
  try {
    (void)app::parseGuiOptions({QStringLiteral("pomeseg"), QStringLiteral("--scan"), QStringLiteral("cloud.pcd")});
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(e.reason().find("--scan"), std::string::npos) << e.what();
  }
  try {
    (void)app::parseGuiOptions({QStringLiteral("pomeseg"), QStringLiteral("--preset"), QStringLiteral("orchard")});
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    for (const char* preset : {"trellis-demo", "trellis-dense", "trellis-deep", "single-apple"}) {
      EXPECT_NE(e.reason().find(preset), std::string::npos) << e.what();
    }
  }
}

TEST_F(DemoScanTest, ScanStartsTheActiveScanAtOnce) {
  const std::unique_ptr<app::GuiLaunch> launch = app::launchGui(app::parseGuiOptions(
      {QStringLiteral("pomeseg"), QStringLiteral("--scan"), QStringLiteral("--views"), QStringLiteral("1")}));
  widgets::ScanSupervisor* scan = launch->window->scan();
  EXPECT_TRUE(scan->session()->isRunning()) << "started with the window";
  EXPECT_EQ(scan->panel()->settings().views, 1);
  scan->stop();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !scan->session()->isRunning(); }, 60000));
}

}  // namespace
}  // namespace pomeseg::test
