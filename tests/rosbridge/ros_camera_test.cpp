// The RGB-D camera through ROS 1 topics: the simulated SR300 published as realsense2_camera does
// (colour, aligned depth, CameraInfo) where the simulated Sawyer's joint states put it; a whole
// scan with both the arm and the camera on ROS; depth encodings; and broken drivers (no
// CameraInfo, a wrong encoding, stamps out of sync, no camera) ending with a clear error in time.
#include "engine/rosbridge/ros_camera.h"

#include "engine/core/error.h"
#include "engine/robot/kinematics.h"
#include "engine/session/session_reader.h"
#include "tests/rosbridge/ros_fixture.h"
#include "tests/support/eigen_matchers.h"
#include "tests/support/run_process.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace pomeseg::test {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST_F(RosTest, AWholeScanRunsWithTheArmAndTheCameraOnRos) {
  startSimulatedSawyer();
  startSimulatedCamera();
  BackgroundProcess armd(program("pomeseg-armd"),
                         {"--backend", "ros", "--workcell", demoWorkcell(), "--listen", "127.0.0.1:0", "--quiet"});
  const auto line = armd.readLine(std::chrono::seconds(30));
  ASSERT_TRUE(line.has_value());
  const int armdPort = std::stoi(line->substr(line->find("127.0.0.1:") + 10));
  const TempDir dir;
  const ProcessResult scan =
      runProcess(program("pomeseg-cli"),
                 {"scan", "--preset", "trellis-demo", "--views", "3", "--seed", "1", "--sweeps", "30", "--armd",
                  "127.0.0.1:" + std::to_string(armdPort), "--camera", "ros", "--save-session",
                  (dir.path() / "ses").string(), "--out", (dir.path() / "run").string(), "--quiet"},
                 std::chrono::seconds(240));
  ASSERT_EQ(scan.exitCode, 0) << scan.err;
  // The saved session is what the camera and the arm recorded, with no fabricated ground truth.
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "ses" / "scene_gt.json"));
  const session::SessionReader saved(dir.path() / "ses");
  ASSERT_EQ(saved.size(), 3U);
  const session::Frame first = saved.readFrame(0);
  EXPECT_TRUE(first.info.joints.has_value());
  EXPECT_TRUE(first.reportedPose.has_value());
  EXPECT_FALSE(first.labels.has_value()) << "a real camera has no ground-truth labels";
  const ProcessResult evaluate = runProcess(program("pomeseg-cli"),
                                            {"evaluate", "--pred", (dir.path() / "run" / "apples.json").string(),
                                             "--gt", (dir.path() / "ses" / "scene_gt.json").string()},
                                            std::chrono::seconds(60));
  EXPECT_NE(evaluate.exitCode, 0);
  EXPECT_NE(evaluate.err.find("no ground truth"), std::string::npos) << evaluate.err;
  const nlohmann::json report = nlohmann::json::parse(readFile(dir.path() / "run" / "report.json"));
  EXPECT_NE(report["input"]["camera"].get<std::string>().find("through ROS"), std::string::npos) << report["input"];
  EXPECT_EQ(report["input"]["views_captured"], 3);
  const nlohmann::json apples = nlohmann::json::parse(readFile(dir.path() / "run" / "apples.json"));
  EXPECT_GE(apples["apples"].size(), 3U);
}

