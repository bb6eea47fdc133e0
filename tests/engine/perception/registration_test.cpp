// ICP registration: simulated views with known error, real captures, and hostile geometry.
#include "engine/perception/registration.h"

#include "engine/perception/back_projection.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/simulated_arm.h"
#include "engine/sim/sr300_simulator.h"
#include "engine/sim/trellis_generator.h"
#include "tests/engine/perception/perception_test_data.h"
#include "tests/support/eigen_matchers.h"

#include <gtest/gtest.h>

#include <numbers>

namespace pomeseg::perception {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class SimulatedPair : public testing::Test {
 protected:
  void SetUp() override {
    scene = std::make_shared<const sim::Scene>(
        sim::generateScene(sim::loadPreset("trellis-demo", pomeseg::test::datasets()), 3));
    // ICP's own accuracy: the SR300's noise, ripple and bias, but intrinsics as calibrated (an intrinsics error
    // bends each view differently, which no rigid registration removes: measured in scan_pipeline_test).
    sim::SensorNoise noise;
    noise.focalError = 0.0;
    noise.principalPointErrorU = 0.0;
    noise.principalPointErrorV = 0.0;
    sensor = std::make_unique<sim::Sr300Simulator>(scene, core::sr300Intrinsics(), noise);
    first =
        core::lookAt(Eigen::Vector3d(0.37, -0.06, 0.35), Eigen::Vector3d(1.0, -0.06, 0.35), Eigen::Vector3d::UnitZ());
    second = core::lookAt(Eigen::Vector3d(0.37, 0.08, 0.3), Eigen::Vector3d(1.0, 0.05, 0.35), Eigen::Vector3d::UnitZ());
  }
  [[nodiscard]] core::PointCloud view(const core::Pose& camera, std::uint64_t seed, bool inBase) const {
    const sim::RenderedFrame f = sensor->render(camera, seed);
    BackProjectionOptions range;
    range.minDepth = 0.2;
    range.maxDepth = 1.0;
    return backProject(f.depth, &f.color, sensor->intrinsics(),
                       inBase ? std::optional<core::Pose>(camera) : std::nullopt, nullptr, -1, range);
  }
  std::shared_ptr<const sim::Scene> scene;
  std::unique_ptr<sim::Sr300Simulator> sensor;
  core::Pose first;
  core::Pose second;
};

TEST_F(SimulatedPair, RecoversAFiveMillimetreHalfDegreeError) {
  const RegistrationOptions options;
  const RegistrationTarget target(view(first, 1, true), options);
  for (std::uint64_t k = 0; k < 4; ++k) {
    const core::Pose prior = sim::reportedPose(second, {0.005, 0.5 * kDeg, 11}, k);
    const RegistrationResult r = registerView(view(second, 2 + k, false), prior, target, options);
    EXPECT_TRUE(r.accepted) << r.decision;
    const core::PoseDifference before = core::poseDifference(prior, second);
    const core::PoseDifference after = core::poseDifference(r.pose, second);
    EXPECT_LT(after.translation, before.translation / 3) << "trial " << k << ": at least three times closer";
    EXPECT_LT(after.translation, 0.0015) << "trial " << k;
    EXPECT_LT(after.rotation, 0.15 * kDeg) << "trial " << k;
    EXPECT_LT(r.rmsResidual, 0.0025);
    EXPECT_GT(r.inlierRatio, 0.3);
    EXPECT_NEAR(r.correctionTranslation, core::poseDifference(prior, r.refined).translation, 1e-12);
  }
}

TEST_F(SimulatedPair, RejectsImplausibleCorrections) {
  RegistrationOptions options;
  options.maxCorrectionTranslation = 0.002;  // the true correction is 5 mm
  const RegistrationTarget target(view(first, 1, true), options);
  const core::Pose prior = sim::reportedPose(second, {0.005, 0.5 * kDeg, 11}, 0);
  const RegistrationResult r = registerView(view(second, 2, false), prior, target, options);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.decision.find("implausible correction"), std::string::npos) << r.decision;
  EXPECT_APPROX(r.pose, prior) << "a rejected refinement keeps the arm's pose";
}

TEST_F(SimulatedPair, NoOverlapIsRejected) {
  const RegistrationOptions options;
  const RegistrationTarget target(view(first, 1, true), options);
  core::Pose elsewhere = second;
  elsewhere.translation() += Eigen::Vector3d(0, 1.0, 0);  // a metre away: nothing overlaps
  const RegistrationResult r = registerView(view(second, 2, false), elsewhere, target, options);
  EXPECT_FALSE(r.accepted);
  EXPECT_APPROX(r.pose, elsewhere);
}

