// The scan docks: a complete simulated scan driven from the main window, live samples, results,
// planner states, camera images, entropy colouring with its colour bar, errors and stop.
#include "widgets/scan/scan_supervisor.h"

#include "engine/core/color_map.h"
#include "tests/support/eigen_matchers.h"
#include "tests/support/gui_test_main.h"
#include "tests/support/image_compare.h"
#include "tests/support/test_paths.h"
#include "widgets/annotation/annotation_supervisor.h"
#include "widgets/scan/pipeline_settings.h"
#include "widgets/scan/scan_panels.h"
#include "widgets/view/point_cloud_view.h"
#include "widgets/window/main_window.h"

#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableWidget>
#include <QTest>
#include <QTimer>
#include <QTreeWidget>
#include <QWheelEvent>

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iostream>

namespace pomeseg::test {
namespace {

using widgets::MainWindow;
using widgets::ScanDisplay;
using widgets::ScanSettings;
using widgets::ScanSupervisor;

class ScanSupervisorTest : public WindowTest {};

TEST_F(ScanSupervisorTest, AConfirmedPreviewWaitsForTheOperatorAndSkipTriesTheNextViewpoint) {
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ScanSupervisor* scan = window.scan();
  ScanSettings settings;
  settings.views = 2;
  settings.sweeps = 20;
  settings.chains = 1;
  settings.confirmMoves = true;
  settings.realTimeArm = false;
  QSignalSpy finished(scan, &ScanSupervisor::scanFinished);
  QSignalSpy failed(scan, &ScanSupervisor::scanFailed);
  QSignalSpy previews(scan->session(), &widgets::ScanSession::previewReady);
  QStringList log;
  QObject::connect(scan, &ScanSupervisor::logLine, [&](const QString& line) { log << line; });
  std::vector<robot::JointVector> armPoses;
  QObject::connect(scan->session(), &widgets::ScanSession::armMoved,
                   [&](const robot::JointVector& q) { armPoses.push_back(q); });
  ASSERT_TRUE(scan->start(settings));

  // The start view's move: planned and shown, and the arm holds still until Execute.
  ASSERT_TRUE(previews.isValid());
  ASSERT_TRUE(QTest::qWaitFor([&] { return previews.size() == 1; }, 60000));
  ASSERT_TRUE(scan->preview().has_value());
  EXPECT_TRUE(scan->panel()->executeButton()->isEnabled());
  EXPECT_TRUE(scan->panel()->skipButton()->isEnabled());
  EXPECT_NE(scan->panel()->previewText().indexOf(QStringLiteral("Execute")), -1)
      << scan->panel()->previewText().toStdString();
  const std::size_t posesBefore = armPoses.size();
  QTest::qWait(1200);  // longer than one playthrough: a confirmed preview loops, it does not execute
  EXPECT_TRUE(scan->preview().has_value());
  EXPECT_EQ(armPoses.size(), posesBefore) << "the arm moved before the operator confirmed";
  EXPECT_EQ(window.view()->armOverlay().thickLines.size(), 16U) << "the live arm and the preview's ghost";
  EXPECT_GT(window.view()->armOverlay().lines.size(), 8U) << "the target's frustum and the planned camera path";
  window.view()->frameBounds(scan->sceneBounds());  // the whole arm in view, as after each captured view
  const QImage ghost = window.view()->renderImage();
  int ghostPixels = 0;
  for (int y = 0; y < ghost.height(); ++y) {
    for (int x = 0; x < ghost.width(); ++x) {
      ghostPixels += colorNear(ghost.pixelColor(x, y), QColor(0, 200, 230), 30) ? 1 : 0;
    }
  }
  EXPECT_GT(ghostPixels, 50) << saveForInspection(ghost, "scan_preview_ghost");
  QTest::mouseClick(scan->panel()->executeButton(), Qt::LeftButton);
  EXPECT_FALSE(scan->preview().has_value());
  EXPECT_FALSE(scan->panel()->executeButton()->isEnabled());

  // View 2's first candidate is skipped: the next best is planned and previewed.
  ASSERT_TRUE(QTest::qWaitFor([&] { return previews.size() == 2; }, 60000));
  const int viewOfFirst = scan->preview()->view;
  EXPECT_EQ(viewOfFirst, 1);
  const auto firstTarget = scan->preview()->target;
  EXPECT_EQ(scan->panel()->skipButton()->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_K));
  EXPECT_EQ(scan->panel()->executeButton()->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_Return));
  QTest::mouseClick(scan->panel()->skipButton(), Qt::LeftButton);
  ASSERT_TRUE(QTest::qWaitFor([&] { return previews.size() == 3; }, 60000));
  EXPECT_EQ(scan->preview()->view, 1);
  EXPECT_NOT_APPROX_WITHIN(scan->preview()->target, firstTarget, 1e-9) << "another viewpoint";
  QTest::mouseClick(scan->panel()->executeButton(), Qt::LeftButton);
  ASSERT_TRUE(QTest::qWaitFor([&] { return !finished.isEmpty() || !failed.isEmpty(); }, 120000));
  ASSERT_TRUE(failed.isEmpty()) << failed.first().first().toString().toStdString();
  EXPECT_EQ(previews.size(), 3);
  EXPECT_GT(scan->planners()->table()->rowCount(), 2);
  ASSERT_FALSE(armPoses.empty());
  EXPECT_EQ(window.view()->armOverlay().thickLines.size(), 8U);
  // The posterior streamed: a first one before view 2, and the final sampler continued it (it did not restart).
  EXPECT_TRUE(scan->outcome().segmentationContinued);
  EXPECT_FALSE(log.filter(QStringLiteral("first posterior in")).isEmpty()) << log.join('\n').toStdString();
  EXPECT_FALSE(log.filter(QStringLiteral("the chains continued the scan's posterior")).isEmpty())
      << log.join('\n').toStdString();
  // The segmentation's point estimate becomes the annotation's suggestions: one review item per
  // apple found, and accepting one labels its points.
  widgets::AnnotationSupervisor* annotation = window.annotation();
  ASSERT_TRUE(annotation->session()->hasSuggestions());
  ASSERT_TRUE(annotation->begin().isEmpty());
  EXPECT_EQ(annotation->session()->reviewItems().size(), scan->outcome().apples.size());
  ASSERT_FALSE(scan->outcome().apples.empty());
  ASSERT_TRUE(annotation->session()->reviewNext());
  EXPECT_EQ(annotation->session()->acceptReviewItem(), annotation->session()->reviewItems().front().points.size());
}

