// The Eigen comparisons of the test suite print both values when they fail.
#include "tests/support/eigen_matchers.h"

#include <gtest/gtest-spi.h>

namespace pomeseg::test {
namespace {

TEST(EigenMatchers, PassWhenApproximatelyEqual) {
  EXPECT_APPROX(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3 + 1e-14));
  EXPECT_APPROX_WITHIN(Eigen::Vector3f(1, 2, 3), Eigen::Vector3f(1, 2, 3.0001F), 1e-3F);
  EXPECT_NOT_APPROX(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 4));
  EXPECT_APPROX(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
}

TEST(EigenMatchers, AFailurePrintsBothValues) {
  EXPECT_NONFATAL_FAILURE(EXPECT_APPROX(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 4)), "[1, 2, 4]");
  EXPECT_NONFATAL_FAILURE(EXPECT_APPROX(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 4)), "[1, 2, 3]");
  EXPECT_NONFATAL_FAILURE(EXPECT_APPROX_WITHIN(Eigen::Vector2d(1, 0), Eigen::Vector2d(1.1, 0), 1e-6),
                          "relative precision 1e-6");
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation() = Eigen::Vector3d(0.5, 0, 0);
  EXPECT_NONFATAL_FAILURE(EXPECT_APPROX(moved, Eigen::Isometry3d::Identity()), "[1, 0, 0, 0.5;");
  EXPECT_NONFATAL_FAILURE(EXPECT_NOT_APPROX(moved, moved), "expected it to differ");
}

}  // namespace
}  // namespace pomeseg::test
