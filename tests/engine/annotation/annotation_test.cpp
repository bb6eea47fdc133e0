// Annotation: undo / redo of every edit, instance operations, the run's point estimate and the
// simulated ground truth as labels, sphere fits of labelled apples.
#include "engine/annotation/instance_spheres.h"
#include "engine/annotation/label_document.h"
#include "engine/annotation/run_labels.h"
#include "engine/annotation/screen_selection.h"
#include "engine/core/error.h"
#include "engine/io/cloud_writer.h"
#include "engine/io/json_file.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>
#include <random>

namespace pomeseg::annotation {
namespace {

TEST(LabelDocument, EveryEditUndoesAndRedoesExactly) {
  LabelDocument doc(core::PointLabels::unlabelled(100));
  const core::PointLabels start = doc.labels();
  EXPECT_FALSE(doc.canUndo());
  EXPECT_FALSE(doc.modified());
  std::vector<std::uint32_t> first{1, 2, 3, 3, 500};  // a duplicate and an out-of-range index
  EXPECT_EQ(doc.apply(first, {1, 7}, "brush apple"), 3U);
  const core::PointLabels afterFirst = doc.labels();
  EXPECT_EQ(doc.labels().classes[2], 1);
  EXPECT_EQ(doc.labels().instances[3], 7);
  EXPECT_TRUE(doc.modified());
  // Only the class: instances stay.
  EXPECT_EQ(doc.apply({2, 4}, {2, std::nullopt}, "leaf"), 2U);
  EXPECT_EQ(doc.labels().classes[2], 2);
  EXPECT_EQ(doc.labels().instances[2], 7);
  const core::PointLabels afterSecond = doc.labels();
  EXPECT_EQ(doc.apply({2, 4}, {2, std::nullopt}, "nothing changes"), 0U);  // no edit recorded
  EXPECT_EQ(doc.undoText(), "leaf");
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.labels(), afterFirst);
  EXPECT_EQ(doc.redoText(), "leaf");
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.labels(), start);
  EXPECT_FALSE(doc.modified());
  EXPECT_FALSE(doc.undo());
  ASSERT_TRUE(doc.redo());
  ASSERT_TRUE(doc.redo());
  EXPECT_EQ(doc.labels(), afterSecond);
  EXPECT_FALSE(doc.redo());
  // A new edit after undo drops the redo branch.
  ASSERT_TRUE(doc.undo());
  doc.apply({9}, {3, 0}, "branch");
  EXPECT_FALSE(doc.canRedo());
  EXPECT_EQ(doc.undoText(), "branch");
}

TEST(LabelDocument, RandomEditsUndoneInReverseRestoreEveryState) {
  std::mt19937 rng(5);
  LabelDocument doc(core::PointLabels::unlabelled(2000));
  std::vector<core::PointLabels> states{doc.labels()};
  for (int e = 0; e < 200; ++e) {
    std::vector<std::uint32_t> points(1 + rng() % 300);
    for (auto& p : points) {
      p = rng() % 2000;
    }
    if (doc.apply(points, {static_cast<std::uint16_t>(rng() % 6), static_cast<std::uint16_t>(rng() % 20)}, "edit") >
        0) {
      states.push_back(doc.labels());
    }
  }
  for (std::size_t k = states.size() - 1; k-- > 0;) {
    ASSERT_TRUE(doc.undo());
    ASSERT_EQ(doc.labels(), states[k]) << k;
  }
  for (std::size_t k = 1; k < states.size(); ++k) {
    ASSERT_TRUE(doc.redo());
    ASSERT_EQ(doc.labels(), states[k]) << k;
  }
}

TEST(LabelDocument, MergeSplitAndBoundedHistory) {
  LabelDocument doc(core::PointLabels::unlabelled(10), 8);
  doc.apply({0, 1, 2}, {1, 1}, "apple 1");
  doc.apply({3, 4}, {1, 2}, "apple 2");
  EXPECT_EQ(doc.newInstanceId(), 3);
  EXPECT_EQ(doc.mergeInstances(2, 1), 2U);
  EXPECT_EQ(doc.pointsOfInstance(1).size(), 5U);
  EXPECT_TRUE(doc.pointsOfInstance(2).empty());
  // Split: some points of instance 1 get a new id.
  doc.apply({3, 4}, {std::nullopt, doc.newInstanceId()}, "split");
  EXPECT_EQ(doc.pointsOfInstance(2).size(), 2U);
  // The history holds at most 8 point records: the oldest edits are dropped, never the newest.
  doc.apply({5, 6, 7, 8, 9}, {2, 0}, "leaves");
  int undone = 0;
  while (doc.undo()) {
    ++undone;
  }
  EXPECT_GE(undone, 1);
  EXPECT_LT(undone, 5);
}

