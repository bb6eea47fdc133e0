// Annotation beyond strokes, in a shown main window: the review's keys, highlight and framing; supervoxel and
// region fills and the eyedropper by mouse clicks; hiding labelled points and showing one class in the view;
// projects reopen into the view; the class list editor. The session's logic without a window is in
// annotation_session_test.cpp.
#include "tests/support/image_compare.h"
#include "tests/support/test_paths.h"
#include "tests/widgets/annotation/annotation_fixture.h"
#include "tests/widgets/annotation/annotation_scenes.h"
#include "widgets/annotation/class_table_dialog.h"

#include <QComboBox>
#include <QLabel>
#include <QSignalSpy>
#include <QTableWidget>

#include <cmath>
#include <numbers>

namespace pomeseg::test {
namespace {

class AnnotationReviewTest : public AnnotationTest {
 protected:
  void show(const TwoAppleScene& s) {
    // Window shortcuts need the active window; under a loaded Xvfb without a window manager the
    // activation can lag, so it is also set directly.
    window->activateWindow();
    if (!QTest::qWaitForWindowActive(window.get(), 15000)) {
      QApplication::setActiveWindow(window.get());
    }
    ASSERT_TRUE(QTest::qWaitFor([&] { return window->isActiveWindow(); }, 5000)) << "the window did not become active";
    annotation->end();
    window->view()->setCloud(s.cloud);
    (void)window->view()->renderImage();
    ASSERT_TRUE(annotation->begin().isEmpty());
  }
  /// Where `p` is drawn, in the view's logical pixels.
  [[nodiscard]] QPoint screenOf(const Eigen::Vector3f& p) const {
    const auto at = window->view()->screenProjection().pixel(p.cast<double>());
    const double ratio = window->view()->devicePixelRatioF();
    return at ? QPoint(static_cast<int>(std::lround(at->x() / ratio)), static_cast<int>(std::lround(at->y() / ratio)))
              : QPoint(-1, -1);
  }
  void key(Qt::Key k, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QTest::keyClick(window->view(), k, modifiers);
  }
  void click(const QPoint& at, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QTest::mousePress(window->view(), Qt::LeftButton, modifiers, at);
    QTest::mouseRelease(window->view(), Qt::LeftButton, modifiers, at);
  }
  [[nodiscard]] std::size_t count(const std::vector<std::uint32_t>& points, std::uint16_t cls) const {
    const auto& labels = annotation->session()->document().labels();
    return static_cast<std::size_t>(
        std::count_if(points.begin(), points.end(), [&](std::uint32_t i) { return labels.classes[i] == cls; }));
  }
  [[nodiscard]] QColor pixelAt(const QImage& frame, const QPoint& logical) const {
    const double ratio = window->view()->devicePixelRatioF();
    return frame.pixelColor(static_cast<int>(logical.x() * ratio), static_cast<int>(logical.y() * ratio));
  }
};

TEST_F(AnnotationReviewTest, TheReviewWalksObjectsMostUncertainFirstAndAcceptingLabelsThem) {
  const TwoAppleScene s = twoApples();
  show(s);
  ASSERT_TRUE(annotation->session()->setSuggestions(s.suggestions, s.parts, QStringLiteral("test")).isEmpty());
  ASSERT_EQ(annotation->session()->reviewItems().size(), 2U);
  EXPECT_EQ(annotation->session()->reviewIndex(), -1);
  EXPECT_EQ(labelled(1), 0U) << "suggestions are not labels until accepted";
  // ] goes to the most uncertain object (b, 0.8 bits), highlighted and framed in the view.
  key(Qt::Key_BracketRight);
  ASSERT_EQ(annotation->session()->reviewIndex(), 0);
  EXPECT_EQ(annotation->session()->reviewItems()[0].id, 2);
  const QImage framed = window->view()->renderImage();
  // Highlighted (yellow) and framed: the highlight's centre is the view's.
  double sx = 0.0;
  double sy = 0.0;
  int highlighted = 0;
  for (int y = 0; y < framed.height(); ++y) {
    for (int x = 0; x < framed.width(); ++x) {
      if (colorNear(framed.pixelColor(x, y), QColor(255, 0, 255), 60)) {
        sx += x;
        sy += y;
        ++highlighted;
      }
    }
  }
  ASSERT_GT(highlighted, 1000) << saveForInspection(framed, "review_highlight");
  EXPECT_NEAR(sx / highlighted, framed.width() / 2.0, framed.width() * 0.05)
      << saveForInspection(framed, "review_framing");
  EXPECT_NEAR(sy / highlighted, framed.height() / 2.0, framed.height() * 0.05);
  auto* status = window->findChild<QLabel*>(QStringLiteral("ReviewStatus"));
  ASSERT_NE(status, nullptr);
  EXPECT_NE(status->text().indexOf(QStringLiteral("0.80 bits")), -1) << status->text().toStdString();
  // Y accepts: b's points become a new apple instance, the review moves on to a.
  key(Qt::Key_Y);
  EXPECT_EQ(count(s.b, 1), s.b.size());
  const std::uint16_t instanceB = annotation->session()->document().labels().instances[s.b.front()];
  EXPECT_EQ(instanceB, 1);
  EXPECT_EQ(annotation->session()->reviewIndex(), 1);
  EXPECT_EQ(count(s.a, 1), 0U);
  EXPECT_NE(annotation->session()->document().undoText().find("accept object 2"), std::string::npos);
  // Accept all: a (b is labelled already and left alone) in one undoable edit.
  key(Qt::Key_Y, Qt::ShiftModifier);
  EXPECT_EQ(count(s.a, 1), s.a.size());
  const std::uint16_t instanceA = annotation->session()->document().labels().instances[s.a.front()];
  EXPECT_NE(instanceA, instanceB);
  EXPECT_NE(instanceA, 0);
  ASSERT_TRUE(annotation->session()->undo());
  EXPECT_EQ(count(s.a, 1), 0U);
  EXPECT_EQ(count(s.b, 1), s.b.size());
  // Parts: every part above 0.01 bits, highest first; accepting gives it the current class.
  annotation->session()->setReviewKind(AnnotationSupervisor::ReviewKind::Parts);
  ASSERT_EQ(annotation->session()->reviewItems().size(), 7U) << "part 3 (0 bits) is certain";
  EXPECT_EQ(annotation->session()->reviewItems()[0].id, 6);
  EXPECT_NEAR(annotation->session()->reviewItems()[2].entropy, 0.5, 1e-6);
  EXPECT_TRUE(annotation->session()->reviewNext());
  EXPECT_TRUE(annotation->session()->reviewNext());
  EXPECT_TRUE(annotation->session()->reviewPrevious());
  annotation->session()->setCurrentClass(2);
  const std::vector<std::uint32_t> part =
      annotation->session()->reviewItems()[static_cast<std::size_t>(annotation->session()->reviewIndex())].points;
  EXPECT_EQ(annotation->session()->acceptReviewItem(), part.size());
  EXPECT_EQ(count(part, 2), part.size());
}

TEST_F(AnnotationReviewTest, ARegionFillOfABigCloudRunsOnAWorkerAndIsAppliedAsOneEdit) {
  const TwoAppleScene s = twoApples();
  show(s);
  widgets::AnnotationSession* session = annotation->session();
  session->setBackgroundFillAbove(1000);  // the 40k-point wall counts as big
  QSignalSpy finished(session, &widgets::AnnotationSession::fillFinished);
  key(Qt::Key_G);
  session->setCurrentClass(5);
  // fillAt is what a click calls; the worker's result can only arrive through the event loop, which these direct
  // calls do not run, so the fill is still running on the next lines.
  const QPointF wall = QPointF(screenOf({1.0F, 0.0F, 0.35F})) * window->view()->devicePixelRatioF();
  EXPECT_EQ(annotation->fillAt(wall), 0U) << "the click returns before the flood";
  ASSERT_TRUE(session->fillRunning());
  EXPECT_EQ(labelled(5), 0U);
  EXPECT_EQ(QGuiApplication::overrideCursor() != nullptr ? QGuiApplication::overrideCursor()->shape() : Qt::ArrowCursor,
            Qt::BusyCursor);
  EXPECT_EQ(annotation->fillAt(wall), 0U);
  EXPECT_EQ(session->status(), QStringLiteral("A region fill is still running."));
  ASSERT_TRUE(finished.wait(20000)) << "the fill never finished";
  ASSERT_EQ(finished.size(), 1);
  EXPECT_EQ(finished.front().front().value<std::size_t>(), 40000U);
  EXPECT_FALSE(session->fillRunning());
  EXPECT_EQ(labelled(5), 40000U);
  EXPECT_EQ(count(s.a, 5) + count(s.b, 5), 0U) << "the same region as the fill on the GUI thread";
  EXPECT_EQ(QGuiApplication::overrideCursor(), nullptr) << "the busy cursor is gone";
  ASSERT_TRUE(session->undo()) << "one edit";
  EXPECT_EQ(labelled(5), 0U);

  // Labels edited while the flood runs: it was computed over the old labels, so it is dropped with a message.
  EXPECT_EQ(annotation->fillAt(wall), 0U);
  ASSERT_TRUE(session->fillRunning());
  ASSERT_GT(session->label({s.a.front()}, false, QStringLiteral("brush")), 0U);
  ASSERT_TRUE(finished.wait(20000));
  EXPECT_EQ(finished.back().front().value<std::size_t>(), 0U);
  EXPECT_EQ(labelled(5), 1U) << "only the brushed point";
  EXPECT_TRUE(session->status().startsWith(QStringLiteral("Region fill dropped"))) << session->status().toStdString();
}

TEST_F(AnnotationReviewTest, FillsAndTheEyedropperWorkByClicking) {
  const TwoAppleScene s = twoApples();
  show(s);
  // Supervoxel fill (F): a click on a's front labels exactly a's front part (the cloud's "part" field).
  key(Qt::Key_F);
  annotation->session()->setCurrentClass(1);
  annotation->session()->setCurrentInstance(5);
  click(screenOf(kCentreA - Eigen::Vector3f(kRadius, 0, 0)));
  std::vector<std::uint32_t> frontOfA;
  for (const std::uint32_t i : s.a) {
    if (s.parts[i] == 4) {
      frontOfA.push_back(i);
    }
  }
  EXPECT_EQ(labelled(1), frontOfA.size());
  EXPECT_EQ(count(frontOfA, 1), frontOfA.size());
  EXPECT_EQ(annotation->session()->document().labels().instances[frontOfA.front()], 5);
  // Region fill (G): a click on the wall labels the whole wall (connected at 5 mm spacing) and
  // nothing of the apples 6 cm in front of it.
  key(Qt::Key_G);
  annotation->session()->setCurrentClass(5);
  click(screenOf({1.0F, 0.0F, 0.35F}));
  EXPECT_EQ(labelled(5), 40000U);
  EXPECT_EQ(count(s.a, 5) + count(s.b, 5), 0U);
  std::cout << "[ measured ] region fill of 40k points: " << annotation->lastStrokeMs() << " ms\n";
  // Ctrl erases the connected region of the same label.
  click(screenOf({1.0F, 0.3F, -0.3F}), Qt::ControlModifier);
  EXPECT_EQ(labelled(5), 0U);
  EXPECT_EQ(labelled(1), frontOfA.size()) << "the erase stops at the label's boundary";
  // Pick (I): the class and instance of the clicked point become the current ones.
  key(Qt::Key_I);
  annotation->session()->setCurrentClass(3);
  annotation->session()->setCurrentInstance(0);
  click(screenOf(kCentreA - Eigen::Vector3f(kRadius, 0, 0)));
  EXPECT_EQ(annotation->session()->currentClass(), 1);
  EXPECT_EQ(annotation->session()->currentInstance(), 5);
  // A click on empty space changes nothing.
  key(Qt::Key_F);
  const auto before = annotation->session()->document().labels();
  click(QPoint(3, 3));
  EXPECT_EQ(annotation->session()->document().labels(), before);
}

TEST_F(AnnotationReviewTest, HideLabelledAndShowOneClass) {
  const TwoAppleScene s = twoApples();
  show(s);
  ASSERT_TRUE(annotation->session()->setSuggestions(s.suggestions, s.parts, QStringLiteral("test")).isEmpty());
  ASSERT_TRUE(annotation->session()->reviewNext());
  ASSERT_EQ(annotation->session()->acceptReviewItem(), s.b.size());  // b is an apple now
  const std::size_t all = s.cloud->size();
  EXPECT_EQ(window->view()->shownPoints(), all);
  annotation->end();  // the review framed b: look at the whole scene again, then go on annotating
  window->view()->resetCamera();
  ASSERT_TRUE(annotation->begin().isEmpty());
  EXPECT_EQ(count(s.b, 1), s.b.size()) << "annotating again keeps the labels";
  EXPECT_TRUE(annotation->session()->document().canUndo());
  const QPoint atBWide = screenOf(kCentreB - Eigen::Vector3f(kRadius, 0, 0));
  key(Qt::Key_H);
  EXPECT_EQ(annotation->session()->visibility(), AnnotationSupervisor::Visibility::HideLabelled);
  EXPECT_EQ(window->view()->shownPoints(), all - s.b.size());
  const QImage hidden = window->view()->renderImage();
  EXPECT_TRUE(colorNear(pixelAt(hidden, atBWide), QColor(120, 120, 120), 30))
      << "the wall shows where b was; " << saveForInspection(hidden, "hide_labelled");
  // A box through everything labels only what is shown: b keeps its class.
  annotation->session()->setTool(AnnotationSupervisor::Tool::Box);
  annotation->session()->setCurrentClass(2);
  drag({QPoint(1, 1), QPoint(window->view()->width() - 2, window->view()->height() - 2)}, Qt::ShiftModifier);
  EXPECT_EQ(count(s.b, 1), s.b.size());
  EXPECT_GT(labelled(2), all / 2);
  EXPECT_EQ(window->view()->shownPoints(), all - labelled(1) - labelled(2)) << "newly labelled points hide too";
  // Only the current class (Shift+H): apple shows b alone.
  annotation->session()->setCurrentClass(1);
  key(Qt::Key_H, Qt::ShiftModifier);
  EXPECT_EQ(window->view()->shownPoints(), s.b.size());
  annotation->session()->setCurrentClass(2);
  EXPECT_EQ(window->view()->shownPoints(), labelled(2)) << "the filter follows the current class";
  key(Qt::Key_H, Qt::ShiftModifier);
  EXPECT_EQ(window->view()->shownPoints(), all);
  // Undo under a filter brings the points back into view.
  key(Qt::Key_H);
  const std::size_t shownBefore = window->view()->shownPoints();
  ASSERT_TRUE(annotation->session()->undo());
  EXPECT_GT(window->view()->shownPoints(), shownBefore);
}

TEST_F(AnnotationReviewTest, AProjectSavesAndReopensLabelsClassesAndSuggestions) {
  TempDir dir;
  const TwoAppleScene s = twoApples();
  show(s);
  core::ClassTable classes = core::ClassTable::standard();
  classes.entries.push_back({6, "stem", {30, 160, 40}, false});
  ASSERT_TRUE(annotation->session()->setClassTable(classes).isEmpty());
  ASSERT_TRUE(annotation->session()->setSuggestions(s.suggestions, s.parts, QStringLiteral("test run")).isEmpty());
  ASSERT_TRUE(annotation->session()->reviewNext());
  ASSERT_GT(annotation->session()->acceptReviewItem(), 0U);
  annotation->session()->setCurrentClass(6);
  ASSERT_GT(annotation->fillAt(QPointF(screenOf(kCentreA - Eigen::Vector3f(kRadius, 0, 0))) *
                               window->view()->devicePixelRatioF()),
            0U);
  const core::PointLabels labels = annotation->session()->document().labels();
  ASSERT_TRUE(annotation->saveProject(dir / "orchard.pomeseg").isEmpty());
  EXPECT_FALSE(annotation->session()->document().modified());
  // Something else entirely, then the project again.
  annotation->end();
  (void)annotation->session()->setSuggestions({}, {}, {});
  ASSERT_TRUE(annotation->session()->setClassTable(core::ClassTable::standard()).isEmpty());
  window->view()->setCloud(wall(40));
  ASSERT_TRUE(annotation->begin().isEmpty());
  ASSERT_TRUE(annotation->openProject(dir / "orchard.pomeseg").isEmpty());
  EXPECT_TRUE(annotation->active());
  EXPECT_EQ(annotation->session()->document().labels(), labels);
  EXPECT_FALSE(annotation->session()->document().modified());
  ASSERT_NE(annotation->session()->classes().find(std::uint16_t{6}), nullptr);
  EXPECT_EQ(annotation->session()->currentClass(), 6);
  ASSERT_TRUE(annotation->session()->hasSuggestions());
  EXPECT_EQ(annotation->session()->reviewItems().size(), 2U);
  EXPECT_EQ(window->view()->cloud()->size(), s.cloud->size());
  // A damaged project: one clear error, the open work stays.
  writeFile(dir / "bad.pomeseg",
            "{\"format\": \"pomeseg-label-project\", \"version\": 1, \"cloud\": \"missing.pcd\", "
            "\"points\": 3, \"classes\": [{\"id\": 0, \"name\": \"unlabelled\", \"color\": [0,0,0]}]}");
  const QString error = annotation->openProject(dir / "bad.pomeseg");
  EXPECT_NE(error.indexOf(QStringLiteral("missing.pcd")), -1) << error.toStdString();
  EXPECT_EQ(annotation->session()->document().labels(), labels);
  EXPECT_TRUE(annotation->active());
}

TEST_F(AnnotationReviewTest, TheClassListIsEditableAndRefusesToDropClassesInUse) {
  const TwoAppleScene s = twoApples();
  show(s);
  annotation->session()->setCurrentClass(2);
  ASSERT_GT(annotation->fillAt(QPointF(screenOf(kCentreA - Eigen::Vector3f(kRadius, 0, 0))) *
                               window->view()->devicePixelRatioF()),
            0U);
  widgets::ClassTableDialog dialog(annotation->session()->classes(), &annotation->session()->document().labels());
  QTableWidget* rows = dialog.tableWidget();
  ASSERT_EQ(rows->rowCount(), 6);
  dialog.addClass();
  ASSERT_EQ(rows->rowCount(), 7);
  EXPECT_EQ(dialog.table().entries.back().id, 6);
  rows->item(6, 1)->setText(QStringLiteral("stem"));
  rows->item(6, 3)->setCheckState(Qt::Checked);
  EXPECT_TRUE(dialog.problem().isEmpty()) << dialog.problem().toStdString();
  rows->item(6, 1)->setText(QStringLiteral("leaf"));  // a duplicate name
  EXPECT_FALSE(dialog.problem().isEmpty());
  dialog.accept();
  EXPECT_NE(dialog.result(), QDialog::Accepted) << "a bad table keeps the dialog open";
  rows->item(6, 1)->setText(QStringLiteral("stem"));
  EXPECT_FALSE(dialog.removeRow(2)) << "leaf labels points";
  EXPECT_FALSE(dialog.removeRow(0)) << "unlabelled stays";
  EXPECT_TRUE(dialog.removeRow(3));  // branch is unused
  const core::ClassTable edited = dialog.table();
  ASSERT_TRUE(annotation->session()->setClassTable(edited).isEmpty());
  EXPECT_EQ(window->findChild<QComboBox*>(QStringLiteral("AnnotateClass"))->count(), 6);
  ASSERT_NE(annotation->session()->classes().find(std::string("stem")), nullptr);
  EXPECT_TRUE(annotation->session()->classes().find(std::string("stem"))->things);
  EXPECT_EQ(annotation->session()->currentClass(), 2) << "the current class survives the edit";
  // The supervisor refuses a table without a class in use, too.
  core::ClassTable noLeaf = core::ClassTable::standard();
  std::erase_if(noLeaf.entries, [](const auto& e) { return e.id == 2; });
  EXPECT_FALSE(annotation->session()->setClassTable(noLeaf).isEmpty());
  EXPECT_NE(annotation->session()->classes().find(std::string("stem")), nullptr);
}

}  // namespace
}  // namespace pomeseg::test