TEST_F(ScanSupervisorTest, NextViewCapturesOneViewAtATimeAndStopEndsIt) {
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ScanSupervisor* scan = window.scan();
  ScanSettings settings;
  settings.views = 4;
  settings.previewMoves = false;
  settings.realTimeArm = false;
  scan->panel()->setSettings(settings);
  QSignalSpy views(scan->session(), &widgets::ScanSession::viewCaptured);
  QSignalSpy paused(scan->session(), &widgets::ScanSession::pausedChanged);
  QSignalSpy failed(scan, &ScanSupervisor::scanFailed);
  // Idle: Next view starts a scan that pauses after its first view.
  QTest::mouseClick(scan->panel()->nextViewButton(), Qt::LeftButton);
  EXPECT_TRUE(scan->session()->isRunning());
  ASSERT_TRUE(QTest::qWaitFor([&] { return views.size() == 1; }, 60000));
  ASSERT_TRUE(QTest::qWaitFor([&] { return scan->session()->isPaused(); }, 5000));
  ASSERT_TRUE(QTest::qWaitFor([&] { return scan->panel()->pauseButton()->isChecked(); }, 5000));
  EXPECT_EQ(scan->panel()->pauseButton()->text(), QStringLiteral("Resume"));
  QTest::qWait(1000);
  EXPECT_EQ(views.size(), 1) << "paused after one view";
  // Next view again: one more, then paused again.
  QTest::mouseClick(scan->panel()->nextViewButton(), Qt::LeftButton);
  EXPECT_FALSE(scan->session()->isPaused());
  ASSERT_TRUE(QTest::qWaitFor([&] { return views.size() == 2; }, 60000));
  ASSERT_TRUE(QTest::qWaitFor([&] { return scan->session()->isPaused(); }, 5000));
  QTest::qWait(500);
  EXPECT_EQ(views.size(), 2);
  EXPECT_EQ(views.last().first().value<widgets::ViewUpdate>().index, 1);
  QTest::mouseClick(scan->panel()->stopButton(), Qt::LeftButton);
  ASSERT_TRUE(failed.wait(20000));
  EXPECT_FALSE(scan->session()->isRunning());
  EXPECT_FALSE(scan->panel()->pauseButton()->isChecked());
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

TEST_F(ScanSupervisorTest, TheRosCameraWithoutAMasterIsAVisibleErrorAndTheChoiceIsKept) {
  // No master on this port: the scan ends with the master named, within the camera's timeout.
  const std::string nowhere = "http://127.0.0.1:9";
  ::setenv("ROS_MASTER_URI", nowhere.c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  {
    MainWindow window;
    window.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
    ScanSupervisor* scan = window.scan();
    ScanSettings settings = scan->panel()->settings();
    settings.camera = widgets::CameraChoice::Ros;
    settings.rosColor = QStringLiteral("/sr300/color/image_raw");
    settings.rosDepthUnits = 0.000124986647;
    settings.views = 2;
    scan->panel()->setSettings(settings);
    EXPECT_EQ(scan->panel()->settings().camera, widgets::CameraChoice::Ros);
    QSignalSpy failed(scan, &ScanSupervisor::scanFailed);
    QElapsedTimer timer;
    timer.start();
    ASSERT_TRUE(scan->start(scan->panel()->settings()));
    ASSERT_TRUE(QTest::qWaitFor([&] { return !failed.isEmpty(); }, 30000));
    EXPECT_LT(timer.elapsed(), 20000);
    const QString message = failed.first().first().toString();
    EXPECT_NE(message.indexOf(QStringLiteral("ROS master ") + QString::fromStdString(nowhere)), -1)
        << message.toStdString();
    EXPECT_NE(scan->panel()->statusText().indexOf(QStringLiteral("Scan failed")), -1);
    EXPECT_TRUE(scan->panel()->startButton()->isEnabled());
    window.saveSettings();  // as closing the window does
  }
  // The choice survives a restart of the window.
  MainWindow again;
  const ScanSettings restored = again.scan()->panel()->settings();
  EXPECT_EQ(restored.camera, widgets::CameraChoice::Ros);
  EXPECT_EQ(restored.rosColor, QStringLiteral("/sr300/color/image_raw"));
  EXPECT_NEAR(restored.rosDepthUnits, 0.000124986647, 1e-12);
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
  // The stop may already have been reported while the key was handled (a loaded machine): count it too.
  ASSERT_TRUE(failed.count() > 0 || failed.wait(20000));
  EXPECT_NE(scan->panel()->statusText().indexOf(QStringLiteral("Stopped")), -1);
}

TEST_F(ScanSupervisorTest, ScanSettingsSurviveARestart) {
  {
    MainWindow window;
    ScanSettings s;
    s.preset = QStringLiteral("trellis-dense");
    s.views = 7;
    s.selection = planning::ViewSelection::Information;
    s.planner = QStringLiteral("chomp");
    s.armd = QStringLiteral("127.0.0.1:5000");
    s.sweeps = 300;
    s.alpha = 1.25;
    s.previewMoves = true;
    s.confirmMoves = true;
    s.realTimeArm = false;
    s.mountFile = QStringLiteral("/calibrations/mount.json");
    window.scan()->panel()->setSettings(s);
    window.saveSettings();
  }
  MainWindow again;
  const ScanSettings back = again.scan()->panel()->settings();
  EXPECT_EQ(back.preset, QStringLiteral("trellis-dense"));
  EXPECT_EQ(back.views, 7);
  EXPECT_EQ(back.selection, planning::ViewSelection::Information);
  EXPECT_EQ(back.planner, QStringLiteral("chomp"));
  EXPECT_EQ(back.armd, QStringLiteral("127.0.0.1:5000"));
  EXPECT_EQ(back.sweeps, 300);
  EXPECT_DOUBLE_EQ(back.alpha, 1.25);
  EXPECT_TRUE(back.confirmMoves);
  EXPECT_FALSE(back.realTimeArm);
  EXPECT_EQ(back.mountFile, QStringLiteral("/calibrations/mount.json")) << "the camera mount file is kept";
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
  // The bar is drawn in the 3D view too, at its right edge, in the points' palette.
  ASSERT_TRUE(window.view()->scalarBar().has_value());
  EXPECT_TRUE(window.view()->scalarBar()->title.contains(QStringLiteral("height")));
  EXPECT_NEAR(window.view()->scalarBar()->low, -0.2, 1e-5);
  const QImage withBar = window.view()->renderImage();
  const int barPixels = scalarBarPixels(withBar, core::ScalarPalette::Viridis);
  EXPECT_GT(barPixels, 150) << saveForInspection(withBar, "height_bar_in_view");
  window.setColorMode(widgets::ColorMode::Uniform);
  const QImage withoutBar = window.view()->renderImage();
  QTest::qWait(100);
  EXPECT_FALSE(window.view()->heightRange().has_value());
  EXPECT_FALSE(window.heightColorBar()->isVisible());
  EXPECT_FALSE(window.view()->scalarBar().has_value());
  EXPECT_LT(scalarBarPixels(withoutBar, core::ScalarPalette::Viridis), barPixels / 10)
      << saveForInspection(withoutBar, "no_bar_in_view");
}

/// A wheel turn over `target` at its centre (one notch, 120 eighths of a degree, down when negative).
void turnWheel(QWidget* target, int notches) {
  const QPointF at(target->width() / 2.0, target->height() / 2.0);
  QWheelEvent wheel(at, target->mapToGlobal(at), QPoint(), QPoint(0, 120 * notches), Qt::NoButton, Qt::NoModifier,
                    Qt::NoScrollPhase, false);
  QApplication::sendEvent(target, &wheel);
}

TEST_F(ScanSupervisorTest, TheWheelScrollsTheScanDockAndEditsAFieldOnlyOnceItHasTheFocus) {
  MainWindow window;
  window.resize(1280, 800);
  window.show();
  window.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
  auto* dock = window.findChild<QDockWidget*>(QStringLiteral("ScanDock"));
  ASSERT_NE(dock, nullptr);
  auto* scroll = qobject_cast<QScrollArea*>(dock->widget());
  ASSERT_NE(scroll, nullptr);
  auto* sweeps = dock->findChild<QSpinBox*>(QStringLiteral("Sweeps"));
  ASSERT_NE(sweeps, nullptr);
  scroll->ensureWidgetVisible(sweeps);
  QTest::qWait(50);
  const int value = sweeps->value();
  const int scrolled = scroll->verticalScrollBar()->value();
  window.view()->setFocus();
  turnWheel(sweeps, -3);
  QTest::qWait(50);
  EXPECT_EQ(sweeps->value(), value) << "an unfocused spin box must not take the wheel";
  if (scroll->verticalScrollBar()->maximum() > 0) {
    EXPECT_NE(scroll->verticalScrollBar()->value(), scrolled) << "the wheel scrolls the dock instead";
  }
  // Another test's window on the shared display can take the activation for a moment (ctest -j2 under one Xvfb):
  // activate and focus until the field has the focus.
  ASSERT_TRUE(QTest::qWaitFor(
      [&] {
        window.activateWindow();
        sweeps->setFocus();
        return sweeps->hasFocus();
      },
      5000));
  turnWheel(sweeps, 1);
  EXPECT_EQ(sweeps->value(), value + sweeps->singleStep()) << "a focused field still takes the wheel";
}

TEST_F(ScanSupervisorTest, ColourKeysAndTheShowBoxAgreeWithWhatTheViewShows) {
  MainWindow window;
  window.show();
  window.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
  auto* dock = window.findChild<QDockWidget*>(QStringLiteral("ScanDock"));
  ASSERT_NE(dock, nullptr);
  auto* showBox = dock->findChild<QComboBox*>(QStringLiteral("ScanShow"));
  ASSERT_NE(showBox, nullptr);
  const auto checkedColour = [&window] {
    for (QAction* a : window.findChildren<QAction*>()) {
      if (a->isCheckable() && a->isChecked() && a->shortcut() == QKeySequence(Qt::Key_1)) {
        return 1;
      }
      if (a->isCheckable() && a->isChecked() && a->shortcut() == QKeySequence(Qt::Key_2)) {
        return 2;
      }
      if (a->isCheckable() && a->isChecked() && a->shortcut() == QKeySequence(Qt::Key_3)) {
        return 3;
      }
    }
    return 0;
  };
  showBox->setCurrentIndex(static_cast<int>(ScanDisplay::Entropy));
  EXPECT_EQ(window.view()->colorMode(), widgets::ColorMode::Rgb);
  window.view()->setFocus();
  QTest::keyClick(window.view(), Qt::Key_2);
  QTest::qWait(50);
  EXPECT_EQ(window.view()->colorMode(), widgets::ColorMode::Height);
  EXPECT_EQ(window.scan()->panel()->display(), ScanDisplay::Map) << "height colours the map, not the entropy";
  EXPECT_EQ(checkedColour(), 2);
  QTest::keyClick(window.view(), Qt::Key_3);
  QTest::qWait(50);
  EXPECT_EQ(window.view()->colorMode(), widgets::ColorMode::Uniform);
  EXPECT_EQ(window.scan()->panel()->display(), ScanDisplay::Map);
  EXPECT_EQ(checkedColour(), 3);
  // Picking the entropy again shows its own colours, and the menu says RGB.
  showBox->setCurrentIndex(static_cast<int>(ScanDisplay::Entropy));
  EXPECT_EQ(window.view()->colorMode(), widgets::ColorMode::Rgb);
  EXPECT_EQ(checkedColour(), 1);
}

segmentation::AppleEstimate appleWith(int id, double radius, double low, double high, double probability) {
  segmentation::AppleEstimate a;
  a.id = id;
  a.centre = Eigen::Vector3d(0.8, 0.05 * id, 0.9);
  a.radius = radius;
  a.radiusLow = low;
  a.radiusHigh = high;
  a.radiusQ25 = a.radiusQ75 = radius;
  a.probability = probability;
  a.parts = 4 + id;
  a.seenFraction = 0.1 * id;
  a.centreStd = Eigen::Vector3d(0.001, 0.002, 0.0015);
  return a;
}

TEST_F(ScanSupervisorTest, TheApplesDockShowsDiametersWithTheirIntervalsSortsExportsAndFramesTheChosenApple) {
  MainWindow window;
  window.resize(1280, 800);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  widgets::ApplesTable* apples = window.scan()->apples();
  apples->setApples({appleWith(0, 0.0424, 0.04238, 0.04242, 0.9996), appleWith(1, 0.0380, 0.0361, 0.0402, 0.912),
                     appleWith(2, 0.0451, 0.0440, 0.0460, 0.97)});
  QTableWidget* table = apples->table();
  ASSERT_EQ(table->rowCount(), 3);
  EXPECT_EQ(table->item(0, 1)->text(), QStringLiteral("84.8"));
  EXPECT_EQ(table->item(0, 2)->text(), QStringLiteral("84.76–84.84")) << "a narrow interval keeps its width visible";
  EXPECT_EQ(table->item(1, 2)->text(), QStringLiteral("72.2–80.4"));
  EXPECT_EQ(table->item(0, 3)->text(), QStringLiteral("1.000"));
  EXPECT_EQ(table->item(1, 3)->text(), QStringLiteral("0.912"));
  EXPECT_EQ(table->item(2, 5)->text(), QStringLiteral("20 %"));
  // The columns fit a 600 px dock without scrolling sideways.
  auto* dock = window.findChild<QDockWidget*>(QStringLiteral("ApplesDock"));
  ASSERT_NE(dock, nullptr);
  EXPECT_LE(table->horizontalHeader()->length(), 600 - 20) << "the columns need more than a 600 px dock";
  // Sorting by diameter, descending: the largest apple first; choosing a row frames that apple, from afar enough to
  // show its neighbours.
  table->sortByColumn(1, Qt::DescendingOrder);
  EXPECT_EQ(table->item(0, 0)->text(), QStringLiteral("2"));
  table->selectRow(0);
  const widgets::CameraPose pose = window.view()->cameraPose();
  EXPECT_NEAR((pose.focalPoint - Eigen::Vector3d(0.8, 0.1, 0.9)).norm(), 0.0, 1e-6);
  EXPECT_GE((pose.position - pose.focalPoint).norm(), 0.45) << "the apple among its neighbours, not filling the view";
  // CSV: a header and one line per apple at full precision; a path that cannot be written is a message.
  const test::TempDir dir;
  const auto csv = dir / "apples.csv";
  EXPECT_TRUE(apples->writeCsv(QString::fromStdString(csv.string())).isEmpty());
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("id,x_m,y_m,z_m,diameter_mm,diameter_low_mm,diameter_high_mm", 0), 0U) << header;
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first.rfind("0,0.8,0,0.9,84.8,84.76,84.84", 0), 0U) << first;
  int lines = 1;
  for (std::string line; std::getline(in, line);) {
    ++lines;
  }
  EXPECT_EQ(lines, 3);
  EXPECT_FALSE(apples->writeCsv(QStringLiteral("/nonexistent/dir/apples.csv")).isEmpty());
  EXPECT_EQ(table->horizontalHeaderItem(2)->text(), QStringLiteral("90 % ⌀ mm"));
  // Refit shapes: the spread over the assignments is not called a credible interval, in the dock or the CSV.
  auto refit = appleWith(0, 0.0424, 0.0424, 0.0424, 1.0);
  refit.intervals = segmentation::IntervalKind::AssignmentsOnly;
  apples->setApples({refit});
  EXPECT_EQ(table->horizontalHeaderItem(2)->text(), QStringLiteral("⌀ spread mm"));
  EXPECT_NE(table->horizontalHeaderItem(2)->toolTip().indexOf(QStringLiteral("Not a credible interval")), -1);
  EXPECT_TRUE(apples->writeCsv(QString::fromStdString(csv.string())).isEmpty());
  std::ifstream again(csv);
  std::getline(again, header);
  std::getline(again, first);
  EXPECT_NE(header.find(",intervals"), std::string::npos) << header;
  EXPECT_NE(first.find(",assignments"), std::string::npos) << first;
}