/// A fake run folder: map.pcd with part and label fields, segmentation.json, scene_gt.json.
struct FakeRun {
  test::TempDir dir;
  FakeRun() {
    core::PointCloud map;
    for (int i = 0; i < 6; ++i) {
      map.points.emplace_back(0.1F * i, 0.0F, 0.0F);
      map.colors.push_back({200, 20, 20});
    }
    map.width = 6;
    map.fields.push_back({"part", {0, 0, 1, 2, -1, 2}});
    map.fields.push_back({"label", {4, 4, 4, 9, 0, 11}});
    io::writeCloud(dir / "map.pcd", map);
    io::writeJsonFile(
        dir / "segmentation.json",
        {{"parts",
          {{{"apple", 0}, {"entropy", 0.1}}, {{"apple", 0}, {"entropy", 0.9}}, {{"apple", -1}, {"entropy", 0.5}}}}});
    io::writeJsonFile(
        dir / "scene_gt.json",
        {{"instances",
          {{{"id", 4}, {"class", "apple"}}, {{"id", 9}, {"class", "leaf"}}, {{"id", 11}, {"class", "wire"}}}}});
  }
};

TEST(RunLabels, ThePointEstimateAndTheSimulatedGroundTruth) {
  FakeRun run;
  const core::ClassTable table = core::ClassTable::standard();
  const RunLabels estimate = pointEstimateLabels(run.dir.path(), table);
  ASSERT_EQ(estimate.labels.size(), 6U);
  EXPECT_EQ(estimate.labels.classes, (std::vector<std::uint16_t>{1, 1, 1, 5, 0, 5}));
  EXPECT_EQ(estimate.labels.instances, (std::vector<std::uint16_t>{1, 1, 1, 0, 0, 0}));
  EXPECT_FLOAT_EQ(estimate.labels.entropy[2], 0.9F);
  EXPECT_FLOAT_EQ(estimate.labels.entropy[4], 0.0F);
  EXPECT_EQ(estimate.map.field("part"), nullptr);
  const auto gt = simulatedGroundTruth(run.dir.path(), run.dir / "scene_gt.json", table);
  ASSERT_TRUE(gt.has_value());
  EXPECT_EQ(gt->classes, (std::vector<std::uint16_t>{1, 1, 1, 2, 5, 4}));
  EXPECT_EQ(gt->instances, (std::vector<std::uint16_t>{4, 4, 4, 0, 0, 0}));
}

TEST(RunLabels, BadRunsNameTheFile) {
  FakeRun run;
  const core::ClassTable table = core::ClassTable::standard();
  io::writeJsonFile(run.dir / "segmentation.json", {{"parts", {{{"apple", 0}}}}});  // too few parts
  try {
    (void)pointEstimateLabels(run.dir.path(), table);
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("map.pcd"), std::string::npos) << e.what();
  }
  std::filesystem::remove(run.dir / "segmentation.json");
  EXPECT_THROW((void)pointEstimateLabels(run.dir.path(), table), core::InputError);
  EXPECT_THROW((void)pointEstimateLabels(run.dir / "nowhere", table), core::InputError);
}

TEST(InstanceSpheres, FitsLabelledApplesAndWritesApplesJson) {
  core::PointCloud cloud;
  core::PointLabels labels;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.0005);
  const std::vector<std::pair<Eigen::Vector3d, double>> apples{{{0.8, 0.1, 0.3}, 0.04}, {{0.9, -0.2, 0.1}, 0.035}};
  for (std::size_t a = 0; a < apples.size(); ++a) {
    for (int k = 0; k < 400; ++k) {
      // The half facing the camera (−x), as a scan sees it.
      const double theta = std::uniform_real_distribution<double>(0.5 * std::numbers::pi, 1.5 * std::numbers::pi)(rng);
      const double z = std::uniform_real_distribution<double>(-0.9, 0.9)(rng);
      const Eigen::Vector3d dir(std::sqrt(1 - z * z) * std::cos(theta), std::sqrt(1 - z * z) * std::sin(theta), z);
      cloud.points.push_back((apples[a].first + (apples[a].second + noise(rng)) * dir).cast<float>());
      labels.classes.push_back(1);
      labels.instances.push_back(static_cast<std::uint16_t>(10 + a));
    }
  }
  for (int k = 0; k < 50; ++k) {  // leaves: stuff, never fitted
    cloud.points.emplace_back(0.5F, 0.01F * k, 0.0F);
    labels.classes.push_back(2);
    labels.instances.push_back(0);
  }
  const core::ClassTable table = core::ClassTable::standard();
  const auto spheres = fitInstanceSpheres(cloud, labels, table);
  ASSERT_EQ(spheres.size(), 2U);
  for (std::size_t a = 0; a < 2; ++a) {
    EXPECT_EQ(spheres[a].instance, 10 + a);
    EXPECT_LT((spheres[a].centre - apples[a].first).norm(), 0.002) << a;
    EXPECT_NEAR(spheres[a].radius, apples[a].second, 0.002) << a;
    EXPECT_LT(spheres[a].rms, 0.002);
  }
  const nlohmann::json j = applesJsonFromSpheres(spheres, table);
  ASSERT_EQ(j["apples"].size(), 2U);
  EXPECT_EQ(j["apples"][1]["id"], 11);
  EXPECT_EQ(j["frame"], "base");
  const auto ci = j["apples"][0]["radius_ci"].get<std::vector<double>>();
  EXPECT_LT(ci[0], spheres[0].radius);
  EXPECT_GT(ci[1], spheres[0].radius);
}

}  // namespace
}  // namespace pomeseg::annotation

