// The main window: loading files in the background, errors as dialogs, settings, screenshots.
#include "widgets/window/main_window.h"

#include "tests/support/gui_test_main.h"
#include "tests/support/image_compare.h"
#include "tests/support/run_process.h"
#include "tests/support/test_paths.h"
#include "widgets/annotation/annotation_session.h"
#include "widgets/annotation/annotation_supervisor.h"
#include "widgets/annotation/view_review_panel.h"
#include "widgets/scan/scan_panels.h"
#include "widgets/scan/scan_supervisor.h"
#include "widgets/view/point_cloud_view.h"
#include "widgets/window/batch_panel.h"
#include "widgets/window/key_bindings.h"

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QRegularExpression>
#include <QSettings>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTest>
#include <QTimer>
#include <QTreeWidget>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>

namespace pomeseg::test {
namespace {

using widgets::ColorMode;
using widgets::MainWindow;

class MainWindowTest : public WindowTest {
 protected:
  static bool openAndWait(MainWindow& window, const QString& path) {
    QSignalSpy finished(&window, &MainWindow::loadFinished);
    QSignalSpy failed(&window, &MainWindow::loadFailed);
    window.openFile(path);
    return finished.wait(30000) || !failed.isEmpty() || failed.wait(100) ? !finished.isEmpty() : false;
  }
};

QString infoValue(MainWindow& window, const QString& key) {
  auto* tree = window.findChild<QTreeWidget*>(QStringLiteral("CloudInfo"));
  if (tree == nullptr) {
    return {};
  }
  for (int i = 0; i < tree->topLevelItemCount(); ++i) {
    if (tree->topLevelItem(i)->text(0) == key) {
      return tree->topLevelItem(i)->text(1);
    }
  }
  return {};
}

TEST_F(MainWindowTest, OpensARealFileInTheBackground) {
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  const QString file = QString::fromStdString(testData("pcl-data/mOSD/test55.pcd").string());
  QSignalSpy finished(&window, &MainWindow::loadFinished);
  window.openFile(file);
  EXPECT_TRUE(window.isLoading() || !finished.isEmpty());
  ASSERT_TRUE(finished.wait(30000) || !finished.isEmpty());
  EXPECT_EQ(window.currentFile(), file);
  EXPECT_EQ(window.view()->shownPoints(), 175178U);
  EXPECT_TRUE(window.windowTitle().contains(QStringLiteral("test55.pcd")));
  const QString points = infoValue(window, QStringLiteral("Points"));
  EXPECT_TRUE(
      QString(points).remove(QRegularExpression(QStringLiteral("[^0-9 ×]"))).startsWith(QStringLiteral("307200 ")))
      << points.toStdString();
  EXPECT_TRUE(points.contains(QStringLiteral("640 × 480"))) << points.toStdString();
  EXPECT_TRUE(infoValue(window, QStringLiteral("Fields")).contains(QStringLiteral("label")));
  EXPECT_EQ(window.view()->upAxis(), widgets::UpAxis::MinusY);  // organised sensor cloud
  const QStringList recent = QSettings().value(QStringLiteral("files/recent")).toStringList();
  ASSERT_FALSE(recent.isEmpty());
  EXPECT_TRUE(recent.first().endsWith(QStringLiteral("test55.pcd")));
}

TEST_F(MainWindowTest, ABrokenFileShowsADialogAndKeepsTheCurrentCloud) {
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(openAndWait(window, QString::fromStdString(testData("uw-apple/apple.pcd").string())));
  const std::size_t shown = window.view()->shownPoints();

  TempDir dir;
  copyTruncated(testData("pcl-data/mOSD/test55.pcd"), dir / "cut.pcd", 100000);
  QString dialogText;
  QTimer closer;
  QObject::connect(&closer, &QTimer::timeout, [&] {
    if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
      dialogText = box->text();
      box->accept();
    }
  });
  closer.start(20);
  QSignalSpy failed(&window, &MainWindow::loadFailed);
  window.openFile(QString::fromStdString((dir / "cut.pcd").string()));
  ASSERT_TRUE(failed.wait(30000) || !failed.isEmpty());
  ASSERT_TRUE(QTest::qWaitFor([&] { return !dialogText.isEmpty(); }, 5000));
  EXPECT_TRUE(dialogText.contains(QStringLiteral("cut.pcd"))) << dialogText.toStdString();
  EXPECT_TRUE(dialogText.contains(QStringLiteral("truncated"))) << dialogText.toStdString();
  EXPECT_EQ(window.view()->shownPoints(), shown);
  EXPECT_TRUE(window.currentFile().endsWith(QStringLiteral("apple.pcd")));
}

TEST_F(MainWindowTest, BatchModeReportsErrorsWithoutADialog) {
  MainWindow window;
  window.setBatchMode(true);
  QSignalSpy failed(&window, &MainWindow::loadFailed);
  window.openFile(QStringLiteral("/nonexistent/x.pcd"));
  ASSERT_TRUE(failed.wait(10000) || !failed.isEmpty());
  EXPECT_EQ(QApplication::activeModalWidget(), nullptr);
  EXPECT_TRUE(failed.at(0).at(1).toString().contains(QStringLiteral("no such file")));
}

TEST_F(MainWindowTest, TheKeyboardHelpIsTheProgramsOwnBindingsAndTheDocsMatchIt) {
  MainWindow window;
  const std::vector<widgets::KeyBinding> bindings = widgets::keyBindings(window);
  const auto has = [&](const QString& input, const QString& action) {
    return std::any_of(bindings.begin(), bindings.end(),
                       [&](const widgets::KeyBinding& b) { return b.input == input && b.action.contains(action); });
  };
  // From the menus' actions, the docks' buttons and the view's own table.
  EXPECT_TRUE(has(QStringLiteral("Ctrl+O"), QStringLiteral("Open")));
  EXPECT_TRUE(has(QStringLiteral("Shift+Y"), QStringLiteral("Accept All")));
  EXPECT_TRUE(has(QStringLiteral("Ctrl+K"), QStringLiteral("Skip")));
  EXPECT_TRUE(has(QStringLiteral("PgUp"), QStringLiteral("zoom in")));
  EXPECT_TRUE(has(QStringLiteral("Esc"), QStringLiteral("Stop")));
  // An action added to a menu shows up by itself.
  QAction* extra = window.menuBar()->actions().front()->menu()->addAction(QStringLiteral("Probe Action"));
  extra->setShortcut(QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_P));
  EXPECT_EQ(widgets::keyBindings(window).size(), bindings.size() + 1);
  delete extra;
  // Every key appears once.
  std::vector<QString> inputs;
  for (const auto& b : bindings) {
    inputs.push_back(b.input);
  }
  std::sort(inputs.begin(), inputs.end());
  EXPECT_EQ(std::adjacent_find(inputs.begin(), inputs.end()), inputs.end()) << "a key listed twice";
  // docs/keyboard.md is this list (regenerate: xvfb-run -a build/bin/pomeseg --list-bindings > docs/keyboard.md).
  const auto docs = testsSource().parent_path() / "docs" / "keyboard.md";
  EXPECT_EQ(readFile(docs), widgets::keyBindingsMarkdown(bindings).toStdString())
      << docs << " is out of date: xvfb-run -a build/bin/pomeseg --list-bindings > docs/keyboard.md";
  EXPECT_TRUE(widgets::keyBindingsHtml(bindings).contains(QStringLiteral("<b>Label</b>")));
}