TEST_F(ScanSupervisorTest, F5StartsTheScanFromAnywhereInTheWindow) {
  MainWindow window;
  window.show();
  window.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
  ScanSettings settings = window.scan()->panel()->settings();
  settings.views = 1;
  settings.sweeps = 10;
  settings.chains = 1;
  settings.realTimeArm = false;
  window.scan()->panel()->setSettings(settings);
  QSignalSpy finished(window.scan(), &ScanSupervisor::scanFinished);
  QSignalSpy failed(window.scan(), &ScanSupervisor::scanFailed);
  window.view()->setFocus();
  ASSERT_TRUE(window.scan()->panel()->startButton()->isVisible());
  QTest::keyClick(window.view(), Qt::Key_F5);
  QTest::qWait(300);  // a button's shortcut clicks it after its 100 ms press animation
  EXPECT_TRUE(window.scan()->session()->isRunning() || !finished.isEmpty()) << "F5 did not start the scan";
  ASSERT_TRUE(finished.wait(120000) || !failed.isEmpty());
  EXPECT_TRUE(failed.isEmpty());
  // The status bar and the Cloud panel describe the scan's map now shown, not the demo cloud of before.
  (void)window.view()->renderImage();
  const QString shownPoints = QLocale().toString(static_cast<qulonglong>(window.view()->shownPoints()));
  auto* status = window.findChild<QLabel*>(QStringLiteral("StatusPoints"));
  ASSERT_NE(status, nullptr);
  EXPECT_EQ(status->text(), shownPoints + QStringLiteral(" points"));
  auto* info = window.findChild<QTreeWidget*>(QStringLiteral("CloudInfo"));
  ASSERT_NE(info, nullptr);
  QString points;
  for (int i = 0; i < info->topLevelItemCount(); ++i) {
    if (info->topLevelItem(i)->text(0) == QStringLiteral("Points")) {
      points = info->topLevelItem(i)->text(1);
    }
  }
  EXPECT_EQ(points, QLocale().toString(static_cast<qulonglong>(window.view()->cloud()->size())));
}