namespace pomeseg::annotation {
namespace {

/// Points placed directly in NDC (worldToClip = identity) on a 100 x 100 viewport.
core::PointCloud ndcPoints(const std::vector<Eigen::Vector3f>& points) {
  core::PointCloud c;
  c.points = points;
  c.width = static_cast<std::uint32_t>(points.size());
  return c;
}

Eigen::Vector3f atPixel(float x, float y, float z = 0.0F) {
  return {x / 50.0F - 1.0F, 1.0F - y / 50.0F, z};
}

TEST(ScreenSelection, BrushBoxAndLassoPickWhatIsInside) {
  const core::PointCloud cloud = ndcPoints({atPixel(10, 10),
                                            atPixel(14, 10),
                                            atPixel(30, 30),
                                            atPixel(80, 20),
                                            atPixel(50, 90),
                                            {0.0F, 0.0F, 2.0F} /* beyond the far plane */,
                                            {std::nanf(""), 0.0F, 0.0F}});
  ScreenProjection p;
  p.width = 100;
  p.height = 100;
  SelectionShape brush;
  brush.path = {{10.0F, 10.0F}};
  brush.radius = 5.0F;
  EXPECT_EQ(selectOnScreen(cloud, p, brush), (std::vector<std::uint32_t>{0, 1}));
  brush.radius = 3.0F;
  EXPECT_EQ(selectOnScreen(cloud, p, brush), (std::vector<std::uint32_t>{0}));
  // A stroke: every point near the dragged path.
  brush.path = {{10.0F, 10.0F}, {80.0F, 20.0F}};
  EXPECT_EQ(selectOnScreen(cloud, p, brush), (std::vector<std::uint32_t>{0, 1, 3}));
  SelectionShape box;
  box.kind = SelectionShape::Kind::Box;
  box.path = {{0.0F, 0.0F}, {40.0F, 40.0F}};
  EXPECT_EQ(selectOnScreen(cloud, p, box), (std::vector<std::uint32_t>{0, 1, 2}));
  SelectionShape lasso;
  lasso.kind = SelectionShape::Kind::Lasso;
  lasso.path = {{20.0F, 20.0F}, {95.0F, 5.0F}, {95.0F, 99.0F}, {30.0F, 99.0F}};  // around points 2, 3 and 4
  EXPECT_EQ(selectOnScreen(cloud, p, lasso), (std::vector<std::uint32_t>{2, 3, 4}));
  EXPECT_TRUE(selectOnScreen(cloud, p, SelectionShape{}).empty()) << "an empty path selects nothing";
}

TEST(ScreenSelection, VisibleOnlySkipsPointsBehindTheSurface) {
  // Two points on the same pixel: one at the rendered depth, one behind it.
  const core::PointCloud cloud = ndcPoints({atPixel(40, 40, -0.2F), atPixel(40, 40, 0.6F), atPixel(70, 70, 0.6F)});
  ScreenProjection p;
  p.width = 100;
  p.height = 100;
  DepthImage depth;
  depth.width = 100;
  depth.height = 100;
  depth.depth.assign(100 * 100, 1.0F);
  depth.depth[static_cast<std::size_t>(100 - 1 - 40) * 100 + 40] = 0.5F * (-0.2F + 1.0F);  // row 0 at the bottom
  SelectionShape box;
  box.kind = SelectionShape::Kind::Box;
  box.path = {{0.0F, 0.0F}, {99.0F, 99.0F}};
  EXPECT_EQ(selectOnScreen(cloud, p, box, {}, &depth), (std::vector<std::uint32_t>{0, 2}));
  SelectionOptions through;
  through.visibleOnly = false;
  EXPECT_EQ(selectOnScreen(cloud, p, box, through, &depth), (std::vector<std::uint32_t>{0, 1, 2}));
}

}  // namespace
}  // namespace pomeseg::annotation
