// Annotation beyond strokes, in a shown main window: the review walks suggested objects and
// parts from the highest entropy down and accepting labels them; supervoxel and region fills
// and the eyedropper by mouse clicks; instance split and merge; hiding labelled points and
// showing one class; projects save and reopen; the class list editor.
#include "tests/widgets/annotation/annotation_fixture.h"

#include "engine/annotation/run_labels.h"
#include "tests/support/image_compare.h"
#include "tests/support/test_paths.h"
#include "widgets/annotation/class_table_dialog.h"

#include <QComboBox>
#include <QLabel>
#include <QTableWidget>

#include <cmath>
#include <numbers>

namespace pomeseg::test {
namespace {

/// A wall (4 parts) with two spheres in front of it (2 parts each: front and back halves).
struct TwoAppleScene {
  std::shared_ptr<core::PointCloud> cloud;
  std::vector<std::int32_t> parts;
  std::vector<std::uint32_t> a, b;  ///< the spheres' points
  core::PointLabels suggestions;    ///< sphere a = apple instance 1 (0.2 bits), b = instance 2 (0.8 bits)
};

constexpr float kRadius = 0.04F;
const Eigen::Vector3f kCentreA(0.9F, -0.2F, 0.0F);
const Eigen::Vector3f kCentreB(0.9F, 0.2F, 0.0F);

TwoAppleScene twoApples(std::vector<int> partApple = {-1, -1, -1, -1, 0, 0, 1, 1}) {
  TwoAppleScene s;
  s.cloud = wall(200);
  for (const auto& p : s.cloud->points) {
    s.parts.push_back((p.y() < 0.0F ? 0 : 1) + (p.z() < 0.0F ? 0 : 2));
  }
  const int n = 3000;
  for (int sphere = 0; sphere < 2; ++sphere) {
    const Eigen::Vector3f centre = sphere == 0 ? kCentreA : kCentreB;
    for (int i = 0; i < n; ++i) {  // a Fibonacci sphere: even spacing (≈ 2.6 mm)
      const double z = 1.0 - 2.0 * (i + 0.5) / n;
      const double r = std::sqrt(1.0 - z * z);
      const double phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
      const Eigen::Vector3f d(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                              static_cast<float>(z));
      (sphere == 0 ? s.a : s.b).push_back(static_cast<std::uint32_t>(s.cloud->size()));
      s.cloud->points.push_back(centre + kRadius * d);
      s.cloud->colors.push_back({200, 40, 40});
      s.parts.push_back(4 + 2 * sphere + (d.x() < 0.0F ? 0 : 1));
    }
  }
  s.cloud->width = static_cast<std::uint32_t>(s.cloud->size());
  s.cloud->fields.push_back({"part", std::vector<float>(s.parts.begin(), s.parts.end())});
  s.suggestions = annotation::labelsFromParts(s.parts, partApple, {0.05F, 0.5F, 0.02F, 0.0F, 0.2F, 0.2F, 0.8F, 0.8F},
                                              core::ClassTable::standard());
  return s;
}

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
    ASSERT_TRUE(annotation->begin());
  }
  /// Where `p` is drawn, in the view's logical pixels.
  [[nodiscard]] QPoint screenOf(const Eigen::Vector3f& p) const {
    const auto projection = window->view()->screenProjection();
    const Eigen::Vector4d c = projection.worldToClip * p.cast<double>().homogeneous();
    const double ratio = window->view()->devicePixelRatioF();
    return {static_cast<int>(std::lround((c.x() / c.w() + 1.0) * 0.5 * projection.width / ratio)),
            static_cast<int>(std::lround((1.0 - c.y() / c.w()) * 0.5 * projection.height / ratio))};
  }
  void key(Qt::Key k, Qt::KeyboardModifiers modifiers = Qt::NoModifier) { QTest::keyClick(window->view(), k, modifiers); }
  void click(const QPoint& at, Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QTest::mousePress(window->view(), Qt::LeftButton, modifiers, at);
    QTest::mouseRelease(window->view(), Qt::LeftButton, modifiers, at);
  }
  [[nodiscard]] std::size_t count(const std::vector<std::uint32_t>& points, std::uint16_t cls) const {
    const auto& labels = annotation->document().labels();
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
  ASSERT_TRUE(annotation->setSuggestions(s.suggestions, s.parts, QStringLiteral("test")).isEmpty());
  ASSERT_EQ(annotation->reviewItems().size(), 2U);
  EXPECT_EQ(annotation->reviewIndex(), -1);
  EXPECT_EQ(labelled(1), 0U) << "suggestions are not labels until accepted";
  // ] goes to the most uncertain object (b, 0.8 bits), highlighted and framed in the view.
  key(Qt::Key_BracketRight);
  ASSERT_EQ(annotation->reviewIndex(), 0);
  EXPECT_EQ(annotation->reviewItems()[0].id, 2);
  const QImage framed = window->view()->renderImage();
  // Highlighted (yellow) and framed: the highlight's centre is the view's.
  double sx = 0.0;
  double sy = 0.0;
  int highlighted = 0;
  for (int y = 0; y < framed.height(); ++y) {
    for (int x = 0; x < framed.width(); ++x) {
      if (colorNear(framed.pixelColor(x, y), QColor(255, 235, 0), 60)) {
        sx += x;
        sy += y;
        ++highlighted;
      }
    }
  }
  ASSERT_GT(highlighted, 1000) << saveForInspection(framed, "review_highlight");
  EXPECT_NEAR(sx / highlighted, framed.width() / 2.0, framed.width() * 0.05) << saveForInspection(framed, "review_framing");
  EXPECT_NEAR(sy / highlighted, framed.height() / 2.0, framed.height() * 0.05);
  auto* status = window->findChild<QLabel*>(QStringLiteral("ReviewStatus"));
  ASSERT_NE(status, nullptr);
  EXPECT_NE(status->text().indexOf(QStringLiteral("0.80 bits")), -1) << status->text().toStdString();
  // Y accepts: b's points become a new apple instance, the review moves on to a.
  key(Qt::Key_Y);
  EXPECT_EQ(count(s.b, 1), s.b.size());
  const std::uint16_t instanceB = annotation->document().labels().instances[s.b.front()];
  EXPECT_EQ(instanceB, 1);
  EXPECT_EQ(annotation->reviewIndex(), 1);
  EXPECT_EQ(count(s.a, 1), 0U);
  EXPECT_NE(annotation->document().undoText().find("accept object 2"), std::string::npos);
  // Accept all: a (b is labelled already and left alone) in one undoable edit.
  key(Qt::Key_Y, Qt::ShiftModifier);
  EXPECT_EQ(count(s.a, 1), s.a.size());
  const std::uint16_t instanceA = annotation->document().labels().instances[s.a.front()];
  EXPECT_NE(instanceA, instanceB);
  EXPECT_NE(instanceA, 0);
  ASSERT_TRUE(annotation->undo());
  EXPECT_EQ(count(s.a, 1), 0U);
  EXPECT_EQ(count(s.b, 1), s.b.size());
  // Parts: every part above 0.01 bits, highest first; accepting gives it the current class.
  annotation->setReviewKind(AnnotationSupervisor::ReviewKind::Parts);
  ASSERT_EQ(annotation->reviewItems().size(), 7U) << "part 3 (0 bits) is certain";
  EXPECT_EQ(annotation->reviewItems()[0].id, 6);
  EXPECT_NEAR(annotation->reviewItems()[2].entropy, 0.5, 1e-6);
  EXPECT_TRUE(annotation->reviewNext());
  EXPECT_TRUE(annotation->reviewNext());
  EXPECT_TRUE(annotation->reviewPrevious());
  annotation->setCurrentClass(2);
  const std::vector<std::uint32_t> part = annotation->reviewItems()[static_cast<std::size_t>(annotation->reviewIndex())].points;
  EXPECT_EQ(annotation->acceptReviewItem(), part.size());
  EXPECT_EQ(count(part, 2), part.size());
}

TEST_F(AnnotationReviewTest, FillsAndTheEyedropperWorkByClicking) {
  const TwoAppleScene s = twoApples();
  show(s);
  // Supervoxel fill (F): a click on a's front labels exactly a's front part (the cloud's "part" field).
  key(Qt::Key_F);
  annotation->setCurrentClass(1);
  annotation->setCurrentInstance(5);
  click(screenOf(kCentreA - Eigen::Vector3f(kRadius, 0, 0)));
  std::vector<std::uint32_t> frontOfA;
  for (const std::uint32_t i : s.a) {
    if (s.parts[i] == 4) {
      frontOfA.push_back(i);
    }
  }
  EXPECT_EQ(labelled(1), frontOfA.size());
  EXPECT_EQ(count(frontOfA, 1), frontOfA.size());
  EXPECT_EQ(annotation->document().labels().instances[frontOfA.front()], 5);
  // Region fill (G): a click on the wall labels the whole wall (connected at 5 mm spacing) and
  // nothing of the apples 6 cm in front of it.
  key(Qt::Key_G);
  annotation->setCurrentClass(5);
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
  annotation->setCurrentClass(3);
  annotation->setCurrentInstance(0);
  click(screenOf(kCentreA - Eigen::Vector3f(kRadius, 0, 0)));
  EXPECT_EQ(annotation->currentClass(), 1);
  EXPECT_EQ(annotation->currentInstance(), 5);
  // A click on empty space changes nothing.
  key(Qt::Key_F);
  const auto before = annotation->document().labels();
  click(QPoint(3, 3));
  EXPECT_EQ(annotation->document().labels(), before);
}

TEST_F(AnnotationReviewTest, SplitSeparatesTwoApplesLabelledAsOneAndMergeJoinsThem) {
  const TwoAppleScene s = twoApples({-1, -1, -1, -1, 0, 0, 0, 0});  // one suggested object over both
  show(s);
  ASSERT_TRUE(annotation->setSuggestions(s.suggestions, s.parts, QStringLiteral("test")).isEmpty());
  ASSERT_EQ(annotation->reviewItems().size(), 1U);
  ASSERT_TRUE(annotation->reviewNext());
  ASSERT_EQ(annotation->acceptReviewItem(), s.a.size() + s.b.size());
  const std::uint16_t joint = annotation->document().labels().instances[s.a.front()];
  EXPECT_EQ(annotation->splitInstance(joint), s.b.size());
  const auto& labels = annotation->document().labels();
  const std::uint16_t other = labels.instances[s.b.front()];
  EXPECT_NE(other, joint);
  for (const std::uint32_t i : s.a) {
    ASSERT_EQ(labels.instances[i], joint);
  }
  for (const std::uint32_t i : s.b) {
    ASSERT_EQ(labels.instances[i], other);
    ASSERT_EQ(labels.classes[i], 1);
  }
  EXPECT_EQ(annotation->mergeInstance(other, joint), s.b.size());
  EXPECT_EQ(annotation->document().labels().instances[s.b.back()], joint);
  ASSERT_TRUE(annotation->undo());
  EXPECT_EQ(annotation->document().labels().instances[s.b.back()], other);
  EXPECT_EQ(annotation->mergeInstance(joint, joint), 0U);
  EXPECT_EQ(annotation->splitInstance(0), 0U);
}

TEST_F(AnnotationReviewTest, HideLabelledAndShowOneClass) {
  const TwoAppleScene s = twoApples();
  show(s);
  ASSERT_TRUE(annotation->setSuggestions(s.suggestions, s.parts, QStringLiteral("test")).isEmpty());
  ASSERT_TRUE(annotation->reviewNext());
  ASSERT_EQ(annotation->acceptReviewItem(), s.b.size());  // b is an apple now
  const std::size_t all = s.cloud->size();
  EXPECT_EQ(window->view()->shownPoints(), all);
  annotation->end();  // the review framed b: look at the whole scene again, then go on annotating
  window->view()->resetCamera();
  ASSERT_TRUE(annotation->begin());
  EXPECT_EQ(count(s.b, 1), s.b.size()) << "annotating again keeps the labels";
  EXPECT_TRUE(annotation->document().canUndo());
  const QPoint atBWide = screenOf(kCentreB - Eigen::Vector3f(kRadius, 0, 0));
  key(Qt::Key_H);
  EXPECT_EQ(annotation->visibility(), AnnotationSupervisor::Visibility::HideLabelled);
  EXPECT_EQ(window->view()->shownPoints(), all - s.b.size());
  const QImage hidden = window->view()->renderImage();
  EXPECT_TRUE(colorNear(pixelAt(hidden, atBWide), QColor(120, 120, 120), 30))
      << "the wall shows where b was; " << saveForInspection(hidden, "hide_labelled");
  // A box through everything labels only what is shown: b keeps its class.
  annotation->setTool(AnnotationSupervisor::Tool::Box);
  annotation->setCurrentClass(2);
  drag({QPoint(1, 1), QPoint(window->view()->width() - 2, window->view()->height() - 2)}, Qt::ShiftModifier);
  EXPECT_EQ(count(s.b, 1), s.b.size());
  EXPECT_GT(labelled(2), all / 2);
  EXPECT_EQ(window->view()->shownPoints(), all - labelled(1) - labelled(2)) << "newly labelled points hide too";
  // Only the current class (Shift+H): apple shows b alone.
  annotation->setCurrentClass(1);
  key(Qt::Key_H, Qt::ShiftModifier);
  EXPECT_EQ(window->view()->shownPoints(), s.b.size());
  annotation->setCurrentClass(2);
  EXPECT_EQ(window->view()->shownPoints(), labelled(2)) << "the filter follows the current class";
  key(Qt::Key_H, Qt::ShiftModifier);
  EXPECT_EQ(window->view()->shownPoints(), all);
  // Undo under a filter brings the points back into view.
  key(Qt::Key_H);
  const std::size_t shownBefore = window->view()->shownPoints();
  ASSERT_TRUE(annotation->undo());
  EXPECT_GT(window->view()->shownPoints(), shownBefore);
}

TEST_F(AnnotationReviewTest, AProjectSavesAndReopensLabelsClassesAndSuggestions) {
  TempDir dir;
  const TwoAppleScene s = twoApples();
  show(s);
  core::ClassTable classes = core::ClassTable::standard();
  classes.entries.push_back({6, "stem", {30, 160, 40}, false});
  ASSERT_TRUE(annotation->setClassTable(classes).isEmpty());
  ASSERT_TRUE(annotation->setSuggestions(s.suggestions, s.parts, QStringLiteral("test run")).isEmpty());
  ASSERT_TRUE(annotation->reviewNext());
  ASSERT_GT(annotation->acceptReviewItem(), 0U);
  annotation->setCurrentClass(6);
  ASSERT_GT(annotation->fillAt(QPointF(screenOf(kCentreA - Eigen::Vector3f(kRadius, 0, 0))) *
                               window->view()->devicePixelRatioF()),
            0U);
  const core::PointLabels labels = annotation->document().labels();
  ASSERT_TRUE(annotation->saveProject(dir / "orchard.pomeseg").isEmpty());
  EXPECT_FALSE(annotation->document().modified());
  // Something else entirely, then the project again.
  annotation->end();
  (void)annotation->setSuggestions({}, {}, {});
  ASSERT_TRUE(annotation->setClassTable(core::ClassTable::standard()).isEmpty());
  window->view()->setCloud(wall(40));
  ASSERT_TRUE(annotation->begin());
  ASSERT_TRUE(annotation->openProject(dir / "orchard.pomeseg").isEmpty());
  EXPECT_TRUE(annotation->active());
  EXPECT_EQ(annotation->document().labels(), labels);
  EXPECT_FALSE(annotation->document().modified());
  ASSERT_NE(annotation->classes().find(std::uint16_t{6}), nullptr);
  EXPECT_EQ(annotation->currentClass(), 6);
  ASSERT_TRUE(annotation->hasSuggestions());
  EXPECT_EQ(annotation->reviewItems().size(), 2U);
  EXPECT_EQ(window->view()->cloud()->size(), s.cloud->size());
  // A damaged project: one clear error, the open work stays.
  writeFile(dir / "bad.pomeseg", "{\"format\": \"pomeseg-label-project\", \"version\": 1, \"cloud\": \"missing.pcd\", "
                                 "\"points\": 3, \"classes\": [{\"id\": 0, \"name\": \"unlabelled\", \"color\": [0,0,0]}]}");
  const QString error = annotation->openProject(dir / "bad.pomeseg");
  EXPECT_NE(error.indexOf(QStringLiteral("missing.pcd")), -1) << error.toStdString();
  EXPECT_EQ(annotation->document().labels(), labels);
  EXPECT_TRUE(annotation->active());
}

TEST_F(AnnotationReviewTest, TheClassListIsEditableAndRefusesToDropClassesInUse) {
  const TwoAppleScene s = twoApples();
  show(s);
  annotation->setCurrentClass(2);
  ASSERT_GT(annotation->fillAt(QPointF(screenOf(kCentreA - Eigen::Vector3f(kRadius, 0, 0))) *
                               window->view()->devicePixelRatioF()),
            0U);
  widgets::ClassTableDialog dialog(annotation->classes(), &annotation->document().labels());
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
  ASSERT_TRUE(annotation->setClassTable(edited).isEmpty());
  EXPECT_EQ(window->findChild<QComboBox*>(QStringLiteral("AnnotateClass"))->count(), 6);
  ASSERT_NE(annotation->classes().find(std::string("stem")), nullptr);
  EXPECT_TRUE(annotation->classes().find(std::string("stem"))->things);
  EXPECT_EQ(annotation->currentClass(), 2) << "the current class survives the edit";
  // The supervisor refuses a table without a class in use, too.
  core::ClassTable noLeaf = core::ClassTable::standard();
  std::erase_if(noLeaf.entries, [](const auto& e) { return e.id == 2; });
  EXPECT_FALSE(annotation->setClassTable(noLeaf).isEmpty());
  EXPECT_NE(annotation->classes().find(std::string("stem")), nullptr);
}

}  // namespace
}  // namespace pomeseg::test