TEST_F(ScanSupervisorTest, TheCameraDockHasADepthScaleInMetresAndOpensAnImageLargeOnAClick) {
  widgets::CameraPanel panel;
  panel.resize(440, 210);
  QImage color(64, 48, QImage::Format_RGB888);
  color.fill(QColor(200, 30, 30));
  QImage depth(64, 48, QImage::Format_RGB888);
  depth.fill(QColor(40, 40, 40));
  panel.setImages(color, depth, 2.5);
  EXPECT_DOUBLE_EQ(panel.depthFar(), 2.5);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  const QImage shot = panel.grab().toImage();
  ASSERT_FALSE(panel.depthRect().isEmpty());
  EXPECT_GT(panel.colorRect().width(), 150) << "the images fill their half of the dock";
  // Under the depth image: the scale from yellow (0 m, left) to purple (far, right).
  const QRect d = panel.depthRect();
  const int y = d.bottom() + 8;
  const core::Rgb8 near = core::viridis(1.0);
  const core::Rgb8 far = core::viridis(0.0);
  EXPECT_TRUE(colorNear(shot.pixelColor(d.left() + 2, y), QColor(near.r, near.g, near.b), 30))
      << saveForInspection(shot, "camera_panel");
  EXPECT_TRUE(colorNear(shot.pixelColor(d.right() - 2, y), QColor(far.r, far.g, far.b), 30))
      << saveForInspection(shot, "camera_panel");
  // A click on the colour image opens it large.
  QTest::mouseClick(&panel, Qt::LeftButton, Qt::NoModifier, panel.colorRect().center());
  QWidget* large = nullptr;
  for (QWidget* w : QApplication::topLevelWidgets()) {
    if (w->objectName() == QStringLiteral("CameraImageDialog") && w->isVisible()) {
      large = w;
    }
  }
  ASSERT_NE(large, nullptr);
  EXPECT_NE(large->windowTitle().indexOf(QStringLiteral("64 × 48")), -1) << large->windowTitle().toStdString();
  auto* label = large->findChild<QLabel*>();
  ASSERT_NE(label, nullptr);
  EXPECT_EQ(label->pixmap().size(), QSize(128, 96)) << "twice its size (the screen has room)";
  large->close();
  // A click beside the images opens nothing; no frame: nothing to click.
  panel.setImages({}, {}, 1.5);
  QTest::mouseClick(&panel, Qt::LeftButton, Qt::NoModifier, QPoint(5, 5));
  QApplication::processEvents();
  for (QWidget* w : QApplication::topLevelWidgets()) {
    EXPECT_FALSE(w->objectName() == QStringLiteral("CameraImageDialog") && w->isVisible());
  }
}

