// Outlier removal and the HSV colour filter, on synthetic, real and simulated data.
#include "engine/core/random.h"
#include "engine/perception/back_projection.h"
#include "engine/perception/color_filter.h"
#include "engine/perception/outlier_filter.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/sr300_simulator.h"
#include "engine/sim/trellis_generator.h"
#include "tests/engine/perception/perception_test_data.h"

#include <gtest/gtest.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_types.h>

#include <set>

namespace pomeseg::perception {
namespace {

TEST(StatisticalOutliers, RemovesIsolatedPointsFromAPlane) {
  core::PointCloud c;
  core::Rng rng(3);
  for (int i = 0; i < 4000; ++i) {
    c.points.emplace_back(static_cast<float>(rng.uniform(0, 0.5)), static_cast<float>(rng.uniform(0, 0.5)), 0.F);
  }
  for (int i = 0; i < 40; ++i) {  // a sparse halo well off the plane
    c.points.emplace_back(static_cast<float>(rng.uniform(0, 0.5)), static_cast<float>(rng.uniform(0, 0.5)),
                          static_cast<float>(rng.uniform(0.1, 0.3)));
  }
  c.width = static_cast<std::uint32_t>(c.points.size());
  const auto kept = statisticalOutlierIndices(c, {});
  const std::set<std::size_t> keptSet(kept.begin(), kept.end());
  int haloKept = 0;
  for (std::size_t i = 4000; i < c.size(); ++i) {
    haloKept += keptSet.count(i) != 0 ? 1 : 0;
  }
  EXPECT_EQ(haloKept, 0);
  EXPECT_GT(kept.size(), 3800U);
}

TEST(StatisticalOutliers, MatchesPclsFilterOnARealScene) {
  const core::PointCloud cloud = io::readCloud(pomeseg::test::testData("pcl-data/mOSD/test55.pcd")).cloud;
  OutlierOptions options;
  options.neighbours = 20;
  options.stddevFactor = 1.0;
  const auto ours = statisticalOutlierIndices(cloud, options);
  auto pcl = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : cloud.points) {
    pcl::PointXYZ q;
    q.getVector3fMap() = p;
    pcl->push_back(q);
  }
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(pcl);
  sor.setMeanK(20);
  sor.setStddevMulThresh(1.0);
  pcl::Indices theirs;
  sor.filter(theirs);
  EXPECT_LT(ours.size(), cloud.size()) << "a real stereo cloud has outliers";
  // Same statistic: the kept sets agree except for ties in the neighbour distances.
  const std::set<std::size_t> a(ours.begin(), ours.end());
  std::size_t common = 0;
  for (const int i : theirs) {
    common += a.count(static_cast<std::size_t>(i));
  }
  EXPECT_GT(static_cast<double>(common) / static_cast<double>(theirs.size()), 0.999);
  EXPECT_NEAR(static_cast<double>(ours.size()), static_cast<double>(theirs.size()),
              0.001 * static_cast<double>(theirs.size()));
}

TEST(StatisticalOutliers, DisabledOrTinyCloudsKeepEverything) {
  core::PointCloud c;
  c.points = {{0, 0, 0}, {1, 1, 1}};
  c.width = 2;
  EXPECT_EQ(statisticalOutlierIndices(c, {}).size(), 2U);
  OutlierOptions off;
  off.enabled = false;
  EXPECT_EQ(statisticalOutlierIndices(io::readCloud(pomeseg::test::testData("uw-apple/apple.pcd")).cloud, off).size(),
            3161U);
}

TEST(HsvColours, ConversionAndHueWrapAround) {
  const auto red = rgbToHsv({255, 0, 0});
  EXPECT_NEAR(red.x(), 0.F, 1e-6F);
  EXPECT_NEAR(red.y(), 1.F, 1e-6F);
  EXPECT_NEAR(red.z(), 1.F, 1e-6F);
  EXPECT_NEAR(rgbToHsv({0, 255, 0}).x(), 1.F / 3.F, 1e-6F);
  EXPECT_NEAR(rgbToHsv({0, 0, 255}).x(), 2.F / 3.F, 1e-6F);
  EXPECT_NEAR(rgbToHsv({255, 0, 64}).x(), 0.958F, 1e-3F);  // magenta-red: just below 1
  EXPECT_FLOAT_EQ(rgbToHsv({90, 90, 90}).y(), 0.F);
  const Eigen::Vector3f ones(1, 1, 1);
  // Hue 0.98 and 0.02 are 0.04 apart around the circle, not 0.96.
  EXPECT_NEAR(hsvDistance({0.98F, 0.5F, 0.5F}, {0.02F, 0.5F, 0.5F}, ones), 0.04F, 1e-6F);
  EXPECT_NEAR(hsvDistance({0.2F, 0.5F, 0.5F}, {0.2F, 0.8F, 0.1F}, ones), 0.5F, 1e-6F);
}

TEST(HsvColours, PresetsExistAndUnknownNamesDoNot) {
  for (const auto& name : colorFilterPresetNames()) {
    EXPECT_TRUE(colorFilterPreset(name).has_value()) << name;
  }
  EXPECT_FALSE(colorFilterPreset("purple").has_value());
}

TEST(ColourFilter, KeepsARealRedApple) {
  const core::PointCloud apple = io::readCloud(pomeseg::test::testData("uw-apple/apple.pcd")).cloud;
  const auto kept = colorFilterIndices(apple, *colorFilterPreset("red"));
  EXPECT_GT(static_cast<double>(kept.size()) / static_cast<double>(apple.size()), 0.7);
  // Green leaves-like colours are rejected by the red filter.
  core::PointCloud leaf;
  leaf.points.assign(10, Eigen::Vector3f::Zero());
  leaf.colors.assign(10, core::Rgb8{70, 130, 55});
  leaf.width = 10;
  EXPECT_TRUE(colorFilterIndices(leaf, *colorFilterPreset("red")).empty());
}

TEST(ColourFilter, SeparatesSimulatedApplesFromLeaves) {
  // A simulated trellis view with ground-truth labels: the "apples" preset keeps most apple
  // points and drops most leaf points.
  const auto scene = std::make_shared<const sim::Scene>(
      sim::generateScene(sim::loadPreset("trellis-demo", pomeseg::test::datasets()), 2));
  const sim::Sr300Simulator sensor(scene, core::sr300Intrinsics());
  const core::Pose camera =
      core::lookAt(Eigen::Vector3d(0.37, 0.0, 0.35), Eigen::Vector3d(1.0, 0.0, 0.35), Eigen::Vector3d::UnitZ());
  const sim::RenderedFrame f = sensor.render(camera, 1);
  const core::PointCloud cloud = backProject(f.depth, &f.color, sensor.intrinsics(), camera, &f.labels);
  const auto kept = colorFilterIndices(cloud, *colorFilterPreset("apples"));
  const std::set<std::size_t> keptSet(kept.begin(), kept.end());
  const auto& labels = cloud.field("label")->values;
  std::size_t apples = 0;
  std::size_t applesKept = 0;
  std::size_t leaves = 0;
  std::size_t leavesKept = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto* object = scene->objectByInstance(static_cast<std::uint16_t>(labels[i]));
    if (object == nullptr) {
      continue;
    }
    const bool k = keptSet.count(i) != 0;
    if (object->cls == sim::ObjectClass::Apple) {
      ++apples;
      applesKept += k ? 1 : 0;
    } else if (object->cls == sim::ObjectClass::Leaf) {
      ++leaves;
      leavesKept += k ? 1 : 0;
    }
  }
  ASSERT_GT(apples, 1000U);
  ASSERT_GT(leaves, 10000U);
  EXPECT_GT(static_cast<double>(applesKept) / apples, 0.8) << applesKept << " of " << apples << " apple points kept";
  EXPECT_LT(static_cast<double>(leavesKept) / leaves, 0.1) << leavesKept << " of " << leaves << " leaf points kept";
}

TEST(ColourFilter, CloudsWithoutColourPassThrough) {
  core::PointCloud c;
  c.points.assign(5, Eigen::Vector3f::Zero());
  c.width = 5;
  EXPECT_EQ(colorFilterIndices(c, *colorFilterPreset("red")).size(), 5U);
}

TEST(RangeAndBoxCrop, SelectAlongTheOpticalAxisAndInsideABox) {
  core::PointCloud c;
  c.points = {{0.1F, 0, 0}, {0.5F, 0, 0}, {1.2F, 0, 0}, {0.5F, 0.4F, 0.1F}};
  c.width = 4;
  const core::Pose camera = core::lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  EXPECT_EQ(rangeCropIndices(c, camera, 0.2, 1.0), (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(boxCropIndices(c, Eigen::Vector3f(0.3F, -0.1F, -0.1F), Eigen::Vector3f(1.5F, 0.1F, 0.1F)),
            (std::vector<std::size_t>{1, 2}));
}

}  // namespace
}  // namespace pomeseg::perception