TEST(RegistrationReal, PairwiseCapturesConvergeWithASmallResidual) {
  const core::PointCloud a =
      io::readCloud(pomeseg::test::testData("pcl-data/tutorials/pairwise/capture0001.pcd")).cloud;
  const core::PointCloud b =
      io::readCloud(pomeseg::test::testData("pcl-data/tutorials/pairwise/capture0002.pcd")).cloud;
  RegistrationOptions o;  // no arm prior: wide distances, any correction is plausible
  o.voxel = 0.02;
  o.distances = {0.2, 0.1, 0.05, 0.025, 0.0125};
  o.iterationsPerStage = 30;
  o.maxCorrectionTranslation = 1.0;
  o.maxCorrectionRotation = 1.0;
  o.maxRmsResidual = 0.02;
  const RegistrationTarget target(a, o);
  const RegistrationResult r = registerView(b, core::Pose::Identity(), target, o);
  ASSERT_TRUE(r.accepted) << r.decision;
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.rmsResidual, 0.012) << "Kinect noise at 1.5-3 m is about a centimetre";
  EXPECT_GT(r.inlierRatio, 0.8);
  EXPECT_GT(r.correctionTranslation, 0.05) << "the captures are a hand-held step apart";
}

TEST(RegistrationReal, ConsecutiveGrabberFramesAreNearIdentity) {
  std::vector<std::filesystem::path> frames;
  for (const auto& e : std::filesystem::directory_iterator(pomeseg::test::testData("pcl-test/grabber_sequences"))) {
    frames.push_back(e.path());
  }
  std::sort(frames.begin(), frames.end());
  ASSERT_EQ(frames.size(), 2U);
  RegistrationOptions o;
  o.voxel = 0.01;
  o.distances = {0.1, 0.05, 0.025, 0.0125};
  o.iterationsPerStage = 30;
  o.maxRmsResidual = 0.01;
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    const RegistrationTarget target(io::readCloud(frames[i]).cloud, o);
    const RegistrationResult r = registerView(io::readCloud(frames[i + 1]).cloud, core::Pose::Identity(), target, o);
    EXPECT_TRUE(r.accepted) << r.decision;
    EXPECT_LT(r.correctionTranslation, 0.02);
    EXPECT_LT(r.correctionRotation, 2.0 * kDeg);
    EXPECT_LT(r.rmsResidual, 0.005);
    EXPECT_GT(r.inlierRatio, 0.9);
  }
}

TEST(RegistrationHostile, AFlatWallNeverProducesNaN) {
  core::PointCloud wall;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) {
      wall.points.emplace_back(0.01F * i, 0.01F * j, 1.F);
    }
  }
  wall.width = static_cast<std::uint32_t>(wall.points.size());
  const RegistrationOptions o;
  const RegistrationTarget target(wall, o);
  core::Pose prior = core::Pose::Identity();
  prior.translation() = Eigen::Vector3d(0.003, -0.002, 0.004);
  const RegistrationResult r = registerView(wall, prior, target, o);
  EXPECT_TRUE(r.refined.matrix().allFinite());
  EXPECT_TRUE(r.pose.matrix().allFinite());
  // The depth offset is observable on a wall, the in-plane shift is not.
  EXPECT_NEAR(r.refined.translation().z(), 0.0, 5e-4);
}

TEST(RegistrationHostile, EmptyAndTinyInputsGiveReasons) {
  const RegistrationOptions o;
  const RegistrationTarget empty(core::PointCloud{}, o);
  core::PointCloud few;
  few.points = {{0, 0, 1}, {0.1F, 0, 1}};
  few.width = 2;
  EXPECT_EQ(empty.size(), 0U);
  RegistrationResult r = registerView(few, core::Pose::Identity(), empty, o);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.decision.find("too few points"), std::string::npos);
  core::PointCloud nan;
  nan.points.assign(500, Eigen::Vector3f(NAN, 0, 0));
  nan.width = 500;
  const RegistrationTarget fromNan(nan, o);
  EXPECT_EQ(fromNan.size(), 0U);
  RegistrationOptions off;
  off.enabled = false;
  r = registerView(few, core::Pose::Identity(), empty, off);
  EXPECT_NE(r.decision.find("disabled"), std::string::npos);
}

}  // namespace
}  // namespace pomeseg::perception