TEST_F(MainWindowTest, ColourShortcutsAndPointSizeActions) {
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(openAndWait(window, QString::fromStdString(testData("uw-apple/apple.pcd").string())));
  window.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
  window.view()->setFocus();
  QTest::keyClick(window.view(), Qt::Key_2);
  EXPECT_EQ(window.view()->colorMode(), ColorMode::Height);
  QTest::keyClick(window.view(), Qt::Key_3);
  EXPECT_EQ(window.view()->colorMode(), ColorMode::Uniform);
  QTest::keyClick(window.view(), Qt::Key_1);
  EXPECT_EQ(window.view()->colorMode(), ColorMode::Rgb);
  const double size = window.view()->pointSize();
  QTest::keyClick(window.view(), Qt::Key_Plus);
  EXPECT_DOUBLE_EQ(window.view()->pointSize(), size + 1.0);
}

TEST_F(MainWindowTest, SettingsSurviveARestart) {
  {
    MainWindow window;
    window.show();
    window.setColorMode(ColorMode::Uniform);
    window.setPointSize(5.0);
    window.resize(900, 650);
    window.close();  // closing saves
  }
  MainWindow again;
  EXPECT_EQ(again.view()->colorMode(), ColorMode::Uniform);
  EXPECT_DOUBLE_EQ(again.view()->pointSize(), 5.0);
  EXPECT_EQ(again.size(), QSize(900, 650));
}

