// Annotation in the main window: a brush stroke with the mouse labels the points under it (and
// only the visible ones), colours them, is one undoable edit; box and erase; labels save and
// load back; a bad import changes nothing.
#include "engine/core/color_map.h"
#include "engine/io/label_files.h"
#include "tests/support/gui_test_main.h"
#include "tests/support/image_compare.h"
#include "tests/support/test_paths.h"
#include "tests/widgets/annotation/annotation_fixture.h"
#include "widgets/annotation/annotation_supervisor.h"
#include "widgets/scan/scan_session.h"
#include "widgets/scan/scan_supervisor.h"
#include "widgets/view/point_cloud_view.h"
#include "widgets/window/label_file_dialog.h"
#include "widgets/window/main_window.h"

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QFileDialog>
#include <QLineEdit>
#include <QMessageBox>
#include <QSettings>
#include <QSignalSpy>
#include <QTest>
#include <QTimer>

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sys/resource.h>

namespace pomeseg::test {
namespace {

using widgets::AnnotationSupervisor;
using widgets::MainWindow;

TEST_F(AnnotationTest, ABrushStrokeLabelsWhatItCoversAsOneUndoableEdit) {
  const QPoint centre(window->view()->width() / 2, window->view()->height() / 2);
  annotation->session()->setCurrentClass(1);
  annotation->session()->setCurrentInstance(4);
  annotation->session()->setBrushRadius(15);
  drag({centre - QPoint(60, 0), centre - QPoint(20, 0), centre + QPoint(20, 0), centre + QPoint(60, 0)});
  const std::size_t apples = labelled(1);
  EXPECT_GT(apples, 100U) << "the stroke covers a band of the wall";
  EXPECT_LT(apples, cloud->size() / 4) << "and only a band";
  const auto& labels = annotation->session()->document().labels();
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels.classes[i] == 1) {
      ASSERT_EQ(labels.instances[i], 4) << i;
    }
  }
  std::cout << "[ measured ] stroke update " << annotation->lastStrokeMs() << " ms on " << cloud->size() << " points\n";
  // The painted band is drawn in the instance's colour.
  const QImage frame = window->view()->renderImage();
  const core::Rgb8 c = annotation->session()->labelColor(1, 4);
  const double ratio = window->view()->devicePixelRatioF();
  const QPoint at(static_cast<int>(centre.x() * ratio), static_cast<int>(centre.y() * ratio));
  EXPECT_TRUE(colorNear(frame.pixelColor(at), QColor(c.r, c.g, c.b), 40))
      << saveForInspection(frame, "annotation_stroke");
  // One edit: undo restores everything, redo repeats it.
  EXPECT_TRUE(annotation->session()->document().canUndo());
  ASSERT_TRUE(annotation->session()->undo());
  EXPECT_EQ(labelled(1), 0U);
  EXPECT_FALSE(annotation->session()->document().canUndo());
  ASSERT_TRUE(annotation->session()->redo());
  EXPECT_EQ(labelled(1), apples);
  // Ctrl erases under the brush.
  drag({centre - QPoint(10, 0), centre + QPoint(10, 0)}, Qt::ControlModifier);
  EXPECT_LT(labelled(1), apples);
  EXPECT_GT(labelled(1), 0U);
}

