// The annotation session without a window: labelling with undo / redo, resuming, the class list, the visibility
// filter, fills and the eyedropper by point, instance split and merge, the review of suggestions, label files and
// projects, and crash recovery.
#include "widgets/annotation/annotation_session.h"

#include "engine/core/color_map.h"
#include "engine/core/error.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/label_files.h"
#include "tests/support/test_paths.h"
#include "tests/widgets/annotation/annotation_scenes.h"
#include "widgets/annotation/annotation_recovery.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pomeseg::test {
namespace {

using widgets::AnnotationRecovery;
using widgets::AnnotationSession;
using Tool = AnnotationSession::Tool;
using Visibility = AnnotationSession::Visibility;
using ReviewKind = AnnotationSession::ReviewKind;

constexpr std::uint16_t kApple = 1;
constexpr std::uint16_t kLeaf = 2;
constexpr std::uint16_t kBackground = 5;

std::vector<std::uint32_t> range(std::uint32_t from, std::uint32_t to) {
  std::vector<std::uint32_t> out(to - from);
  std::iota(out.begin(), out.end(), from);
  return out;
}

class AnnotationSessionTest : public testing::Test {
 protected:
  /// Counts the session's signals.
  void SetUp() override {
    QObject::connect(&session, &AnnotationSession::shownChanged, [this] { ++shownChanges; });
    QObject::connect(&session, &AnnotationSession::colorsChanged,
                     [this](const std::vector<std::uint32_t>& points) { recoloured = points; });
    QObject::connect(&session, &AnnotationSession::reviewItemShown, [this](const Eigen::Vector3f& c, float extent) {
      framedAt = c;
      framedExtent = extent;
    });
  }
  [[nodiscard]] std::size_t labelled(std::uint16_t cls) const {
    const auto& c = session.document().labels().classes;
    return static_cast<std::size_t>(std::count(c.begin(), c.end(), cls));
  }
  [[nodiscard]] std::size_t count(const std::vector<std::uint32_t>& points, std::uint16_t cls) const {
    const auto& labels = session.document().labels();
    return static_cast<std::size_t>(
        std::count_if(points.begin(), points.end(), [&](std::uint32_t i) { return labels.classes[i] == cls; }));
  }