TEST_F(ScanSupervisorTest, TheSamplerDockHasALegendASweepAxisAndThePosteriorsFruitCount) {
  widgets::ChainPlot plot;
  plot.resize(360, 260);
  EXPECT_TRUE(plot.summary().isEmpty());
  for (int chain = 0; chain < 2; ++chain) {
    for (int sweep = 0; sweep < 10; ++sweep) {
      plot.addSweep({chain, sweep, -100.0 - sweep, chain == 0 && sweep < 5 ? 10 : 20, nullptr});
    }
  }
  // Sweeps 5–10 of both chains: eleven at 20 fruit and one at 10.
  EXPECT_EQ(plot.summary(), QStringLiteral("fruit 19.2 ± 2.8, 2 chain(s), sweeps 5–10"))
      << plot.summary().toStdString();
  // The legend's line of each chain's colour is drawn inside the top plot.
  const QImage image = plot.grab().toImage();
  for (int chain = 0; chain < 2; ++chain) {
    const core::Rgb8 c = core::categoricalColor(chain);
    int found = 0;
    for (int y = 16; y < 40; ++y) {
      for (int x = 40; x < 200; ++x) {
        found += colorNear(image.pixelColor(x, y), QColor(c.r, c.g, c.b), 30) ? 1 : 0;
      }
    }
    EXPECT_GT(found, 20) << "no legend for chain " << chain + 1 << saveForInspection(image, "chain_plot");
  }
}