TEST_F(MainWindowTest, HasTheCloudAndLogDocksAndTheMenus) {
  MainWindow window;
  EXPECT_NE(window.findChild<QDockWidget*>(QStringLiteral("CloudDock")), nullptr);
  EXPECT_NE(window.findChild<QDockWidget*>(QStringLiteral("LogDock")), nullptr);
  QStringList menus;
  for (QAction* a : window.menuBar()->actions()) {
    menus << a->text().remove(QLatin1Char('&'));
  }
  EXPECT_EQ(menus, (QStringList{QStringLiteral("File"), QStringLiteral("Edit"), QStringLiteral("View"),
                                QStringLiteral("Label"), QStringLiteral("Help")}));
}

TEST_F(MainWindowTest, TaskLayoutsArrangeTheDocksForScanningReviewingAndLabellingAndResetRestoresThem) {
  MainWindow window;
  window.resize(1280, 800);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  const auto dock = [&](const char* name) { return window.findChild<QDockWidget*>(QString::fromLatin1(name)); };
  const auto shown = [&](const char* name) {
    QDockWidget* d = dock(name);
    return d != nullptr && d->isVisible() && !d->visibleRegion().isEmpty();
  };
  const auto saveLayoutImage = [&](const char* name) {
    QTest::qWait(100);
    const QString path =
        QString::fromStdString((failureArtifacts() / (std::string("layout_") + name + ".png")).string());
    window.grab().save(path);
  };

  window.applyLayout(widgets::TaskLayout::Scan);
  QTest::qWait(100);
  for (const char* name : {"ScanDock", "SamplerDock", "CameraDock"}) {
    EXPECT_TRUE(shown(name)) << name;
  }
  for (const char* name : {"AnnotateDock", "ViewReviewDock", "ApplesDock", "BatchDock"}) {
    EXPECT_FALSE(dock(name)->isVisible()) << name;
  }
  // Start is above the fold of the Scan dock at 1280 × 800.
  QPushButton* start = window.scan()->panel()->startButton();
  EXPECT_FALSE(start->visibleRegion().isEmpty()) << "Start scan is scrolled out of sight";
  saveLayoutImage("scan");

  window.applyLayout(widgets::TaskLayout::Review);
  QTest::qWait(100);
  EXPECT_TRUE(shown("ApplesDock"));
  EXPECT_FALSE(dock("ScanDock")->isVisible());
  EXPECT_GE(dock("ApplesDock")->width(), 420) << "the apples' columns need the room";
  saveLayoutImage("review");

  window.applyLayout(widgets::TaskLayout::Label);
  QTest::qWait(100);
  EXPECT_TRUE(shown("AnnotateDock"));
  for (const char* name : {"ScanDock", "SamplerDock", "ApplesDock", "CameraDock", "PlannersDock"}) {
    EXPECT_FALSE(dock(name)->isVisible()) << name;
  }
  EXPECT_GE(dock("AnnotateDock")->height(), 500) << "the Annotate dock gets the column's height";
  EXPECT_GE(dock("AnnotateDock")->width(), 300);
  EXPECT_EQ(window.currentLayout(), widgets::TaskLayout::Label);
  saveLayoutImage("label");

  // The shortcuts are in the View menu, and Reset brings back the first start's docks.
  QAction* reset = nullptr;
  for (QAction* a : window.findChildren<QAction*>()) {
    if (a->shortcut() == QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_0)) {
      reset = a;
    }
  }
  ASSERT_NE(reset, nullptr);
  reset->trigger();
  QTest::qWait(100);
  EXPECT_FALSE(window.currentLayout().has_value());
  EXPECT_TRUE(shown("ScanDock"));
  EXPECT_TRUE(shown("CloudDock") || dock("CloudDock")->isVisible());
}

