// VCCS supervoxels on a real labelled scene and on bad input.
#include "engine/perception/supervoxels.h"

#include "engine/core/error.h"
#include "engine/perception/voxel_map.h"
#include "tests/engine/perception/perception_test_data.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

namespace pomeseg::perception {
namespace {

TEST(Supervoxels, PartsOfARealSceneRespectObjectBoundaries) {
  // mOSD test55: 16 objects on a table, per-point labels (object = label / 10 - 1 for label >= 20).
  const core::PointCloud cloud = io::readCloud(pomeseg::test::testData("pcl-data/mOSD/test55.pcd")).cloud;
  SupervoxelOptions options;
  options.voxelResolution = 0.008;
  options.seedResolution = 0.05;
  const PartSet set = extractSupervoxels(cloud, options);
  ASSERT_GT(set.parts.size(), 50U);
  ASSERT_EQ(set.pointPart.size(), cloud.size());
  const auto& labels = cloud.field("label")->values;
  std::vector<double> purity;
  std::size_t assigned = 0;
  for (const Part& part : set.parts) {
    std::map<int, std::size_t> votes;
    for (const std::uint32_t i : part.points) {
      const int l = static_cast<int>(labels[i]);
      ++votes[l >= 20 ? l / 10 : 0];  // an object, or the table/background
      EXPECT_EQ(set.pointPart[i], static_cast<std::int32_t>(part.id));
    }
    std::size_t best = 0;
    for (const auto& [label, n] : votes) {
      best = std::max(best, n);
    }
    purity.push_back(static_cast<double>(best) / static_cast<double>(part.points.size()));
    assigned += part.points.size();
    EXPECT_NEAR(part.normal.norm(), 1.F, 1e-4F);
    EXPECT_TRUE(part.centroid.allFinite());
  }
  std::sort(purity.begin(), purity.end());
  EXPECT_GT(purity[purity.size() / 2], 0.95) << "median part purity";
  EXPECT_GT(static_cast<double>(assigned) / static_cast<double>(cloud.size()), 0.9);
  // Adjacency: unique, ordered pairs of nearby parts.
  std::set<std::pair<std::uint32_t, std::uint32_t>> unique(set.adjacency.begin(), set.adjacency.end());
  EXPECT_EQ(unique.size(), set.adjacency.size());
  ASSERT_FALSE(set.adjacency.empty());
  for (const auto& [a, b] : set.adjacency) {
    EXPECT_LT(a, b);
    EXPECT_LT((set.parts[a].centroid - set.parts[b].centroid).norm(), 4.0F * options.seedResolution);
  }
}

TEST(Supervoxels, FinerSeedsGiveMoreParts) {
  const core::PointCloud cloud =
      voxelDownsample(io::readCloud(pomeseg::test::testData("pcl-data/mOSD/test55.pcd")).cloud, 0.004);
  SupervoxelOptions coarse;
  coarse.voxelResolution = 0.006;
  coarse.seedResolution = 0.08;
  SupervoxelOptions fine = coarse;
  fine.seedResolution = 0.03;
  EXPECT_GT(extractSupervoxels(cloud, fine).parts.size(), 2 * extractSupervoxels(cloud, coarse).parts.size());
}

TEST(Supervoxels, EmptyCloudsAndBadResolutions) {
  EXPECT_TRUE(extractSupervoxels(core::PointCloud{}, {}).parts.empty());
  SupervoxelOptions bad;
  bad.voxelResolution = 0.0;
  EXPECT_THROW((void)extractSupervoxels(core::PointCloud{}, bad), core::InputError);
  bad.voxelResolution = 0.01;
  bad.seedResolution = 0.005;
  EXPECT_THROW((void)extractSupervoxels(core::PointCloud{}, bad), core::InputError);
  core::PointCloud noColour;
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) {
      noColour.points.emplace_back(0.005F * i, 0.005F * j, 0.F);
    }
  }
  noColour.width = static_cast<std::uint32_t>(noColour.points.size());
  const PartSet set = extractSupervoxels(noColour, {});
  EXPECT_FALSE(set.parts.empty());
}

}  // namespace
}  // namespace pomeseg::perception