  AnnotationSession session;
  int shownChanges = 0;
  std::vector<std::uint32_t> recoloured;
  Eigen::Vector3f framedAt = Eigen::Vector3f::Zero();
  float framedExtent = 0.0F;
};

TEST_F(AnnotationSessionTest, LabelsAreEditsThatUndoRedoAndResume) {
  const auto cloud = wall(50);
  ASSERT_TRUE(session.begin(cloud).isEmpty());
  EXPECT_TRUE(session.active());
  EXPECT_EQ(shownChanges, 1) << "the display copy is shown";
  EXPECT_EQ(session.shown()->colors[0], cloud->colors[0]) << "unlabelled points keep their own colour";
  session.setCurrentClass(kApple);
  session.newInstance();
  EXPECT_EQ(session.currentInstance(), 1);

  const auto points = range(0, 100);
  EXPECT_EQ(session.label(points, false, QStringLiteral("brush")), 100U);
  EXPECT_EQ(labelled(kApple), 100U);
  EXPECT_EQ(session.document().labels().instances[5], 1);
  EXPECT_EQ(recoloured, points);
  EXPECT_EQ(session.shown()->colors[5], session.labelColor(kApple, 1)) << "apples by instance";
  EXPECT_NE(session.document().undoText().find("brush: apple, instance 1"), std::string::npos);
  EXPECT_NE(session.status().indexOf(QStringLiteral("100 of 2500 points labelled (unsaved)")), -1)
      << session.status().toStdString();

  EXPECT_EQ(session.label(range(50, 60), true, QStringLiteral("box")), 10U) << "erase";
  EXPECT_EQ(labelled(kApple), 90U);
  ASSERT_TRUE(session.undo());
  EXPECT_EQ(labelled(kApple), 100U);
  ASSERT_TRUE(session.undo());
  EXPECT_EQ(labelled(kApple), 0U);
  EXPECT_FALSE(session.undo());
  ASSERT_TRUE(session.redo());
  EXPECT_EQ(labelled(kApple), 100U);

  // Ending and beginning again on the display copy (the view still shows it) resumes with the history.
  session.end();
  EXPECT_FALSE(session.active());
  EXPECT_EQ(session.label(points, false, QStringLiteral("brush")), 0U) << "nothing happens when not annotating";
  ASSERT_TRUE(session.begin(session.shown()).isEmpty());
  EXPECT_EQ(labelled(kApple), 100U);
  EXPECT_TRUE(session.document().canUndo());
  // Another cloud starts afresh.
  const std::size_t generation = session.documentGeneration();
  ASSERT_TRUE(session.begin(wall(10)).isEmpty());
  EXPECT_EQ(labelled(kApple), 0U);
  EXPECT_FALSE(session.document().canUndo());
  EXPECT_NE(session.documentGeneration(), generation);
}

double rgbDistance(const core::Rgb8& a, const core::Rgb8& b) {
  return std::sqrt(std::pow(a.r - b.r, 2.0) + std::pow(a.g - b.g, 2.0) + std::pow(a.b - b.b, 2.0));
}

TEST_F(AnnotationSessionTest, InstanceColoursAreNeverAClassColourAndTheHighlightIsNotTheEntropyMapsTop) {
  const core::ClassTable table = core::ClassTable::standard();
  const core::ClassTable::Entry* apple = table.find(std::string("apple"));
  ASSERT_NE(apple, nullptr);
  for (std::uint16_t instance = 1; instance <= 24; ++instance) {
    const core::Rgb8 c = session.labelColor(apple->id, instance);
    for (const auto& e : table.entries) {
      EXPECT_GE(rgbDistance(c, e.color), 80.0) << "instance " << instance << " looks like class " << e.name;
    }
    EXPECT_GE(rgbDistance(c, core::kHighlightColor), 80.0) << "instance " << instance << " looks like the highlight";
  }
  EXPECT_NE(session.labelColor(apple->id, 1), session.labelColor(apple->id, 2));
  // The review highlight against the whole entropy / height scale and every class.
  for (double t = 0.0; t <= 1.0; t += 0.01) {
    EXPECT_GE(rgbDistance(core::kHighlightColor, core::viridis(t)), 120.0) << "at t = " << t;
  }
  for (const auto& e : table.entries) {
    EXPECT_GE(rgbDistance(core::kHighlightColor, e.color), 120.0) << e.name;
  }
  // A table whose classes take most of the palette still leaves instance colours (the whole palette at worst).
  EXPECT_FALSE(core::paletteAvoiding({{230, 25, 75}, {60, 180, 75}, {255, 225, 25}}).empty());
  EXPECT_EQ(core::paletteAvoiding({}).size(), 12U);
  EXPECT_EQ(core::paletteAvoiding({{0, 0, 0}}, 1000.0).size(), 12U) << "nothing far enough: the whole palette";
}

TEST_F(AnnotationSessionTest, TransferredLabelsComeInAsSuggestionsToReview) {
  const auto cloud = wall(40);
  ASSERT_TRUE(session.begin(cloud).isEmpty());
  const test::TempDir dir;
  core::PointLabels proposed = core::PointLabels::unlabelled(cloud->size());
  proposed.entropy.assign(cloud->size(), 0.0F);
  for (std::size_t i = 0; i < 12; ++i) {
    proposed.classes[i] = 1;
    proposed.instances[i] = 3;
    proposed.entropy[i] = i < 2 ? 0.9F : 0.0F;  // two boundary points the transfer was unsure of
  }
  io::writeLabelledCloud(dir / "proposed.ply", *cloud, proposed);
  ASSERT_TRUE(session.importSuggestions(dir / "proposed.ply").isEmpty());
  EXPECT_TRUE(session.hasSuggestions());
  EXPECT_FALSE(session.reviewItems().empty());
  EXPECT_EQ(labelled(1), 0U) << "suggestions are not labels until accepted";
  ASSERT_TRUE(session.reviewNext());
  EXPECT_EQ(session.acceptReviewItem(), 12U);
  EXPECT_EQ(labelled(1), 12U);
  // Suggestions for another cloud: refused, nothing changes.
  io::writeLabelledCloud(dir / "other.ply", *wall(10), core::PointLabels::unlabelled(wall(10)->size()));
  EXPECT_FALSE(session.importSuggestions(dir / "other.ply").isEmpty());
  EXPECT_EQ(labelled(1), 12U);
}

TEST_F(AnnotationSessionTest, AnEmptyCloudIsRefusedWithAReason) {
  EXPECT_FALSE(session.begin(nullptr).isEmpty());
  EXPECT_FALSE(session.begin(std::make_shared<core::PointCloud>()).isEmpty());
  EXPECT_FALSE(session.active());
  EXPECT_NE(session.status().indexOf(QStringLiteral("Nothing to annotate")), -1);
}

TEST_F(AnnotationSessionTest, TheClassListCannotDropAClassInUse) {
  ASSERT_TRUE(session.begin(wall(20)).isEmpty());
  session.setCurrentClass(kLeaf);
  ASSERT_GT(session.label(range(0, 10), false, QStringLiteral("brush")), 0U);
  core::ClassTable noLeaf = core::ClassTable::standard();
  std::erase_if(noLeaf.entries, [](const auto& e) { return e.id == kLeaf; });
  EXPECT_NE(session.setClassTable(noLeaf).indexOf(QStringLiteral("lacks")), -1);
  EXPECT_NE(session.classes().find(kLeaf), nullptr) << "the table is unchanged";
  core::ClassTable withStem = core::ClassTable::standard();
  withStem.entries.push_back({6, "stem", {30, 160, 40}, false});
  int tableChanges = 0;
  QObject::connect(&session, &AnnotationSession::classTableChanged, [&] { ++tableChanges; });
  EXPECT_TRUE(session.setClassTable(withStem).isEmpty());
  EXPECT_EQ(tableChanges, 1);
  EXPECT_EQ(session.currentClass(), kLeaf) << "the current class survives";
  core::ClassTable broken = withStem;
  broken.entries.push_back({6, "twin", {1, 2, 3}, false});
  EXPECT_FALSE(session.setClassTable(broken).isEmpty()) << "a duplicate id";
  session.setCurrentClass(99);
  EXPECT_EQ(session.currentClass(), kLeaf) << "an unknown class is not taken";
}

TEST_F(AnnotationSessionTest, TheVisibilityFilterHidesPointsFromTheDisplayAndTheFills) {
  const TwoAppleScene s = twoApples();
  ASSERT_TRUE(session.begin(s.cloud).isEmpty());
  session.setCurrentClass(kApple);
  session.setCurrentInstance(3);
  ASSERT_EQ(session.label(s.b, false, QStringLiteral("brush")), s.b.size());
  const int before = shownChanges;
  session.setVisibility(Visibility::HideLabelled);
  EXPECT_GT(shownChanges, before);
  EXPECT_EQ(session.hiddenPoints(), s.b.size());
  EXPECT_FALSE(session.shown()->points[s.b.front()].allFinite());
  EXPECT_TRUE(session.shown()->points[s.a.front()].allFinite());
  EXPECT_TRUE(session.hidden(s.b.front()));
  // A region fill on the wall labels the wall; the hidden apple stays an apple.
  session.setCurrentClass(kBackground);
  EXPECT_EQ(session.fill(0, true, false), 40000U);
  EXPECT_EQ(count(s.b, kApple), s.b.size());
  EXPECT_EQ(session.hiddenPoints(), s.b.size() + 40000U) << "newly labelled points hide too";
  // Only the current class: it follows the class.
  session.setVisibility(Visibility::OnlyCurrentClass);
  EXPECT_EQ(session.hiddenPoints(), s.cloud->size() - 40000U);
  session.setCurrentClass(kApple);
  EXPECT_EQ(session.hiddenPoints(), s.cloud->size() - s.b.size());
  // Ending brings every point back into the display copy.
  session.end();
  EXPECT_TRUE(std::all_of(session.shown()->points.begin(), session.shown()->points.end(),
                          [](const Eigen::Vector3f& p) { return p.allFinite(); }));
}

TEST_F(AnnotationSessionTest, FillsAndTheEyedropperWorkFromAPoint) {
  const TwoAppleScene s = twoApples();
  ASSERT_TRUE(session.begin(s.cloud).isEmpty());
  EXPECT_TRUE(session.partsKnown()) << "the cloud's \"part\" field";
  session.setCurrentClass(kApple);
  session.setCurrentInstance(5);
  std::vector<std::uint32_t> frontOfA;
  std::copy_if(s.a.begin(), s.a.end(), std::back_inserter(frontOfA), [&](std::uint32_t i) { return s.parts[i] == 4; });
  EXPECT_EQ(session.fill(frontOfA[10], false, false), frontOfA.size()) << "supervoxel fill: the seed's part";
  EXPECT_EQ(labelled(kApple), frontOfA.size());
  // Region fill: everything connected to the seed (5 mm spacing) with its label — the wall, not the apples.
  session.setCurrentClass(kBackground);
  EXPECT_EQ(session.fill(0, true, false), 40000U);
  EXPECT_EQ(count(s.a, kBackground) + count(s.b, kBackground), 0U);
  EXPECT_EQ(session.fill(17, true, true), 40000U) << "erase: the connected region of the same label";
  EXPECT_EQ(labelled(kBackground), 0U);
  EXPECT_EQ(labelled(kApple), frontOfA.size()) << "the erase stops at the label's boundary";
  // Pick: the point's class and instance become the current ones.
  session.setCurrentClass(3);
  session.setCurrentInstance(0);
  ASSERT_TRUE(session.pick(frontOfA[3]));
  EXPECT_EQ(session.currentClass(), kApple);
  EXPECT_EQ(session.currentInstance(), 5);
  EXPECT_FALSE(session.pick(static_cast<std::uint32_t>(s.cloud->size()))) << "no such point";
  EXPECT_EQ(session.fill(static_cast<std::uint32_t>(s.cloud->size()), false, false), 0U);
}

TEST_F(AnnotationSessionTest, SupervoxelsAreComputedOnceForACloudWithoutParts) {
  const auto apple = std::make_shared<const core::PointCloud>(io::readCloud(testData("uw-apple/apple.pcd")).cloud);
  ASSERT_TRUE(session.begin(apple).isEmpty());  // a real capture: no "part" field
  EXPECT_FALSE(session.partsKnown());
  session.setCurrentClass(kApple);
  std::size_t filled = 0;
  for (std::uint32_t seed = 0; seed < apple->size() && filled <= 1; seed += 97) {
    filled = session.fill(seed, false, false);
  }
  EXPECT_GT(filled, 10U);
  EXPECT_LT(filled, apple->size()) << "a supervoxel, not the whole apple";
  EXPECT_TRUE(session.partsKnown());
}

TEST_F(AnnotationSessionTest, SplitSeparatesTwoApplesLabelledAsOneAndMergeJoinsThem) {
  const TwoAppleScene s = twoApples({-1, -1, -1, -1, 0, 0, 0, 0});  // one suggested object over both
  ASSERT_TRUE(session.begin(s.cloud).isEmpty());
  ASSERT_TRUE(session.setSuggestions(s.suggestions, s.parts, QStringLiteral("test")).isEmpty());
  ASSERT_EQ(session.reviewItems().size(), 1U);
  ASSERT_TRUE(session.reviewNext());
  ASSERT_EQ(session.acceptReviewItem(), s.a.size() + s.b.size());
  const auto& labels = session.document().labels();
  const std::uint16_t joint = labels.instances[s.a.front()];
  EXPECT_EQ(session.splitInstance(joint), s.b.size());
  const std::uint16_t other = labels.instances[s.b.front()];
  EXPECT_NE(other, joint);
  EXPECT_TRUE(std::all_of(s.a.begin(), s.a.end(), [&](std::uint32_t i) { return labels.instances[i] == joint; }));
  EXPECT_TRUE(std::all_of(s.b.begin(), s.b.end(), [&](std::uint32_t i) { return labels.instances[i] == other; }));
  EXPECT_EQ(count(s.b, kApple), s.b.size());
  EXPECT_EQ(session.mergeInstance(other, joint), s.b.size());
  EXPECT_EQ(labels.instances[s.b.back()], joint);
  ASSERT_TRUE(session.undo());
  EXPECT_EQ(session.document().labels().instances[s.b.back()], other);
  EXPECT_EQ(session.mergeInstance(joint, joint), 0U);
  EXPECT_NE(session.status().indexOf(QStringLiteral("two different instances")), -1);
  EXPECT_EQ(session.splitInstance(0), 0U);
  EXPECT_EQ(session.mergeInstance(999, joint), 0U);
}

TEST_F(AnnotationSessionTest, TheReviewWalksSuggestionsMostUncertainFirst) {
  const TwoAppleScene s = twoApples();
  ASSERT_TRUE(session.begin(s.cloud).isEmpty());
  EXPECT_NE(session.reviewStatus().indexOf(QStringLiteral("No suggestions")), -1);
  EXPECT_FALSE(session.setSuggestions(core::PointLabels::unlabelled(5), {}, QStringLiteral("bad")).isEmpty())
      << "suggestions of another size";
  ASSERT_TRUE(session.setSuggestions(s.suggestions, s.parts, QStringLiteral("test")).isEmpty());
  ASSERT_EQ(session.reviewItems().size(), 2U);
  EXPECT_EQ(labelled(kApple), 0U) << "suggestions are not labels until accepted";
  ASSERT_TRUE(session.reviewNext());
  EXPECT_EQ(session.reviewItems()[0].id, 2) << "b (0.8 bits) first";
  EXPECT_LT((framedAt - kCentreB).norm(), 0.005F) << "the view is asked to frame it";
  EXPECT_NEAR(framedExtent, kRadius, 0.002F);
  EXPECT_EQ(session.shown()->colors[s.b.front()], core::kHighlightColor) << "highlighted";
  EXPECT_NE(session.reviewStatus().indexOf(QStringLiteral("0.80 bits")), -1) << session.reviewStatus().toStdString();
  // Accepting labels b as a new instance and moves on to a.
  EXPECT_EQ(session.acceptReviewItem(), s.b.size());
  EXPECT_EQ(count(s.b, kApple), s.b.size());
  EXPECT_EQ(session.reviewIndex(), 1);
  EXPECT_EQ(session.currentInstance(), session.document().labels().instances[s.b.front()]);
  EXPECT_EQ(session.acceptReviewItem(), s.a.size());
  EXPECT_EQ(session.reviewIndex(), 1) << "the end: the last item stays current";
  EXPECT_NE(session.reviewStatus().indexOf(QStringLiteral("End of the review")), -1);
  ASSERT_TRUE(session.undo());
  // Accept all: a (b is labelled already and left alone) in one edit.
  EXPECT_EQ(session.acceptAllObjects(), s.a.size());
  EXPECT_NE(session.document().labels().instances[s.a.front()], session.document().labels().instances[s.b.front()]);
  ASSERT_TRUE(session.undo());
  EXPECT_EQ(count(s.a, kApple), 0U);
  // Parts: every part above 0.01 bits, highest first; accepting gives it the current class.
  session.setReviewKind(ReviewKind::Parts);
  ASSERT_EQ(session.reviewItems().size(), 7U) << "part 3 (0 bits) is certain";
  EXPECT_EQ(session.reviewItems()[0].id, 6);
  ASSERT_TRUE(session.reviewNext());
  ASSERT_TRUE(session.reviewNext());
  ASSERT_TRUE(session.reviewPrevious());
  EXPECT_FALSE(session.reviewPrevious());
  session.setCurrentClass(kLeaf);
  const auto part = session.reviewItems()[0].points;
  EXPECT_EQ(session.acceptReviewItem(), part.size());
  EXPECT_EQ(count(part, kLeaf), part.size());
  // No suggestions any more.
  ASSERT_TRUE(session.setSuggestions({}, {}, {}).isEmpty());
  EXPECT_TRUE(session.reviewItems().empty());
  EXPECT_EQ(session.acceptAllObjects(), 0U);
}

TEST_F(AnnotationSessionTest, LabelsSaveAndImportBackAndABadImportChangesNothing) {
  TempDir dir;
  ASSERT_TRUE(session.begin(wall(30)).isEmpty());
  session.setCurrentClass(kApple);
  session.setCurrentInstance(2);
  ASSERT_EQ(session.label(range(0, 300), false, QStringLiteral("brush")), 300U);
  const core::PointLabels labels = session.document().labels();
  for (const char* name : {"labels.pcd", "labels.ply", "labels.label"}) {
    ASSERT_TRUE(session.save(dir / name).isEmpty()) << name;
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "labels.bin")) << "SemanticKITTI's points beside the labels";
  ASSERT_TRUE(session.save(dir / "apples.json").isEmpty());
  EXPECT_FALSE(session.document().modified());
  ASSERT_EQ(session.label(range(0, 900), true, QStringLiteral("box")), 300U);
  for (const char* name : {"labels.pcd", "labels.ply", "labels.label"}) {
    ASSERT_TRUE(session.importLabels(dir / name).isEmpty()) << name;
    EXPECT_EQ(session.document().labels().classes, labels.classes) << name;
    EXPECT_EQ(session.document().labels().instances, labels.instances) << name;
  }
  // A file of another cloud: one line naming it, the labels stay.
  AnnotationSession other;
  ASSERT_TRUE(other.begin(wall(10)).isEmpty());
  ASSERT_TRUE(other.save(dir / "small.label").isEmpty());
  const QString error = session.importLabels(dir / "small.label");
  EXPECT_NE(error.indexOf(QStringLiteral("small.label")), -1) << error.toStdString();
  EXPECT_EQ(session.document().labels().classes, labels.classes);
  EXPECT_FALSE(session.importLabels(dir / "missing.pcd").isEmpty());
  EXPECT_FALSE(session.save(dir / "no" / "such" / "folder.pcd").isEmpty());
}

