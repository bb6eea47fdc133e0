// Back-projection on real Kinect-class frames and with lens distortion models.
#include "engine/core/error.h"
#include "engine/perception/back_projection.h"
#include "engine/perception/pixel_rays.h"
#include "tests/engine/perception/perception_test_data.h"
#include "tests/support/eigen_matchers.h"

#include <gtest/gtest.h>

namespace pomeseg::perception {
namespace {

TEST(BackProjectionReal, ReproducesARealOrganisedCloud) {
  const test::RealFrame f = test::realFrame("pcl-data/mOSD/test55.pcd");
  EXPECT_NEAR(f.intrinsics.fx, 525.0, 15.0) << "Kinect-class focal length";
  EXPECT_NEAR(f.intrinsics.cx, 320.0, 15.0);
  const core::PointCloud c = backProject(f.depthMm, &f.color, f.intrinsics);
  std::size_t finite = 0;
  for (const auto& p : f.cloud.points) {
    finite += p.allFinite() ? 1 : 0;
  }
  ASSERT_EQ(c.size(), finite);
  // Same points, in the same (row-major) order, to the millimetre quantisation of the depth.
  std::size_t k = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < f.cloud.size(); ++i) {
    if (f.cloud.points[i].allFinite()) {
      worst = std::max(worst, static_cast<double>((c.points[k] - f.cloud.points[i]).norm()));
      EXPECT_EQ(c.colors[k], f.cloud.colors[i]);
      ++k;
    }
  }
  EXPECT_LT(worst, 0.003) << "worst point difference (m)";
}

TEST(BackProjectionReal, FloatDepthInMetresGivesTheSameCloud) {
  const test::RealFrame f = test::realFrame("pcl-test/grabber_sequences/frame_20121214T142255.814212.pcd");
  core::ImageF32 metres(f.depthMm.width, f.depthMm.height, 1, 0.F);
  for (std::size_t i = 0; i < metres.data.size(); ++i) {
    metres.data[i] = f.depthMm.data[i] == 0 ? std::nanf("") : static_cast<float>(f.depthMm.data[i]) * 0.001F;
  }
  const PixelRays rays(f.intrinsics);
  const core::PointCloud fromMm = backProject(f.depthMm, &f.color, rays);
  const core::PointCloud fromMetres = backProject(metres, &f.color, rays);
  ASSERT_EQ(fromMm.size(), fromMetres.size());
  for (std::size_t i = 0; i < fromMm.size(); i += 97) {
    EXPECT_APPROX_WITHIN(fromMm.points[i], fromMetres.points[i], 1e-5F);
  }
}

core::CameraIntrinsics distorted(const char* model) {
  core::CameraIntrinsics k = core::sr300Intrinsics();
  k.distortionModel = model;
  k.distortionCoeffs = {0.098, 0.203, 0.0031, 0.0026, -0.112};  // an SR300 unit's (librealsense #10838)
  return k;
}

TEST(PixelRaysTest, PinholeWithoutDistortion) {
  const core::CameraIntrinsics k = core::sr300Intrinsics();
  const PixelRays rays(k);
  EXPECT_NEAR(rays.at(0, 0).x(), (0 - k.cx) / k.fx, 1e-6);
  EXPECT_NEAR(rays.at(639, 479).y(), (479 - k.cy) / k.fy, 1e-6);
}

TEST(PixelRaysTest, InverseBrownConradyIsAppliedDirectlyAsLibrealsenseDoes) {
  const core::CameraIntrinsics k = distorted("inverse_brown_conrady");
  const PixelRays rays(k);
  const double x = (600 - k.cx) / k.fx;
  const double y = (40 - k.cy) / k.fy;
  const auto& c = k.distortionCoeffs;
  const double r2 = x * x + y * y;
  const double f = 1 + c[0] * r2 + c[1] * r2 * r2 + c[4] * r2 * r2 * r2;
  EXPECT_NEAR(rays.at(600, 40).x(), x * f + 2 * c[2] * x * y + c[3] * (r2 + 2 * x * x), 1e-6);
  EXPECT_NEAR(rays.at(600, 40).y(), y * f + 2 * c[3] * x * y + c[2] * (r2 + 2 * y * y), 1e-6);
}

TEST(PixelRaysTest, BrownConradyIsInvertedExactly) {
  const core::CameraIntrinsics k = distorted("brown_conrady");
  const PixelRays rays(k);
  const auto& c = k.distortionCoeffs;
  for (const auto& [u, v] : {std::pair{600, 40}, std::pair{20, 460}, std::pair{320, 240}}) {
    // Distorting the recovered ray with the forward model must land on the pixel again.
    const double x = rays.at(u, v).x();
    const double y = rays.at(u, v).y();
    const double r2 = x * x + y * y;
    const double radial = 1 + c[0] * r2 + c[1] * r2 * r2 + c[4] * r2 * r2 * r2;
    const double xd = x * radial + 2 * c[2] * x * y + c[3] * (r2 + 2 * x * x);
    const double yd = y * radial + c[2] * (r2 + 2 * y * y) + 2 * c[3] * x * y;
    EXPECT_NEAR(xd * k.fx + k.cx, u, 1e-3);
    EXPECT_NEAR(yd * k.fy + k.cy, v, 1e-3);
  }
}

TEST(PixelRaysTest, BadModelsAreClearErrors) {
  EXPECT_THROW(PixelRays(distorted("fisheye_kb4")), core::InputError);
  core::CameraIntrinsics k = distorted("brown_conrady");
  k.distortionCoeffs = {0.1, 0.2};
  EXPECT_THROW((PixelRays(k)), core::InputError);
  k.distortionCoeffs = {0.1, NAN, 0, 0};
  EXPECT_THROW((PixelRays(k)), core::InputError);
  k = core::sr300Intrinsics();
  k.fy = 0;
  EXPECT_THROW((PixelRays(k)), core::InputError);
}

}  // namespace
}  // namespace pomeseg::perception
