// Annotation tools: supervoxel and connected-region fill, the review queue, splitting an
// instance, picking a point on screen, and annotation projects (round trip, bad files).
#include "engine/annotation/instance_split.h"
#include "engine/annotation/label_document.h"
#include "engine/annotation/label_project.h"
#include "engine/annotation/region_fill.h"
#include "engine/annotation/review.h"
#include "engine/annotation/run_labels.h"
#include "engine/annotation/screen_selection.h"
#include "engine/core/error.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/json_file.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>

namespace pomeseg::annotation {
namespace {

/// Points on the surface of a sphere (a 3 mm-ish spacing for 2000 points on r = 4 cm).
void addSphere(core::PointCloud& cloud, const Eigen::Vector3f& centre, float radius, int n, std::mt19937& rng) {
  std::normal_distribution<float> g(0.0F, 1.0F);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f d = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
    cloud.points.push_back(centre + radius * d);
    cloud.colors.push_back({200, 30, 30});
  }
}

core::PointCloud twoApples(std::mt19937& rng, float gap) {
  core::PointCloud cloud;
  addSphere(cloud, {0.0F, 0.0F, 0.0F}, 0.04F, 2000, rng);
  addSphere(cloud, {0.08F + gap, 0.0F, 0.0F}, 0.04F, 2000, rng);
  return cloud;
}

TEST(RegionFill, GrowsOverConnectedPointsAndStopsAtGapsAndOtherLabels) {
  std::mt19937 rng(3);
  core::PointCloud cloud = twoApples(rng, 0.03F);  // 3 cm apart: two regions
  cloud.points.push_back({std::numeric_limits<float>::quiet_NaN(), 0.0F, 0.0F});
  cloud.colors.push_back({0, 0, 0});
  const RegionFiller filler(cloud);
  core::PointLabels labels = core::PointLabels::unlabelled(cloud.size());
  RegionFillOptions options;
  options.radius = 0.012F;
  const auto first = filler.fill(5, labels, options);
  EXPECT_EQ(first.size(), 2000U);
  EXPECT_TRUE(std::is_sorted(first.begin(), first.end()));
  EXPECT_LT(first.back(), 2000U);
  // The same label only: labelling the first apple's upper half stops the fill at the boundary.
  for (std::uint32_t i = 0; i < 2000; ++i) {
    if (cloud.points[i].z() > 0.0F) {
      labels.classes[i] = 1;
    }
  }
  const auto lower = filler.fill(std::uint32_t{0} + (cloud.points[0].z() > 0.0F ? 1U : 0U), labels, options);
  for (const std::uint32_t i : lower) {
    EXPECT_EQ(labels.classes[i], labels.classes[lower.front()]);
  }
  EXPECT_LT(lower.size(), 2000U);
  options.sameLabel = false;
  EXPECT_EQ(filler.fill(5, labels, options).size(), 2000U);
  // A touching pair is one region.
  const core::PointCloud touching = twoApples(rng, 0.0F);
  EXPECT_EQ(RegionFiller(touching).fill(0, core::PointLabels::unlabelled(touching.size()), options).size(), 4000U);
  // Bad seeds: out of range, not finite.
  EXPECT_TRUE(filler.fill(99999, labels, options).empty());
  EXPECT_TRUE(filler.fill(static_cast<std::uint32_t>(cloud.size() - 1), labels, options).empty());
  options.maxPoints = 100;
  EXPECT_LT(filler.fill(5, labels, options).size(), 200U);
}

TEST(RegionFill, SupervoxelsOfARealAppleAndPartRegions) {
  const io::LoadedCloud apple = io::readCloud(test::testData("uw-apple/apple.pcd"));
  EXPECT_FALSE(partsField(apple.cloud).has_value());
  const std::vector<std::int32_t> parts = supervoxelsOf(apple.cloud);
  ASSERT_EQ(parts.size(), apple.cloud.size());
  const std::int32_t top = *std::max_element(parts.begin(), parts.end());
  EXPECT_GE(top, 2) << "several supervoxels on one apple";
  std::uint32_t seed = 0;
  while (parts[seed] < 0) {
    ++seed;
  }
  const auto region = partRegion(parts, seed);
  EXPECT_GT(region.size(), 1U);
  EXPECT_LT(region.size(), apple.cloud.size());
  for (const std::uint32_t i : region) {
    EXPECT_EQ(parts[i], parts[seed]);
  }
  EXPECT_EQ(std::count(parts.begin(), parts.end(), parts[seed]), static_cast<long>(region.size()));
  // A point in no part is its own region; an out-of-range seed none.
  EXPECT_EQ(partRegion({-1, 0, 0}, 0), std::vector<std::uint32_t>{0});
  EXPECT_TRUE(partRegion({0, 0}, 7).empty());
  // A run map's part field.
  core::PointCloud map;
  map.points.assign(3, Eigen::Vector3f::Zero());
  map.fields.push_back({"part", {2.0F, -1.0F, std::numeric_limits<float>::quiet_NaN()}});
  EXPECT_EQ(partsField(map), (std::vector<std::int32_t>{2, -1, -1}));
}

TEST(Review, ObjectsAndPartsComeHighestEntropyFirst) {
  core::PointCloud cloud;
  for (int i = 0; i < 12; ++i) {
    cloud.points.emplace_back(static_cast<float>(i), 0.0F, 0.0F);
  }
  // Parts 0..3 of 3 points each; parts 0, 1 are apple 0 (instance 1), part 2 apple 1, part 3 background.
  std::vector<std::int32_t> pointPart;
  for (int i = 0; i < 12; ++i) {
    pointPart.push_back(i / 3);
  }
  const core::PointLabels suggestions =
      labelsFromParts(pointPart, {0, 0, 1, -1}, {0.1F, 0.3F, 0.9F, 0.5F}, core::ClassTable::standard());
  EXPECT_EQ(suggestions.instances[0], 1);
  EXPECT_EQ(suggestions.instances[7], 2);
  EXPECT_EQ(suggestions.classes[10], 5);  // background
  const auto objects = reviewObjects(cloud, suggestions);
  ASSERT_EQ(objects.size(), 2U);
  EXPECT_EQ(objects[0].id, 2);
  EXPECT_NEAR(objects[0].entropy, 0.9, 1e-6);
  EXPECT_EQ(objects[1].id, 1);
  EXPECT_NEAR(objects[1].entropy, 0.2, 1e-6);  // mean over its 6 points
  EXPECT_EQ(objects[1].points.size(), 6U);
  EXPECT_EQ(objects[1].classId, 1);
  EXPECT_NEAR(objects[1].centroid.x(), 2.5F, 1e-5);
  const auto parts = reviewParts(cloud, suggestions, pointPart, 0.2);
  ASSERT_EQ(parts.size(), 3U);  // part 0 (0.1 bits) is below the threshold
  EXPECT_EQ(parts[0].id, 2);
  EXPECT_EQ(parts[1].id, 3);
  EXPECT_EQ(parts[2].id, 1);
  EXPECT_EQ(parts[1].classId, 5);
  // Nothing suggested: nothing to review.
  EXPECT_TRUE(reviewObjects(cloud, core::PointLabels::unlabelled(12)).empty());
}

TEST(InstanceSplit, TwoApplesLabelledAsOneComeApart) {
  std::mt19937 rng(5);
  std::vector<std::uint32_t> all(4000);
  for (std::uint32_t i = 0; i < all.size(); ++i) {
    all[i] = i;
  }
  // 5 mm apart: exactly the second apple's points (the first point's side stays).
  const auto apart = splitInTwo(twoApples(rng, 0.005F), all);
  ASSERT_EQ(apart.size(), 2000U);
  EXPECT_EQ(apart.front(), 2000U);
  EXPECT_EQ(apart.back(), 3999U);
  // Touching: the boundary is the contact plane up to sampling (x is uniform on a sphere, so
  // a 1 mm shift moves ~25 of 2000 points).
  const core::PointCloud cloud = twoApples(rng, 0.0F);
  const auto other = splitInTwo(cloud, all);
  const auto second = std::count_if(other.begin(), other.end(), [](std::uint32_t i) { return i >= 2000; });
  EXPECT_GE(second, 1950);
  EXPECT_LE(static_cast<long>(other.size()) - second, 50);
  EXPECT_TRUE(splitInTwo(cloud, {7}).empty());
  core::PointCloud same;
  same.points.assign(5, Eigen::Vector3f(1.0F, 2.0F, 3.0F));
  EXPECT_TRUE(splitInTwo(same, {0, 1, 2, 3, 4}).empty());
}

TEST(ScreenPick, NearestProjectedPointWinsAndEmptySpaceFindsNothing) {
  core::PointCloud cloud;
  cloud.points = {{0.0F, 0.0F, 0.0F}, {0.1F, 0.0F, 0.0F}, {0.0F, 0.0F, -0.5F}};
  ScreenProjection projection;  // identity: x, y in [-1, 1] across a 200 x 200 viewport
  projection.width = 200;
  projection.height = 200;
  SelectionOptions options;
  options.visibleOnly = false;
  EXPECT_EQ(pointAtScreen(cloud, projection, {101.0F, 100.0F}, 5.0F, options), 0U);
  EXPECT_EQ(pointAtScreen(cloud, projection, {109.0F, 101.0F}, 5.0F, options), 1U);
  EXPECT_FALSE(pointAtScreen(cloud, projection, {30.0F, 30.0F}, 5.0F, options).has_value());
}

LabelProject sampleProject() {
  LabelProject project;
  for (int i = 0; i < 50; ++i) {
    project.cloud.points.emplace_back(0.01F * static_cast<float>(i), 0.0F, 0.5F);
    project.cloud.colors.push_back({static_cast<std::uint8_t>(i), 10, 20});
  }
  project.cloud.fields.push_back({"part", std::vector<float>(50, 3.0F)});
  project.labels = core::PointLabels::unlabelled(50);
  project.labels.classes[4] = 1;
  project.labels.instances[4] = 9;
  project.labels.classes[7] = 2;
  project.classes.entries.push_back({6, "stem", {10, 200, 10}, false});
  project.labels.classes[8] = 6;
  core::PointLabels suggestions = core::PointLabels::unlabelled(50);
  suggestions.classes.assign(50, 5);
  suggestions.classes[1] = 1;
  suggestions.instances[1] = 2;
  suggestions.entropy.assign(50, 0.25F);
  suggestions.entropy[1] = 0.75F;
  project.suggestions = suggestions;
  project.source = "run trellis-demo seed 2";
  project.currentClass = 6;
  project.currentInstance = 3;
  return project;
}

TEST(LabelProject, RoundTripsEverything) {
  const test::TempDir dir;
  const LabelProject project = sampleProject();
  writeLabelProject(dir / "work.pomeseg", project);
  EXPECT_TRUE(std::filesystem::exists(dir / "work.cloud.1.pcd"));
  EXPECT_TRUE(std::filesystem::exists(dir / "work.suggestions.1.label"));
  const LabelProject back = readLabelProject(dir / "work.pomeseg");
  EXPECT_EQ(back.labels, project.labels);
  ASSERT_TRUE(back.suggestions.has_value());
  EXPECT_EQ(*back.suggestions, *project.suggestions);
  EXPECT_EQ(back.cloud.points, project.cloud.points);
  EXPECT_EQ(back.cloud.colors, project.cloud.colors);
  ASSERT_NE(back.cloud.field("part"), nullptr);
  EXPECT_EQ(back.cloud.field("part")->values, project.cloud.field("part")->values);
  ASSERT_NE(back.classes.find(std::uint16_t{6}), nullptr);
  EXPECT_EQ(back.classes.find(std::uint16_t{6})->name, "stem");
  EXPECT_EQ(back.source, project.source);
  EXPECT_EQ(back.currentClass, 6);
  EXPECT_EQ(back.currentInstance, 3);
  // Without suggestions.
  LabelProject plain = project;
  plain.suggestions.reset();
  writeLabelProject(dir / "plain.pomeseg", plain);
  EXPECT_FALSE(readLabelProject(dir / "plain.pomeseg").suggestions.has_value());
}

TEST(LabelProject, BadFilesGiveOneClearErrorAndASaveNeverLosesThePreviousProject) {
  const test::TempDir dir;
  const LabelProject project = sampleProject();
  writeLabelProject(dir / "p.pomeseg", project);
  const auto expectError = [&](const std::string& needle) {
    try {
      (void)readLabelProject(dir / "p.pomeseg");
      ADD_FAILURE() << "no error; expected " << needle;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const std::string good = test::readFile(dir / "p.pomeseg");
  // Labels that do not fit the class table are refused before anything is written.
  LabelProject bad = project;
  bad.labels.classes[0] = 77;
  EXPECT_THROW(writeLabelProject(dir / "p.pomeseg", bad), core::InputError);
  EXPECT_EQ(test::readFile(dir / "p.pomeseg"), good);
  EXPECT_NO_THROW((void)readLabelProject(dir / "p.pomeseg"));
  // Malformed, truncated, wrong format, newer version, missing data file, count mismatch.
  test::writeFile(dir / "p.pomeseg", "{\"format\": \"pomeseg-label-project\", \"vers");
  expectError("not valid JSON");
  test::writeFile(dir / "p.pomeseg", "{\"format\": \"something-else\"}");
  expectError("not a pomeseg label project");
  test::writeFile(dir / "p.pomeseg", "{\"format\": 7}");  // found by folder_fuzzer: nlohmann's own error escaped
  expectError("not a pomeseg label project");
  nlohmann::json numbers = nlohmann::json::parse(good);
  numbers["version"] = 1.5;  // and a version or a count that is not an integer (4.2e52 overflowed an int)
  test::writeFile(dir / "p.pomeseg", numbers.dump());
  expectError("version must be an integer");
  numbers = nlohmann::json::parse(good);
  numbers["points"] = 4.2e52;
  test::writeFile(dir / "p.pomeseg", numbers.dump());
  expectError("points must be an integer");
  nlohmann::json j = nlohmann::json::parse(good);
  j["version"] = 99;
  test::writeFile(dir / "p.pomeseg", j.dump());
  expectError("newer pomeseg");
  j = nlohmann::json::parse(good);
  j["points"] = 51;
  test::writeFile(dir / "p.pomeseg", j.dump());
  expectError("the project says 51");
  j = nlohmann::json::parse(good);
  j["classes"] = nlohmann::json::array({{{"id", 1}, {"name", "apple"}, {"color", {1, 2, 3}}}});
  test::writeFile(dir / "p.pomeseg", j.dump());
  expectError("0");  // no class 0 in the table
  test::writeFile(dir / "p.pomeseg", good);
  std::filesystem::remove(dir / "p.suggestions.1.label");
  expectError("p.suggestions.1.label");
  writeLabelProject(dir / "p.pomeseg", project);                          // generation 2
  test::writeFile(dir / "p.suggestions.2.label", std::string(12, '\0'));  // truncated
  expectError("p.suggestions.2.label");
  std::filesystem::remove(dir / "p.cloud.2.pcd");
  expectError("p.cloud.2.pcd");
}

TEST(LabelProject, EachSaveWritesNewDataFilesAndRemovesThePreviousOnesAfterItsJson) {
  const test::TempDir dir;
  LabelProject project = sampleProject();
  writeLabelProject(dir / "p.pomeseg", project);
  project.labels.classes[3] = 6;
  writeLabelProject(dir / "p.pomeseg", project);
  const auto j = nlohmann::json::parse(test::readFile(dir / "p.pomeseg"));
  EXPECT_EQ(j["generation"], 2);
  EXPECT_EQ(j["cloud"], "p.cloud.2.pcd");
  EXPECT_EQ(j["suggestions"], "p.suggestions.2.label");
  EXPECT_FALSE(std::filesystem::exists(dir / "p.cloud.1.pcd"));
  EXPECT_FALSE(std::filesystem::exists(dir / "p.suggestions.1.label"));
  EXPECT_EQ(readLabelProject(dir / "p.pomeseg").labels.classes[3], 6);
  // A save killed before its JSON left generation 3's files: the next save skips the name, and removes them.
  test::writeFile(dir / "p.cloud.3.pcd", "torn");
  test::writeFile(dir / "other.cloud.3.pcd", "another project's");
  writeLabelProject(dir / "p.pomeseg", project);
  EXPECT_EQ(nlohmann::json::parse(test::readFile(dir / "p.pomeseg"))["cloud"], "p.cloud.4.pcd");
  EXPECT_FALSE(std::filesystem::exists(dir / "p.cloud.3.pcd"));
  EXPECT_TRUE(std::filesystem::exists(dir / "other.cloud.3.pcd"));
  // A project saved before generations (NAME.cloud.pcd, no "generation") still opens, and its next save replaces it.
  std::filesystem::rename(dir / "p.cloud.4.pcd", dir / "p.cloud.pcd");
  std::filesystem::rename(dir / "p.suggestions.4.label", dir / "p.suggestions.label");
  nlohmann::json old = nlohmann::json::parse(test::readFile(dir / "p.pomeseg"));
  old.erase("generation");
  old["cloud"] = "p.cloud.pcd";
  old["suggestions"] = "p.suggestions.label";
  test::writeFile(dir / "p.pomeseg", old.dump());
  EXPECT_EQ(readLabelProject(dir / "p.pomeseg").labels.classes[3], 6);
  writeLabelProject(dir / "p.pomeseg", project);
  EXPECT_FALSE(std::filesystem::exists(dir / "p.cloud.pcd"));
  EXPECT_FALSE(std::filesystem::exists(dir / "p.suggestions.label"));
  EXPECT_EQ(readLabelProject(dir / "p.pomeseg").labels, project.labels);
}

TEST(LabelProject, ItsDataFilesMustLieBesideIt) {
  const test::TempDir dir;
  std::filesystem::create_directories(dir / "project");
  writeLabelProject(dir / "project" / "p.pomeseg", sampleProject());
  const nlohmann::json good = nlohmann::json::parse(test::readFile(dir / "project" / "p.pomeseg"));
  // Someone else's project naming files elsewhere: refused before anything is read.
  std::filesystem::copy_file(dir / "project" / "p.cloud.1.pcd", dir / "outside.pcd");
  for (const std::string name : {"../outside.pcd", "/etc/passwd", "sub/p.cloud.1.pcd", "..", ""}) {
    nlohmann::json j = good;
    j["cloud"] = name;
    test::writeFile(dir / "project" / "p.pomeseg", j.dump());
    try {
      (void)readLabelProject(dir / "project" / "p.pomeseg");
      ADD_FAILURE() << "accepted '" << name << "'";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("not a file beside the project"), std::string::npos) << e.what();
    }
  }
  // A link beside it that leads out of the folder.
  std::filesystem::create_symlink(dir / "outside.pcd", dir / "project" / "link.pcd");
  nlohmann::json j = good;
  j["suggestions"] = "link.pcd";
  test::writeFile(dir / "project" / "p.pomeseg", j.dump());
  try {
    (void)readLabelProject(dir / "project" / "p.pomeseg");
    ADD_FAILURE() << "followed the link";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the project's folder"), std::string::npos) << e.what();
  }
  // A link that stays in the folder is fine.
  std::filesystem::create_symlink("p.cloud.1.pcd", dir / "project" / "inside.pcd");
  j = good;
  j["cloud"] = "inside.pcd";
  test::writeFile(dir / "project" / "p.pomeseg", j.dump());
  EXPECT_NO_THROW((void)readLabelProject(dir / "project" / "p.pomeseg"));
}

}  // namespace
}  // namespace pomeseg::annotation

namespace pomeseg::annotation {
namespace {

TEST(LabelDocumentPoints, UndoAndRedoNameTheirPointsAndFreeIdsSkipUsedOnes) {
  core::PointLabels labels = core::PointLabels::unlabelled(10);
  labels.instances[0] = 1;
  labels.instances[1] = 3;
  LabelDocument doc(labels);
  EXPECT_TRUE(doc.undoPoints().empty());
  EXPECT_EQ(doc.newInstanceIds(3), (std::vector<std::uint16_t>{2, 4, 5}));
  EXPECT_EQ(doc.newInstanceId(), 2);
  ASSERT_EQ(doc.apply({4, 7, 9}, {1, 2}, "a"), 3U);
  EXPECT_EQ(doc.undoPoints(), (std::vector<std::uint32_t>{4, 7, 9}));
  EXPECT_TRUE(doc.redoPoints().empty());
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.redoPoints(), (std::vector<std::uint32_t>{4, 7, 9}));
  EXPECT_TRUE(doc.undoPoints().empty());
}

}  // namespace
}  // namespace pomeseg::annotation