TEST_F(AnnotationTest, ABoxLabelsTheVisibleFaceOnlyUnlessThrough) {
  // A second wall right behind the first: a visible-only box labels the front wall alone.
  auto twoWalls = wall(120);
  const auto front = twoWalls->size();
  for (std::size_t i = 0; i < front; ++i) {
    twoWalls->points.push_back(twoWalls->points[i] + Eigen::Vector3f(0.3F, 0.0F, 0.0F));
    twoWalls->colors.push_back({90, 90, 90});
  }
  twoWalls->width = static_cast<std::uint32_t>(twoWalls->size());
  annotation->end();
  window->view()->setCloud(twoWalls);
  (void)window->view()->renderImage();
  ASSERT_TRUE(annotation->begin().isEmpty());
  annotation->session()->setTool(AnnotationSupervisor::Tool::Box);
  annotation->session()->setCurrentClass(2);
  const QPoint c(window->view()->width() / 2, window->view()->height() / 2);
  drag({c - QPoint(40, 40), c + QPoint(40, 40)});
  const auto& labels = annotation->session()->document().labels();
  std::size_t frontLabelled = 0;
  std::size_t backLabelled = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    (i < front ? frontLabelled : backLabelled) += labels.classes[i] == 2 ? 1 : 0;
  }
  EXPECT_GT(frontLabelled, 50U);
  EXPECT_LT(backLabelled, frontLabelled / 10) << "points behind the front wall are hidden";
  annotation->session()->setCurrentClass(3);
  drag({c - QPoint(40, 40), c + QPoint(40, 40)}, Qt::ShiftModifier);  // through
  std::size_t backThrough = 0;
  for (std::size_t i = front; i < labels.size(); ++i) {
    backThrough += annotation->session()->document().labels().classes[i] == 3 ? 1 : 0;
  }
  EXPECT_GT(backThrough, frontLabelled / 2) << "Shift labels the hidden points too";
}

TEST_F(AnnotationTest, LabelsSaveAndLoadBackAndABadImportChangesNothing) {
  TempDir dir;
  const QPoint centre(window->view()->width() / 2, window->view()->height() / 2);
  annotation->session()->setCurrentClass(1);
  annotation->session()->setCurrentInstance(2);
  drag({centre - QPoint(30, 0), centre + QPoint(30, 0)});
  const core::PointLabels labels = annotation->session()->document().labels();
  ASSERT_GT(labelled(1), 0U);
  EXPECT_TRUE(annotation->session()->document().modified());
  for (const char* name : {"labels.pcd", "labels.ply", "labels.label"}) {
    ASSERT_TRUE(annotation->save(dir / name).isEmpty()) << name;
  }
  EXPECT_FALSE(annotation->session()->document().modified());
  EXPECT_EQ(io::readLabelledCloud(dir / "labels.pcd", core::ClassTable::standard()).labels, labels);
  EXPECT_EQ(io::readSemanticKittiLabels(dir / "labels.label", cloud->size(), core::ClassTable::standard()), labels);
  ASSERT_TRUE(annotation->save(dir / "apples.json").isEmpty());
  // Start over, then import what was saved.
  ASSERT_TRUE(annotation->session()->undo());
  EXPECT_EQ(labelled(1), 0U);
  ASSERT_TRUE(annotation->importLabels(dir / "labels.ply").isEmpty());
  EXPECT_EQ(annotation->session()->document().labels().classes, labels.classes);
  EXPECT_EQ(annotation->session()->document().labels().instances, labels.instances);
  // A label file for another cloud: an error naming it, the labels stay.
  io::writeSemanticKittiLabels(dir / "other.label", core::PointLabels::unlabelled(17));
  const QString error = annotation->importLabels(dir / "other.label");
  EXPECT_NE(error.indexOf(QStringLiteral("other.label")), -1) << error.toStdString();
  EXPECT_NE(error.indexOf(QStringLiteral("has 17 labels")), -1) << error.toStdString();
  EXPECT_EQ(annotation->session()->document().labels().classes, labels.classes);
}

/// Writes fail past `bytes` while it lives, as on a full disk (RLIMIT_FSIZE with SIGXFSZ ignored); restored after.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    previousHandler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previousHandler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit saved_{};
  void (*previousHandler_)(int) = SIG_DFL;
};

