#include "engine/perception/back_projection.h"

#include "engine/core/error.h"
#include "tests/support/eigen_matchers.h"

#include <gtest/gtest.h>

namespace pomeseg::perception {
namespace {

core::CameraIntrinsics smallCamera() {
  core::CameraIntrinsics k;
  k.width = 4;
  k.height = 3;
  k.fx = 2.0;
  k.fy = 4.0;
  k.cx = 1.5;
  k.cy = 1.0;
  k.depthScale = 0.001;
  return k;
}

TEST(BackProjection, PinholeGeometryColourAndLabels) {
  const auto k = smallCamera();
  core::ImageU16 depth(4, 3, 1, 0);
  depth.at(3, 2) = 2000;  // 2 m at u = 3, v = 2
  depth.at(0, 0) = 500;
  core::ImageRgb8 color(4, 3, 3, 0);
  color.at(3, 2, 0) = 255;
  core::ImageU16 labels(4, 3, 1, 0);
  labels.at(3, 2) = 7;
  const core::PointCloud c = backProject(depth, &color, k, std::nullopt, &labels, 2);
  ASSERT_EQ(c.size(), 2U);
  EXPECT_APPROX(c.points[0], Eigen::Vector3f((0 - 1.5F) / 2 * 0.5F, (0 - 1.F) / 4 * 0.5F, 0.5F));
  EXPECT_APPROX(c.points[1], Eigen::Vector3f((3 - 1.5F) / 2 * 2.F, (2 - 1.F) / 4 * 2.F, 2.F));
  EXPECT_EQ(c.colors[1], (core::Rgb8{255, 0, 0}));
  EXPECT_FLOAT_EQ(c.field("label")->values[1], 7.F);
  EXPECT_FLOAT_EQ(c.field("view")->values[0], 2.F);
  EXPECT_TRUE(c.valid());
}

TEST(BackProjection, PoseMovesPointsIntoBase) {
  const auto k = smallCamera();
  core::ImageU16 depth(4, 3, 1, 1000);
  core::Pose pose = core::Pose::Identity();
  pose.translation() = Eigen::Vector3d(1, 2, 3);
  pose.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const core::PointCloud camera = backProject(depth, nullptr, k);
  const core::PointCloud base = backProject(depth, nullptr, k, pose);
  ASSERT_EQ(camera.size(), base.size());
  for (std::size_t i = 0; i < camera.size(); ++i) {
    EXPECT_APPROX_WITHIN(base.points[i], (pose * camera.points[i].cast<double>()).cast<float>(), 1e-5F);
  }
}

TEST(BackProjection, RangeAndStride) {
  const auto k = smallCamera();
  core::ImageU16 depth(4, 3, 1, 1000);
  depth.at(0, 0) = 100;
  BackProjectionOptions options;
  options.minDepth = 0.2;
  EXPECT_EQ(backProject(depth, nullptr, k, {}, nullptr, -1, options).size(), 11U);
  options.stride = 2;
  EXPECT_EQ(backProject(depth, nullptr, k, {}, nullptr, -1, options).size(), 3U);  // (2,0), (0,2), (2,2)
}

TEST(BackProjection, MismatchedSizesAndBadIntrinsicsAreErrors) {
  auto k = smallCamera();
  const core::ImageU16 depth(4, 3, 1, 1000);
  const core::ImageRgb8 wrong(5, 3, 3, 0);
  EXPECT_THROW((void)backProject(depth, &wrong, k), core::InputError);
  EXPECT_THROW((void)backProject(core::ImageU16(2, 2, 1, 0), nullptr, k), core::InputError);
  k.fx = -1;
  EXPECT_THROW((void)backProject(depth, nullptr, k), core::InputError);
  k = smallCamera();
  k.depthScale = 0;
  EXPECT_THROW((void)backProject(depth, nullptr, k), core::InputError);
  // All-zero depth is not an error: an empty cloud.
  EXPECT_TRUE(backProject(core::ImageU16(4, 3, 1, 0), nullptr, smallCamera()).empty());
}

}  // namespace
}  // namespace pomeseg::perception
