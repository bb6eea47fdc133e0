// Session round trip: simulate, write, read back (also through the SessionCamera playback source).
#include "engine/session/session.h"

#include "engine/core/error.h"
#include "engine/devices/session_camera.h"
#include "engine/session/session_reader.h"
#include "engine/sim/session_simulation.h"
#include "engine/simrig/first_snapshot.h"
#include "tests/support/eigen_matchers.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pomeseg::session {
namespace {

class SessionRoundTrip : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::SimulationOptions options;
    options.views = 3;
    options.seed = 4;
    options.calibration = sim::Miscalibration::none();  // the reported pose then differs by the FK error alone
    simulated = new sim::SimulatedSession(
        simrig::simulateAimedSession(sim::loadPreset("trellis-demo", test::datasets()), options));
  }
  static void TearDownTestSuite() {
    delete simulated;
    simulated = nullptr;
  }
  static sim::SimulatedSession* simulated;  // NOLINT(cppcoreguidelines-owning-memory): suite-wide fixture
  test::TempDir dir;
};
sim::SimulatedSession* SessionRoundTrip::simulated = nullptr;

TEST_F(SessionRoundTrip, EverythingWrittenReadsBackIdentically) {
  sim::writeSimulatedSession(*simulated, dir.path());
  const SessionReader reader(dir.path());
  ASSERT_EQ(reader.size(), 3U);
  EXPECT_EQ(reader.camera(), simulated->options.intrinsics);
  ASSERT_EQ(reader.poses().size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& view = simulated->views[i];
    const Frame frame = reader.readFrame(i);
    EXPECT_EQ(frame.info.index, view.index);
    EXPECT_NEAR(frame.info.stamp, view.stamp, 1e-9);
    EXPECT_EQ(frame.color, view.frame.color) << "colour of frame " << i;
    EXPECT_EQ(frame.depth, view.frame.depth) << "depth of frame " << i;
    ASSERT_TRUE(frame.labels.has_value());
    EXPECT_EQ(*frame.labels, view.frame.labels);
    ASSERT_TRUE(frame.info.joints.has_value());
    for (int k = 0; k < 7; ++k) {
      EXPECT_NEAR((*frame.info.joints)[static_cast<std::size_t>(k)], view.joints[k], 1e-12);
    }
    ASSERT_TRUE(frame.reportedPose.has_value());
    const auto d = core::poseDifference(*frame.reportedPose, view.reportedPose);
    EXPECT_LT(d.translation, 1e-8);
    EXPECT_LT(d.rotation, 1e-7);
    // The reported pose carries the FK error; the true pose is in scene_gt.json.
    const auto fk = core::poseDifference(view.reportedPose, view.truePose);
    EXPECT_NEAR(fk.translation, simulated->options.fkError.translation, 1e-9);
  }
  ASSERT_TRUE(reader.groundTruth().has_value());
  const SceneGroundTruth& truth = *reader.groundTruth();
  ASSERT_EQ(truth.apples.size(), simulated->scene->apples.size());
  for (std::size_t a = 0; a < truth.apples.size(); ++a) {
    EXPECT_EQ(truth.apples[a].id, simulated->scene->apples[a].instanceId);
    EXPECT_APPROX_WITHIN(truth.apples[a].centre, simulated->scene->apples[a].centre, 1e-9);
    EXPECT_NEAR(truth.apples[a].visibleFraction, simulated->visibleFractions[a], 1e-12);
  }
  ASSERT_EQ(truth.truePoses.size(), 3U);
  EXPECT_LT(core::poseDifference(truth.truePoses[2], simulated->views[2].truePose).translation, 1e-8);
  EXPECT_EQ(truth.classOf(1), "apple");
  EXPECT_EQ(truth.classOf(0), "none");
  EXPECT_EQ(truth.metadata["scene"], "trellis-demo");
  EXPECT_TRUE(std::filesystem::exists(dir / "scene.json"));
}

TEST_F(SessionRoundTrip, PlaysBackAsACameraSource) {
  sim::writeSimulatedSession(*simulated, dir.path());
  devices::SessionCamera camera(dir.path());
  EXPECT_NE(camera.describe().find("3 frames"), std::string::npos);
  for (int i = 0; i < 3; ++i) {
    const auto frame = camera.grab({});
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(frame->index, i);
    EXPECT_EQ(frame->depth, simulated->views[static_cast<std::size_t>(i)].frame.depth);
    ASSERT_TRUE(frame->truePose.has_value());
    ASSERT_TRUE(frame->reportedPose.has_value());
  }
  EXPECT_FALSE(camera.grab({}).has_value());
  camera.rewind();
  EXPECT_TRUE(camera.grab({}).has_value());
}

TEST_F(SessionRoundTrip, RefusesToOverwriteUnlessAsked) {
  sim::writeSimulatedSession(*simulated, dir.path());
  EXPECT_THROW(sim::writeSimulatedSession(*simulated, dir.path()), core::InputError);
  EXPECT_NO_THROW(sim::writeSimulatedSession(*simulated, dir.path(), true));
}

TEST_F(SessionRoundTrip, VisibleFractionsAreConsistentWithTheLabels) {
  // An apple whose pixels appear in some frame has a positive visible fraction, and vice versa.
  for (std::size_t a = 0; a < simulated->scene->apples.size(); ++a) {
    const std::uint16_t id = simulated->scene->apples[a].instanceId;
    std::size_t pixels = 0;
    for (const auto& view : simulated->views) {
      pixels += static_cast<std::size_t>(std::count(view.frame.labels.data.begin(), view.frame.labels.data.end(), id));
    }
    if (pixels > 200) {
      EXPECT_GT(simulated->visibleFractions[a], 0.0) << "apple " << id << " has " << pixels << " pixels";
    }
    if (simulated->visibleFractions[a] > 0.05) {
      EXPECT_GT(pixels, 0U) << "apple " << id;
    }
  }
}

TEST(SessionIntrinsics, TheCameraProfileIsReadCheckedAndWrittenBack) {
  nlohmann::json j = intrinsicsToJson(core::sr300Intrinsics());
  EXPECT_FALSE(j.contains("camera_profile")) << "not stated, not written";
  j["camera_profile"] = "d435";
  const core::CameraIntrinsics k = intrinsicsFromJson(j, "intrinsics.json");
  EXPECT_EQ(k.cameraProfile, "d435");
  EXPECT_EQ(intrinsicsToJson(k)["camera_profile"], "d435");
  j["camera_profile"] = "kinect-v9";
  EXPECT_THROW((void)intrinsicsFromJson(j, "intrinsics.json"), core::InputError);
  j["camera_profile"] = 4;
  try {
    (void)intrinsicsFromJson(j, "intrinsics.json");
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera_profile"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pomeseg::session
