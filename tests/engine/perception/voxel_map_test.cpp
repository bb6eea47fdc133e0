#include "engine/perception/voxel_map.h"

#include "engine/core/error.h"
#include "tests/support/eigen_matchers.h"

#include <gtest/gtest.h>

namespace pomeseg::perception {
namespace {

core::PointCloud labelled(std::vector<Eigen::Vector3f> points, std::vector<float> labels) {
  core::PointCloud c;
  c.points = std::move(points);
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    c.colors.push_back({static_cast<std::uint8_t>(10 * i), 0, 0});
  }
  c.fields.push_back({"label", std::move(labels)});
  c.width = static_cast<std::uint32_t>(c.points.size());
  return c;
}

TEST(VoxelMapTest, OnePointPerVoxelWithCentroidMeanColourAndMajorityLabel) {
  VoxelMap map(0.01);
  map.add(labelled({{0.001F, 0.001F, 0.001F}, {0.003F, 0.001F, 0.001F}, {0.005F, 0.001F, 0.001F}, {0.5F, 0.5F, 0.5F}},
                   {4, 9, 9, 2}));
  const core::PointCloud out = map.toCloud();
  ASSERT_EQ(out.size(), 2U);
  EXPECT_APPROX(out.points[0], Eigen::Vector3f(0.003F, 0.001F, 0.001F));
  EXPECT_EQ(out.colors[0].r, 10);                       // mean of 0, 10, 20
  EXPECT_FLOAT_EQ(out.field("label")->values[0], 9.F);  // the majority, never an average (7.33)
  EXPECT_FLOAT_EQ(out.field("label")->values[1], 2.F);
  EXPECT_EQ(out.field("view"), nullptr);
}

TEST(VoxelMapTest, AccumulatingTheSameCloudTwiceDoesNotGrow) {
  VoxelMap map(0.005);
  const auto cloud = labelled({{0, 0, 0}, {0.1F, 0, 0}, {0, 0.1F, 0}}, {1, 2, 3});
  map.add(cloud);
  map.add(cloud);
  EXPECT_EQ(map.voxelCount(), 3U);
}

TEST(VoxelMapTest, SkipsNonFiniteAndRejectsBadSizes) {
  VoxelMap map(0.01);
  map.add(labelled({{NAN, 0, 0}, {0, 0, 0}}, {1, 1}));
  EXPECT_EQ(map.voxelCount(), 1U);
  EXPECT_THROW(VoxelMap(0.0), core::InputError);
  EXPECT_THROW(VoxelMap(-1.0), core::InputError);
  EXPECT_TRUE(voxelDownsample(core::PointCloud{}, 0.01).empty());
}

}  // namespace
}  // namespace pomeseg::perception
