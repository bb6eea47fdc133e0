// nearestPerPixel: which points a full-detail frame draws (pure; an orthographic projection makes the pixels exact).
#include "widgets/view/nearest_per_pixel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace pomeseg::test {
namespace {

/// World x, y in [0, 4) map to the 4 x 2 pixels' columns and rows (x / 1, y / 2); depth grows with z.
annotation::ScreenProjection fourByTwo() {
  annotation::ScreenProjection p;
  p.width = 4;
  p.height = 2;
  p.worldToClip = Eigen::Matrix4d::Identity();
  p.worldToClip(0, 0) = 0.5;  // NDC x = x / 2 - 1
  p.worldToClip(0, 3) = -1.0;
  p.worldToClip(1, 1) = 0.5;  // NDC y = y / 2 - 1: y in [0, 2) is row 0, [2, 4) row 1
  p.worldToClip(1, 3) = -1.0;
  p.worldToClip(2, 2) = 0.1;  // NDC z = z / 10
  return p;
}

std::vector<std::uint32_t> run(const std::vector<float>& xyz, const annotation::ScreenProjection& p) {
  return widgets::nearestPerPixel(xyz.data(), xyz.size() / 3, p);
}

TEST(NearestPerPixel, KeepsTheNearestPointOfEachPixelInPixelOrder) {
  const std::vector<float> xyz = {
      0.5F, 0.5F, 3.0F,  // 0: pixel (0, 0), behind 1
      0.6F, 0.7F, 1.0F,  // 1: pixel (0, 0), nearest
      2.5F, 0.5F, 5.0F,  // 2: pixel (2, 0), alone
      3.5F, 3.5F, 2.0F,  // 3: pixel (3, 1), nearer than 4
      3.2F, 2.5F, 4.0F,  // 4: pixel (3, 1)
      1.5F, 2.5F, -2.0F  // 5: pixel (1, 1), in front of the far plane's origin: nearest there
  };
  EXPECT_EQ(run(xyz, fourByTwo()), (std::vector<std::uint32_t>{1, 2, 5, 3}));
}

TEST(NearestPerPixel, LeavesOutPointsOutsideTheViewportAndNonFiniteOnes) {
  const float nan = std::nanf("");
  const std::vector<float> xyz = {
      -0.1F, 0.5F, 1.0F,  // left of the viewport
      4.0F,  0.5F, 1.0F,  // right edge is open
      0.5F,  4.2F, 1.0F,  // above
      nan,   0.5F, 1.0F,  // NaN position
      0.5F,  0.5F, nan,   // NaN depth never wins
      1.5F,  0.5F, 1.0F,  // pixel (1, 0): kept
  };
  EXPECT_EQ(run(xyz, fourByTwo()), (std::vector<std::uint32_t>{5}));
}

TEST(NearestPerPixel, PointsBehindAPerspectiveCameraAreLeftOut) {
  annotation::ScreenProjection p;
  p.width = 2;
  p.height = 2;
  // A camera at the origin looking down -z: clip w = -z, so z > 0 is behind it.
  p.worldToClip << 1, 0, 0, 0,  //
      0, 1, 0, 0,               //
      0, 0, -1, -0.2,           //
      0, 0, -1, 0;
  const std::vector<float> xyz = {0.1F, 0.1F, 1.0F,  0.1F,  0.1F,  -1.0F,   // behind, then in front: pixel (1, 1)
                                  0.1F, 0.1F, -3.0F, -0.5F, -0.5F, -2.0F};  // farther in (1, 1); pixel (0, 0)
  EXPECT_EQ(run(xyz, p), (std::vector<std::uint32_t>{3, 1}));
}

TEST(NearestPerPixel, TiesKeepTheLowerIndexAndNothingComesFromNothing) {
  const std::vector<float> xyz = {0.5F, 0.5F, 1.0F, 0.7F, 0.9F, 1.0F};
  EXPECT_EQ(run(xyz, fourByTwo()), (std::vector<std::uint32_t>{0}));
  EXPECT_TRUE(run({}, fourByTwo()).empty());
}

}  // namespace
}  // namespace pomeseg::test