TEST_F(MainWindowTest, SavesScreenshots) {
  MainWindow window;
  window.view()->setFixedSize(320, 240);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(openAndWait(window, QString::fromStdString(testData("uw-apple/apple.pcd").string())));
  TempDir dir;
  const QString out = QString::fromStdString((dir / "shot.png").string());
  EXPECT_TRUE(window.saveScreenshot(out).isEmpty());
  const QImage image(out);
  ASSERT_FALSE(image.isNull());
  EXPECT_EQ(image.size(), window.view()->renderPixelSize());
  const QString error = window.saveScreenshot(QStringLiteral("/nonexistent/dir/shot.png"));
  EXPECT_TRUE(error.contains(QStringLiteral("cannot write screenshot"))) << error.toStdString();
}

/// A 2-view simulated session (dir/s) of trellis-demo and its scan (dir/r), by pomeseg-cli.
bool simulatedRun(const TempDir& dir, const std::string& seed) {
  const auto cli = program("pomeseg-cli");
  return runProcess(cli, {"simulate", "--preset", "trellis-demo", "--views", "2", "--seed", seed, "--out",
                          (dir / "s").string(), "--quiet"})
                 .exitCode == 0 &&
         runProcess(cli, {"scan", "--session", (dir / "s").string(), "--out", (dir / "r").string(), "--quiet"})
                 .exitCode == 0;
}

TEST_F(MainWindowTest, ExportsTrainingDataForTheShownRunAndSaysWhyNotForAnotherCloud) {
  const TempDir dir;
  ASSERT_TRUE(simulatedRun(dir, "1006"));
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  // Not a run's map: nothing starts, and the window says what to open.
  ASSERT_TRUE(openAndWait(window, QString::fromStdString(testData("uw-apple/apple.pcd").string())));
  QSignalSpy failed(&window, &MainWindow::trainingDataFailed);
  EXPECT_FALSE(window.exportTrainingData(QStringLiteral("coco"), QString::fromStdString((dir / "x").string())));
  ASSERT_EQ(failed.size(), 1);
  EXPECT_NE(failed.first().first().toString().indexOf(QStringLiteral("map.pcd")), -1);
  // The run's map: COCO for both views, from the point estimate (nothing labelled yet).
  ASSERT_TRUE(openAndWait(window, QString::fromStdString((dir / "r" / "map.pcd").string())));
  QSignalSpy exported(&window, &MainWindow::trainingDataExported);
  ASSERT_TRUE(window.exportTrainingData(QStringLiteral("coco"), QString::fromStdString((dir / "coco").string())));
  ASSERT_TRUE(exported.wait(60000)) << (failed.size() > 1 ? failed.last().first().toString().toStdString() : "");
  EXPECT_NE(exported.first().first().toString().indexOf(QStringLiteral("2 views")), -1)
      << exported.first().first().toString().toStdString();
  EXPECT_TRUE(std::filesystem::exists(dir / "coco" / "annotations.json"));
  // The map before the colour filter, labelled in the annotation: its labels are the ones exported.
  ASSERT_TRUE(openAndWait(window, QString::fromStdString((dir / "r" / "map_full.pcd").string())));
  ASSERT_TRUE(window.annotation()->begin().isEmpty());
  widgets::AnnotationSession* session = window.annotation()->session();
  session->setCurrentClass(1);
  session->newInstance();
  std::vector<std::uint32_t> some(200);
  std::iota(some.begin(), some.end(), 0U);
  ASSERT_GT(session->label(some, false, QStringLiteral("test")), 0U);
  ASSERT_TRUE(window.exportTrainingData(QStringLiteral("yolo"), QString::fromStdString((dir / "yolo").string())));
  ASSERT_TRUE(exported.wait(60000)) << (failed.size() > 1 ? failed.last().first().toString().toStdString() : "");
  EXPECT_NE(exported.last().first().toString().indexOf(QStringLiteral("the annotation's")), -1)
      << exported.last().first().toString().toStdString();
  // The menu offers it.
  bool inMenu = false;
  for (QAction* a : window.menuBar()->actions().first()->menu()->actions()) {
    inMenu = inMenu || a->text().contains(QStringLiteral("Training Data"));
  }
  EXPECT_TRUE(inMenu);
}