TEST_F(ScanSupervisorTest, TheSamplerDockShadesTheBurnInAndSummarisesTheSweepsAfterIt) {
  widgets::ChainPlot plot;
  plot.resize(360, 260);
  for (int chain = 0; chain < 2; ++chain) {
    for (int sweep = 0; sweep < 10; ++sweep) {
      plot.addSweep({chain, sweep, -100.0 - sweep, chain == 0 && sweep < 5 ? 10 : 20, nullptr});
    }
  }
  plot.setBurnIn(3);
  // Sweeps 4–10: chain 1 has two at 10 fruit and five at 20, chain 2 seven at 20.
  EXPECT_EQ(plot.summary(), QStringLiteral("fruit 18.6 ± 3.5, 2 chain(s), sweeps 4–10"))
      << plot.summary().toStdString();
  plot.setBurnIn(50);  // not over yet: the second half
  EXPECT_EQ(plot.summary(), QStringLiteral("fruit 19.2 ± 2.8, 2 chain(s), sweeps 5–10"));
  plot.setBurnIn(3);
  // The burn-in's shade fills the lower plot left of the burn-in's end (sweep 3 of 9: a third) and not right of it.
  const QImage image = plot.grab().toImage();
  const int y = plot.height() - 22;  // just above the lower plot's bottom edge, below every trace
  const auto shaded = [&](int from, int to) {
    int n = 0;
    for (int x = from; x < to; ++x) {
      n += colorNear(image.pixelColor(x, y), QColor(235, 235, 235), 6) ? 1 : 0;
    }
    return n;
  };
  const int left = 40;
  const int width = plot.width() - 50;
  EXPECT_GT(shaded(left + 3, left + width / 3 - 3), width / 3 - 20) << saveForInspection(image, "chain_plot_burn_in");
  EXPECT_LT(shaded(left + width / 3 + 3, left + width - 3), 5) << saveForInspection(image, "chain_plot_burn_in");
  plot.clear();
  EXPECT_EQ(plot.burnIn(), 3) << "clearing the sweeps keeps the run's burn-in";
  plot.addSweep({0, 0, -1.0, 3, nullptr, 7});
  EXPECT_EQ(plot.burnIn(), 7) << "a live sweep brings its run's burn-in";
  plot.addSweep({0, 1, -1.0, 3, nullptr, 0});
  EXPECT_EQ(plot.burnIn(), 7) << "a sweep that does not know it leaves it";
}