TEST_F(AnnotationTest, ASaveOnAFullDiskSaysSoAndKeepsTheWorkAndThePreviousFile) {
  TempDir dir;
  const QPoint centre(window->view()->width() / 2, window->view()->height() / 2);
  annotation->session()->setCurrentClass(1);
  drag({centre - QPoint(30, 0), centre + QPoint(30, 0)});
  ASSERT_TRUE(annotation->save(dir / "labels.pcd").isEmpty());
  const core::PointLabels saved = annotation->session()->document().labels();
  annotation->session()->setCurrentClass(2);
  drag({centre - QPoint(0, 40), centre + QPoint(0, 40)});
  const core::PointLabels unsaved = annotation->session()->document().labels();
  ASSERT_NE(unsaved, saved);
  ASSERT_GT(std::filesystem::file_size(dir / "labels.pcd"), 8192U);
  QSettings().setValue(QStringLiteral("files/labelDirectory"), QString::fromStdString(dir.path().string()));
  // File > Save Labels onto the same file, the disk full: the dialog names the problem.
  QString warning;
  QTimer::singleShot(300, [&] {
    auto* dialog = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
    ASSERT_NE(dialog, nullptr) << "no file dialog";
    auto* name = dialog->findChild<QLineEdit*>(QStringLiteral("fileNameEdit"));
    ASSERT_NE(name, nullptr);
    name->setText(QStringLiteral("labels.pcd"));
    QMetaObject::invokeMethod(dialog, "accept", Qt::QueuedConnection);
  });
  // Then: the file dialog's "replace it?" (yes), and the save's own message (recorded, closed).
  QTimer answer;
  answer.setInterval(100);
  QObject::connect(&answer, &QTimer::timeout, [&] {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (box == nullptr) {
      return;
    }
    if (box->text().contains(QStringLiteral("already exists"))) {
      box->button(QMessageBox::Yes)->click();
      return;
    }
    warning = box->windowTitle() + QStringLiteral(": ") + box->text();
    box->accept();
  });
  answer.start();
  QAction* save = nullptr;
  for (QAction* a : window->findChildren<QAction*>()) {
    if (a->shortcut() == QKeySequence(QKeySequence::Save)) {
      save = a;
    }
  }
  ASSERT_NE(save, nullptr);
  {
    const FileSizeLimit full(8192);
    save->trigger();
  }
  EXPECT_NE(warning.indexOf(QStringLiteral("Labels not saved")), -1) << warning.toStdString();
  EXPECT_NE(warning.indexOf(QStringLiteral("labels.pcd")), -1) << warning.toStdString();
  EXPECT_NE(warning.indexOf(QStringLiteral("disk full")), -1) << warning.toStdString();
  // The work is kept and still counts as unsaved (a quit would ask); the file on disk is the previous save, whole.
  EXPECT_TRUE(annotation->session()->document().modified());
  EXPECT_EQ(annotation->session()->document().labels(), unsaved);
  EXPECT_EQ(io::readLabelledCloud(dir / "labels.pcd", core::ClassTable::standard()).labels, saved);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
  // Space again: the same save goes through.
  ASSERT_TRUE(annotation->save(dir / "labels.pcd").isEmpty());
  EXPECT_FALSE(annotation->session()->document().modified());
  EXPECT_EQ(io::readLabelledCloud(dir / "labels.pcd", core::ClassTable::standard()).labels, unsaved);
}