TEST_F(MainWindowTest, OpensABatchFolderAndShowsAnItemsRunWithItsEntropyAndApples) {
  const TempDir dir;
  ASSERT_TRUE(simulatedRun(dir, "1007"));
  const auto cli = program("pomeseg-cli");
  // One item done, one that fails (the pipeline refuses its configuration), one invalid row.
  std::ofstream(dir / "manifest.json") << R"([{"id": "good", "input": "s", "steps": "scan;evaluate", "seed": 1},
      {"id": "broken", "input": "s", "config": {"segmentation": {"chains": 0}}},
      {"id": "typo", "input": "s", "steps": "scan;segmnt"}])";
  const ProcessResult batch =
      runProcess(cli, {"batch", "run", (dir / "manifest.json").string(), "--out", (dir / "b").string(), "--quiet"});
  ASSERT_EQ(batch.exitCode, 2) << batch.err;

  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  widgets::BatchPanel* panel = window.batchPanel();
  ASSERT_NE(panel, nullptr);
  QSignalSpy loaded(panel, &widgets::BatchPanel::loaded);
  window.openBatch(QString::fromStdString((dir / "b").string()));
  ASSERT_TRUE(loaded.wait(30000));
  ASSERT_EQ(panel->rows().size(), 3U);
  EXPECT_EQ(panel->rows()[0].status, "done");
  EXPECT_EQ(panel->rows()[1].status, "failed");
  EXPECT_NE(panel->rows()[1].error.find("chains"), std::string::npos) << panel->rows()[1].error;
  EXPECT_EQ(panel->rows()[2].status, "invalid");
  EXPECT_TRUE(std::isfinite(panel->rows()[0].f1));  // its evaluation's figures are in the table
  EXPECT_EQ(panel->table()->rowCount(), 3);
  EXPECT_FALSE(panel->openRow(1));  // a failed item has no run

  QSignalSpy shown(&window, &MainWindow::runShown);
  QSignalSpy failedRun(&window, &MainWindow::runFailed);
  ASSERT_TRUE(panel->openRow(0));
  ASSERT_TRUE(shown.wait(30000)) << (failedRun.isEmpty() ? "" : failedRun.first().first().toString().toStdString());
  const auto apples = nlohmann::json::parse(std::ifstream(dir / "b" / "items" / "good" / "run" / "apples.json"));
  EXPECT_EQ(window.scan()->outcome().apples.size(), apples["apples"].size());
  ASSERT_TRUE(window.scan()->outcome().entropy != nullptr);
  EXPECT_EQ(window.scan()->outcome().entropy->size(), window.scan()->outcome().map->size());
  EXPECT_GT(window.scan()->chainPlot()->samples(), 0U);  // the chains' traces
  window.scan()->show(widgets::ScanDisplay::Entropy);
  const QImage image = window.view()->renderImage();
  EXPECT_GT(foregroundFraction(image, image.pixelColor(1, 1)), 0.01) << saveForInspection(image, "batch_run_entropy");
  EXPECT_TRUE(window.currentFile().endsWith(QStringLiteral("good/run/map.pcd")));

  // A folder that is not a batch: a dialog-free failure in batch mode.
  window.setBatchMode(true);
  QSignalSpy failed(panel, &widgets::BatchPanel::failed);
  window.openBatch(QString::fromStdString(dir.path().string()));
  ASSERT_TRUE(failed.wait(30000));
  EXPECT_NE(failed.first().last().toString().indexOf(QStringLiteral("not a batch folder")), -1);
  bool inMenu = false;
  for (QAction* a : window.menuBar()->actions().first()->menu()->actions()) {
    inMenu = inMenu || a->text().contains(QStringLiteral("Batch"));
  }
  EXPECT_TRUE(inMenu);
}