TEST(PipelineSettings, TheDefaultsParseAndBadDocumentsNameTheirFault) {
  EXPECT_TRUE(widgets::pipelineSettingsProblem(widgets::defaultPipelineSettingsJson()).isEmpty());
  const scan::RunConfig defaults =
      scan::runConfigFromText(widgets::defaultPipelineSettingsJson().toStdString(), "pipeline settings");
  EXPECT_EQ(defaults.segmentation.method, "dp-gpis");
  QString error = widgets::pipelineSettingsProblem(QStringLiteral("{"));
  EXPECT_NE(error.indexOf(QStringLiteral("not valid JSON")), -1) << error.toStdString();
  EXPECT_FALSE(widgets::pipelineSettingsProblem(QStringLiteral("[1]")).isEmpty());
  error = widgets::pipelineSettingsProblem(QStringLiteral(R"({"segmentation": {"no_such_key": 1}})"));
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

TEST_F(ScanSupervisorTest, TheScanDockTakesAMountFileAndABadOneFailsTheScanWithItsReason) {
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  auto* field = window.findChild<QLineEdit*>(QStringLiteral("MountFile"));
  ASSERT_NE(field, nullptr) << "the Scan dock has a camera mount row";
  ASSERT_NE(window.findChild<QPushButton*>(QStringLiteral("ChooseMount")), nullptr);
  const TempDir dir;
  writeFile(dir / "mount.json", R"({"format": "pomeseg-mount", "version": 1, "translation_m": [0, 0, 0]})");
  field->setText(QString::fromStdString((dir / "mount.json").string()));
  ScanSettings settings = window.scan()->panel()->settings();
  EXPECT_EQ(settings.mountFile.toStdString(), (dir / "mount.json").string());
  settings.views = 2;
  QSignalSpy failed(window.scan(), &ScanSupervisor::scanFailed);
  ASSERT_TRUE(window.scan()->start(settings));
  ASSERT_TRUE(failed.wait(10000));
  const std::string reason = failed.first().first().toString().toStdString();
  EXPECT_NE(reason.find("mount.json"), std::string::npos) << reason;
  EXPECT_NE(reason.find("rotation_xyzw"), std::string::npos) << reason;
}

}  // namespace
}  // namespace pomeseg::test