TEST_F(RosTest, FramesCarryTheIntrinsicsDepthInEitherEncodingAndTheArmsPose) {
  startSimulatedSawyer();
  const robot::JointVector neutral = *robot::SawyerModel::namedPose("neutral");
  const core::Pose expected = robot::cameraPose(robot::SawyerModel{}, neutral, {});
  std::vector<std::uint16_t> mmDepth;
  for (const char* encoding : {"16UC1", "32FC1"}) {
    startSimulatedCamera(
        {"--depth-encoding", encoding, "--no-noise"});  // the same depth in each: only the encoding differs
    rosbridge::RosCameraOptions o;
    o.timeout = 20.0;
    rosbridge::RosCamera rosCamera(o);
    EXPECT_EQ(rosCamera.intrinsics().width, core::sr300Intrinsics().width);
    EXPECT_NEAR(rosCamera.intrinsics().fx, core::sr300Intrinsics().fx, 1e-9);
    const auto frame = rosCamera.grab({});
    ASSERT_TRUE(frame.has_value());
    ASSERT_EQ(frame->depth.width, rosCamera.intrinsics().width);
    const auto valid =
        std::count_if(frame->depth.data.begin(), frame->depth.data.end(), [](std::uint16_t d) { return d > 0; });
    EXPECT_GT(valid, static_cast<long>(frame->depth.data.size() / 3)) << encoding;
    ASSERT_TRUE(frame->reportedPose.has_value());
    EXPECT_APPROX_WITHIN(*frame->reportedPose, expected, 1e-6);
    // The same scene from the same pose without noise: the encodings agree within the millimetre rounding.
    if (mmDepth.empty()) {
      mmDepth = frame->depth.data;
    } else {
      std::vector<double> differences;
      for (std::size_t i = 0; i < mmDepth.size(); ++i) {
        if (mmDepth[i] > 0 && frame->depth.data[i] > 0) {
          differences.push_back(std::abs(static_cast<double>(mmDepth[i]) - frame->depth.data[i]) *
                                rosCamera.intrinsics().depthScale);
        }
      }
      ASSERT_GT(differences.size(), mmDepth.size() / 3);
      std::nth_element(differences.begin(), differences.begin() + differences.size() / 2, differences.end());
      EXPECT_LT(differences[differences.size() / 2], 0.0006) << "median |16UC1 mm - 32FC1 m| depth difference";
      EXPECT_LT(*std::max_element(differences.begin(), differences.end()), 0.0011) << "largest difference";
    }
  }
}

TEST_F(RosTest, BrokenCameraDriversEndWithAClearErrorInTime) {
  startSimulatedSawyer();
  rosbridge::RosCameraOptions o;
  o.timeout = 2.0;
  // Nothing publishes: no CameraInfo within the timeout.
  auto started = std::chrono::steady_clock::now();
  std::string e = errorOf([&] { rosbridge::RosCamera rosCamera(o); });
  EXPECT_NE(e.find("no CameraInfo"), std::string::npos) << e;
  EXPECT_NE(e.find("/camera/color/camera_info"), std::string::npos) << e;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 10.0);
  // Images without CameraInfo.
  startSimulatedCamera({"--no-camera-info"});
  e = errorOf([&] { rosbridge::RosCamera rosCamera(o); });
  EXPECT_NE(e.find("no CameraInfo"), std::string::npos) << e;
  // A colour encoding pomeseg does not read.
  startSimulatedCamera({"--color-encoding", "mono8"});
  o.timeout = 20.0;
  {
    rosbridge::RosCamera rosCamera(o);
    e = errorOf([&] { (void)rosCamera.grab({}); });
  }
  EXPECT_NE(e.find("colour encoding 'mono8'"), std::string::npos) << e;
  // Depth stamped 30 s away from colour (beyond the buffered frames): out of sync, named with the gap.
  startSimulatedCamera({"--depth-skew", "30"});
  o.timeout = 3.0;
  {
    rosbridge::RosCamera rosCamera(o);
    started = std::chrono::steady_clock::now();
    e = errorOf([&] { (void)rosCamera.grab({}); });
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 10.0);
  }
  EXPECT_NE(e.find("out of sync"), std::string::npos) << e;
  // A stop request ends a wait for frames at once.
  startSimulatedCamera({"--depth-skew", "30"});
  {
    rosbridge::RosCamera rosCamera(o);
    std::stop_source stop;
    stop.request_stop();
    EXPECT_FALSE(rosCamera.grab(stop.get_token()).has_value());
  }
}

}  // namespace
}  // namespace pomeseg::test