TEST_F(AnnotationSessionTest, AProjectSavesAndReopensEverything) {
  TempDir dir;
  const TwoAppleScene s = twoApples();
  ASSERT_TRUE(session.begin(s.cloud).isEmpty());
  core::ClassTable classes = core::ClassTable::standard();
  classes.entries.push_back({6, "stem", {30, 160, 40}, false});
  ASSERT_TRUE(session.setClassTable(classes).isEmpty());
  ASSERT_TRUE(session.setSuggestions(s.suggestions, s.parts, QStringLiteral("test run")).isEmpty());
  ASSERT_TRUE(session.reviewNext());
  ASSERT_GT(session.acceptReviewItem(), 0U);
  session.setCurrentClass(6);
  ASSERT_GT(session.fill(s.a.front(), false, false), 0U);
  const core::PointLabels labels = session.document().labels();
  ASSERT_TRUE(session.saveProject(dir / "orchard.pomeseg", QStringLiteral("two apples")).isEmpty());
  EXPECT_FALSE(session.document().modified());

  AnnotationSession reopened;
  ASSERT_TRUE(reopened.openProject(dir / "orchard.pomeseg").isEmpty());
  EXPECT_TRUE(reopened.active());
  EXPECT_EQ(reopened.document().labels(), labels);
  EXPECT_FALSE(reopened.document().modified());
  EXPECT_NE(reopened.classes().find(std::uint16_t{6}), nullptr);
  EXPECT_EQ(reopened.currentClass(), 6);
  EXPECT_TRUE(reopened.hasSuggestions());
  EXPECT_EQ(reopened.suggestionOrigin(), QStringLiteral("test run"));
  EXPECT_EQ(reopened.reviewItems().size(), 2U);
  EXPECT_TRUE(reopened.partsKnown()) << "the parts travel in the cloud's part field";
  // A damaged project: one clear error, the open work stays.
  writeFile(dir / "bad.pomeseg",
            "{\"format\": \"pomeseg-label-project\", \"version\": 1, \"cloud\": \"missing.pcd\", "
            "\"points\": 3, \"classes\": [{\"id\": 0, \"name\": \"unlabelled\", \"color\": [0,0,0]}]}");
  const QString error = reopened.openProject(dir / "bad.pomeseg");
  EXPECT_NE(error.indexOf(QStringLiteral("missing.pcd")), -1) << error.toStdString();
  EXPECT_EQ(reopened.document().labels(), labels);
  EXPECT_TRUE(reopened.active());
}