TEST_F(AnnotationTest, SaveLabelsAddsTheChosenTypesExtensionSuggestsANameAndRemembersTheFolder) {
  TempDir dir;
  const QString folder = QString::fromStdString(dir.path().string());
  // The rules.
  EXPECT_EQ(widgets::labelPathForFilter(folder + QStringLiteral("/scan"), QStringLiteral("SemanticKITTI (*.label)")),
            folder + QStringLiteral("/scan.label"));
  EXPECT_EQ(
      widgets::labelPathForFilter(folder + QStringLiteral("/scan.ply"), QStringLiteral("SemanticKITTI (*.label)")),
      folder + QStringLiteral("/scan.ply"))
      << "a name with a label extension is what the user meant";
  EXPECT_EQ(widgets::suggestedLabelPath(QStringLiteral("/data/row3/apple.pcd"), folder),
            QStringLiteral("/data/row3/apple_labels.pcd"))
      << "beside the cloud, never the cloud itself";
  EXPECT_EQ(widgets::suggestedLabelPath(QString(), folder), folder + QStringLiteral("/labels.pcd"));
  EXPECT_TRUE(widgets::labelFileFilter(false).contains(QStringLiteral("SemanticKITTI (*.label)")));
  // The dialog, as a user drives it: Ctrl+S, a name without extension, the SemanticKITTI type.
  QSettings().setValue(QStringLiteral("files/labelDirectory"), folder);
  annotation->session()->setCurrentClass(1);
  const QPoint centre(window->view()->width() / 2, window->view()->height() / 2);
  drag({centre - QPoint(30, 0), centre + QPoint(30, 0)});
  ASSERT_GT(labelled(1), 0U);
  QString offered;
  QTimer::singleShot(300, [&] {
    auto* dialog = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
    ASSERT_NE(dialog, nullptr) << "no file dialog";
    offered = dialog->selectedFiles().value(0);
    dialog->selectNameFilter(QStringLiteral("SemanticKITTI (*.label)"));
    auto* name = dialog->findChild<QLineEdit*>(QStringLiteral("fileNameEdit"));
    ASSERT_NE(name, nullptr);
    name->setText(QStringLiteral("scan"));  // typed, as a user does
    QMetaObject::invokeMethod(dialog, "accept", Qt::QueuedConnection);
  });
  QAction* save = nullptr;
  for (QAction* a : window->findChildren<QAction*>()) {
    if (a->shortcut() == QKeySequence(QKeySequence::Save)) {
      save = a;
    }
  }
  ASSERT_NE(save, nullptr);
  save->trigger();
  EXPECT_EQ(offered, folder + QStringLiteral("/labels.pcd")) << offered.toStdString();
  std::string present;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    present += e.path().filename().string() + " ";
  }
  ASSERT_TRUE(std::filesystem::exists(dir / "scan.label"))
      << "the chosen type's extension was added; present: " << present;
  EXPECT_FALSE(annotation->session()->document().modified());
  EXPECT_EQ(io::readSemanticKittiLabels(dir / "scan.label", cloud->size(), core::ClassTable::standard()),
            annotation->session()->document().labels());
  EXPECT_EQ(QSettings().value(QStringLiteral("files/labelDirectory")).toString(), folder);
}

TEST_F(AnnotationTest, StartingAScanOverUnsavedLabelsAsksFirstAndEndsAnnotatingWhenItGoesOn) {
  annotation->session()->setCurrentClass(1);
  const QPoint centre(window->view()->width() / 2, window->view()->height() / 2);
  drag({centre - QPoint(30, 0), centre + QPoint(30, 0)});
  ASSERT_TRUE(annotation->session()->document().modified());
  widgets::ScanSettings settings;
  settings.views = 1;
  settings.sweeps = 10;
  settings.chains = 1;
  settings.realTimeArm = false;
  const auto answer = [](const QString& buttonText) {
    QTimer::singleShot(300, [buttonText] {
      auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
      ASSERT_NE(box, nullptr) << "no question asked";
      for (QAbstractButton* b : box->buttons()) {
        if (b->text().contains(buttonText)) {
          b->click();
          return;
        }
      }
      FAIL() << "no button " << buttonText.toStdString();
    });
  };
  // Cancel: no scan, the labels and the session as they were.
  answer(QStringLiteral("Cancel"));
  EXPECT_FALSE(window->scan()->start(settings));
  EXPECT_FALSE(window->scan()->session()->isRunning());
  EXPECT_TRUE(annotation->active());
  EXPECT_GT(labelled(1), 0U);
  // Continue: the scan starts, annotating ends (the Annotate dock says so), the work is in the recovery files.
  answer(QStringLiteral("Continue"));
  ASSERT_TRUE(window->scan()->start(settings));
  EXPECT_FALSE(annotation->active());
  EXPECT_FALSE(annotation->session()->status().contains(QStringLiteral("unsaved")))
      << annotation->session()->status().toStdString();
  window->scan()->stop();
  QSignalSpy done(window->scan(), &widgets::ScanSupervisor::scanFailed);
  for (int i = 0; i < 100 && window->scan()->session()->isRunning(); ++i) {
    QTest::qWait(50);
  }
  EXPECT_FALSE(window->scan()->session()->isRunning());
}

