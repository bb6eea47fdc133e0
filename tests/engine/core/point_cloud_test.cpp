#include "engine/core/point_cloud.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace pomeseg::core {
namespace {

PointCloud threePoints() {
  PointCloud cloud;
  cloud.points = {{0.F, 1.F, 2.F}, {-1.F, 5.F, 0.5F}, {3.F, -2.F, 1.F}};
  cloud.width = 3;
  return cloud;
}

TEST(PointCloud, BoundsCoverFinitePointsOnly) {
  PointCloud cloud = threePoints();
  cloud.points.push_back({std::numeric_limits<float>::quiet_NaN(), 0.F, 0.F});
  cloud.points.push_back({std::numeric_limits<float>::infinity(), 100.F, 100.F});
  cloud.width = 5;
  const Bounds b = cloud.bounds();
  ASSERT_FALSE(b.empty());
  EXPECT_EQ(b.min, Eigen::Vector3f(-1.F, -2.F, 0.5F));
  EXPECT_EQ(b.max, Eigen::Vector3f(3.F, 5.F, 2.F));
  EXPECT_EQ(b.centre(), Eigen::Vector3f(1.F, 1.5F, 1.25F));
  EXPECT_EQ(b.extent(), Eigen::Vector3f(4.F, 7.F, 1.5F));
}

TEST(PointCloud, EmptyCloudHasEmptyBounds) {
  const PointCloud cloud;
  EXPECT_TRUE(cloud.bounds().empty());
  EXPECT_EQ(cloud.bounds().extent(), Eigen::Vector3f::Zero());
  EXPECT_TRUE(cloud.valid());
}

TEST(PointCloud, ValidityChecksChannelSizes) {
  PointCloud cloud = threePoints();
  EXPECT_TRUE(cloud.valid());
  cloud.colors.assign(2, Rgb8{1, 2, 3});
  EXPECT_FALSE(cloud.valid());
  cloud.colors.assign(3, Rgb8{1, 2, 3});
  EXPECT_TRUE(cloud.valid());
  cloud.fields.push_back({"label", {1.F, 2.F}});
  EXPECT_FALSE(cloud.valid());
  cloud.fields.back().values.push_back(3.F);
  EXPECT_TRUE(cloud.valid());
  cloud.width = 4;  // width * height must equal the point count
  EXPECT_FALSE(cloud.valid());
}

TEST(PointCloud, FieldLookupByName) {
  PointCloud cloud = threePoints();
  cloud.fields.push_back({"intensity", {0.1F, 0.2F, 0.3F}});
  ASSERT_NE(cloud.field("intensity"), nullptr);
  EXPECT_FLOAT_EQ(cloud.field("intensity")->values[1], 0.2F);
  EXPECT_EQ(cloud.field("label"), nullptr);
}

}  // namespace
}  // namespace pomeseg::core