TEST(AnnotationRecoveryTest, UnsavedWorkIsAutosavedOnceDescribedReadBackAndDiscarded) {
  TempDir dir;
  AnnotationRecovery recovery(dir / "recovery");
  EXPECT_TRUE(recovery.description().isEmpty());
  AnnotationSession session;
  ASSERT_TRUE(session.begin(wall(20)).isEmpty());
  EXPECT_TRUE(recovery.autosave(*session.source(), session.document(), session.documentGeneration(), "x").isEmpty());
  EXPECT_FALSE(std::filesystem::exists(dir / "recovery" / "labels.pcd")) << "nothing unsaved, nothing written";
  session.setCurrentClass(kLeaf);
  ASSERT_GT(session.label(range(0, 40), false, QStringLiteral("brush")), 0U);
  ASSERT_TRUE(recovery.autosave(*session.source(), session.document(), session.documentGeneration(), "wall").isEmpty());
  const auto written = std::filesystem::last_write_time(dir / "recovery" / "labels.pcd");
  EXPECT_NE(recovery.description().indexOf(QStringLiteral("400 points (wall)")), -1)
      << recovery.description().toStdString();
  std::filesystem::remove(dir / "recovery" / "labels.pcd");
  ASSERT_TRUE(recovery.autosave(*session.source(), session.document(), session.documentGeneration(), "wall").isEmpty());
  EXPECT_FALSE(std::filesystem::exists(dir / "recovery" / "labels.pcd")) << "no new edit: not written again";
  ASSERT_GT(session.label(range(40, 50), false, QStringLiteral("brush")), 0U);
  ASSERT_TRUE(recovery.autosave(*session.source(), session.document(), session.documentGeneration(), "wall").isEmpty());
  ASSERT_TRUE(std::filesystem::exists(dir / "recovery" / "labels.pcd"));
  (void)written;
  const io::LabelledCloud back = recovery.read(session.classes());
  EXPECT_EQ(back.cloud.size(), 400U);
  EXPECT_EQ(back.labels.classes, session.document().labels().classes);
  recovery.discard();
  EXPECT_TRUE(recovery.description().isEmpty());
  EXPECT_THROW((void)recovery.read(session.classes()), core::InputError);
  // An unwritable folder is an error line, not a crash.
  writeFile(dir / "file", "x");
  recovery.setDirectory(dir / "file" / "recovery");
  ASSERT_GT(session.label(range(50, 60), false, QStringLiteral("brush")), 0U);
  EXPECT_FALSE(
      recovery.autosave(*session.source(), session.document(), session.documentGeneration(), "wall").isEmpty());
}

}  // namespace
}  // namespace pomeseg::test