TEST_F(AnnotationTest, TheToolIsDrawnWhileDraggingAndGoneOnRelease) {
  QWidget* v = window->view();
  const QPoint from(v->width() / 2 - 60, v->height() / 2 - 40);
  const QPoint to(v->width() / 2 + 60, v->height() / 2 + 40);
  const auto whitePixels = [&] {
    const QImage image = v->grab().toImage();
    int count = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const QColor c = image.pixelColor(x, y);
        count += c.red() > 190 && c.green() > 190 && c.blue() > 190 ? 1 : 0;  // the dashes, antialiased
      }
    }
    return count;
  };
  const int before = whitePixels();
  for (const auto tool : {widgets::AnnotationSession::Tool::Box, widgets::AnnotationSession::Tool::Lasso,
                          widgets::AnnotationSession::Tool::Brush}) {
    annotation->session()->setTool(tool);
    QTest::mousePress(v, Qt::LeftButton, Qt::NoModifier, from);
    for (const QPoint p : {QPoint(to.x(), from.y()), to}) {
      QMouseEvent move(QEvent::MouseMove, QPointF(p), v->mapToGlobal(QPointF(p)), Qt::NoButton, Qt::LeftButton,
                       Qt::NoModifier);
      QApplication::sendEvent(v, &move);
    }
    ASSERT_TRUE(window->view()->strokeOutline().has_value());
    const int during = whitePixels();
    // The box's perimeter is 400 px, dashed: well over a hundred white pixels; the brush's 20 px circle fewer.
    EXPECT_GT(during, before + 40) << saveForInspection(v->grab().toImage(), "stroke_outline");
    QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, to);
    EXPECT_FALSE(window->view()->strokeOutline().has_value()) << "the outline goes with the release";
  }
}

TEST_F(AnnotationTest, UnsavedWorkIsAutosavedAndRecoveredAfterACrash) {
  TempDir dir;
  annotation->setRecoveryDirectory(dir / "recovery");
  annotation->setAutosaveInterval(50);
  EXPECT_TRUE(annotation->recoveryDescription().isEmpty());
  const QPoint centre(window->view()->width() / 2, window->view()->height() / 2);
  annotation->session()->setCurrentClass(1);
  annotation->session()->setCurrentInstance(9);
  drag({centre - QPoint(40, 0), centre + QPoint(40, 0)});
  const core::PointLabels labels = annotation->session()->document().labels();
  ASSERT_GT(labelled(1), 0U);
  // The interval autosave writes the unsaved work without a word from the user.
  ASSERT_TRUE(QTest::qWaitFor([&] { return !annotation->recoveryDescription().isEmpty(); }, 5000));
  EXPECT_NE(annotation->recoveryDescription().indexOf(QString::number(cloud->size())), -1)
      << annotation->recoveryDescription().toStdString();
  // "Crash": the window goes away without saving; the next one recovers the cloud and labels.
  window.reset();
  window = std::make_unique<MainWindow>();
  window->show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(window.get()));
  annotation = window->annotation();
  annotation->setRecoveryDirectory(dir / "recovery");
  ASSERT_FALSE(annotation->recoveryDescription().isEmpty());
  ASSERT_TRUE(annotation->recover().isEmpty());
  EXPECT_TRUE(annotation->active());
  EXPECT_EQ(annotation->session()->document().labels().classes, labels.classes);
  EXPECT_EQ(annotation->session()->document().labels().instances, labels.instances);
  ASSERT_EQ(window->view()->cloud()->size(), cloud->size());
  // Saving for real clears the recovery; quitting with nothing unsaved leaves none.
  ASSERT_TRUE(annotation->save(dir / "kept.pcd").isEmpty());
  EXPECT_TRUE(annotation->recoveryDescription().isEmpty());
  window->close();
  EXPECT_TRUE(annotation->recoveryDescription().isEmpty());
}

TEST_F(AnnotationTest, QuittingWithUnsavedLabelsKeepsThemForTheNextStart) {
  TempDir dir;
  annotation->setRecoveryDirectory(dir / "recovery");
  const QPoint centre(window->view()->width() / 2, window->view()->height() / 2);
  drag({centre - QPoint(20, 0), centre + QPoint(20, 0)});
  ASSERT_TRUE(annotation->session()->document().modified());
  window->close();  // save on quit: the recovery files
  EXPECT_FALSE(annotation->recoveryDescription().isEmpty());
  annotation->discardRecovery();
  EXPECT_TRUE(annotation->recoveryDescription().isEmpty());
}

}  // namespace
}  // namespace pomeseg::test