TEST_F(MainWindowTest, ARunsViewsAreReviewedIn2DAndAFixGoesBackToThe3DLabelsAsOneUndoStep) {
  const TempDir dir;
  ASSERT_TRUE(simulatedRun(dir, "1007"));
  MainWindow window;
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(openAndWait(window, QString::fromStdString((dir / "r" / "map.pcd").string())));
  widgets::ViewReviewPanel* review = window.review();
  ASSERT_EQ(review->viewCount(), 2);
  ASSERT_NE(review->masks(), nullptr);
  const QPixmap shown = review->image()->pixmap();
  ASSERT_FALSE(shown.isNull());
  EXPECT_EQ(shown.size(), QSize(640, 480));
  review->showView(1);
  EXPECT_EQ(review->currentView(), 1);
  review->showView(5);
  EXPECT_EQ(review->currentView(), 1) << "clamped to the last view";
  // A fix: the middle of the view becomes a new apple; the 3D labels change and one undo takes it back.
  ASSERT_TRUE(window.annotation()->begin().isEmpty());
  widgets::AnnotationSession* session = window.annotation()->session();
  const core::PointLabels before = session->document().labels();
  session->setCurrentClass(1);
  session->newInstance();
  const std::uint16_t instance = session->currentInstance();
  // Drag over an apple the view shows (its visible box): the map's points there are the filtered map's.
  const auto seen = std::find_if(review->masks()->objects.begin(), review->masks()->objects.end(),
                                 [](const auto& o) { return o.visiblePixels > 200; });
  ASSERT_NE(seen, review->masks()->objects.end()) << "the view shows an apple";
  const auto box = seen->visible.box();
  const QPoint from(box[0], box[1]);
  const QPoint to(box[0] + box[2] - 1, box[1] + box[3] - 1);
  QTest::mousePress(review->image(), Qt::LeftButton, {}, from);
  QTest::mouseMove(review->image(), to);
  QTest::mouseRelease(review->image(), Qt::LeftButton, {}, to);
  const core::PointLabels& after = session->document().labels();
  const auto fixed = static_cast<std::size_t>(std::count(after.instances.begin(), after.instances.end(), instance));
  EXPECT_GT(fixed, 0U) << "the points behind the dragged rectangle took the new instance";
  EXPECT_TRUE(std::any_of(review->masks()->objects.begin(), review->masks()->objects.end(), [&](const auto& o) {
    return o.instance == instance && o.visiblePixels > 0;
  })) << "the view shows the fix";
  ASSERT_TRUE(session->undo());
  EXPECT_EQ(session->document().labels(), before) << "one undo step takes the whole fix back";
}

}  // namespace
}  // namespace pomeseg::test
