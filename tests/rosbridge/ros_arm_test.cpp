// The Sawyer through ROS 1 on loopback: a real roscore on a free port, the simulated Sawyer
// behind the Intera interface (pomeseg-sim-sawyer-ros), pomeseg-armd's ros backend and the
// in-process RosArmBackend — a full scan, follow / stop (cancel) / rejection, and bad conditions
// that must end with a clear message within a timeout. The generated control_msgs match the
// upstream MD5 sums.
#include "engine/core/error.h"
#include "engine/devices/armd_client.h"
#include "engine/robot/joint_trajectory.h"
#include "engine/rosbridge/ros_arm_backend.h"
#include "engine/rosbridge/ros_client.h"
#include "tests/rosbridge/ros_fixture.h"
#include "tests/support/background_process.h"
#include "tests/support/run_process.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>

namespace pomeseg::test {
namespace {

TEST(RosMessages, TheGeneratedFollowJointTrajectoryMatchesControlMsgsChecksums) {
  // The MD5 sums of control_msgs 1.5 (what a real Sawyer's action server checks).
  const std::vector<std::pair<std::string, std::string>> expected{
      {"FollowJointTrajectoryAction", "bc4f9b743838566551c0390c65f1a248"},
      {"FollowJointTrajectoryGoal", "69636787b6ecbde4d61d711979bc7ecb"},
      {"FollowJointTrajectoryActionGoal", "cff5c1d533bf2f82dd0138d57f4304bb"},
      {"FollowJointTrajectoryResult", "493383b18409bfb604b4e26c676401d2"},
      {"FollowJointTrajectoryActionResult", "c4fb3b000dc9da4fd99699380efcc5d9"},
      {"FollowJointTrajectoryFeedback", "10817c60c2486ef6b33e97dcd87f4474"},
      {"FollowJointTrajectoryActionFeedback", "d8920dc4eae9fc107e00999cce4be641"}};
  for (const auto& [name, md5] : expected) {
    const std::string header =
        readFile(std::filesystem::path(POMESEG_ROS_GENERATED_DIR) / "control_msgs" / (name + ".h"));
    EXPECT_NE(header.find("return \"" + md5 + "\";"), std::string::npos) << name;
  }
}

TEST_F(RosTest, AFullScanRunsThroughArmdsRosBackend) {
  startSimulatedSawyer();
  BackgroundProcess armd(program("pomeseg-armd"),
                         {"--backend", "ros", "--workcell", demoWorkcell(), "--listen", "127.0.0.1:0", "--quiet"});
  const auto line = armd.readLine(std::chrono::seconds(30));
  ASSERT_TRUE(line.has_value()) << "pomeseg-armd did not start";
  ASSERT_NE(line->find("Sawyer through ROS (" + uri), std::string::npos) << *line;
  const int armdPort = std::stoi(line->substr(line->find("127.0.0.1:") + 10));
  const TempDir dir;
  const ProcessResult scan =
      runProcess(program("pomeseg-cli"),
                 {"scan", "--preset", "trellis-demo", "--views", "3", "--seed", "1", "--sweeps", "30", "--armd",
                  "127.0.0.1:" + std::to_string(armdPort), "--out", (dir.path() / "run").string(), "--quiet"},
                 std::chrono::seconds(240));
  ASSERT_EQ(scan.exitCode, 0) << scan.err;
  const nlohmann::json report = nlohmann::json::parse(readFile(dir.path() / "run" / "report.json"));
  EXPECT_NE(report["input"]["arm"].get<std::string>().find("pomeseg-armd"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "run" / "apples.json"));
}

TEST_F(RosTest, TheBackendFollowsStopsAndNamesEveryRejection) {
  startSimulatedSawyer(1.0);
  rosbridge::RosArmOptions options;
  options.connectTimeout = 30.0;
  rosbridge::RosArmBackend backend(options);
  const robot::JointVector start = backend.joints();
  EXPECT_LT((start - *robot::SawyerModel::namedPose("neutral")).cwiseAbs().maxCoeff(), 1e-6);
  // A short move: followed to the end.
  robot::JointVector target = start;
  target[0] += 0.2;
  target[3] -= 0.15;
  const robot::JointTrajectory move = robot::straightLineTrajectory(backend.model(), start, target, 0.5);
  const robot::ExecutionResult done = backend.execute(move, {});
  ASSERT_TRUE(done.ok()) << done.reason;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_LT((backend.joints() - target).cwiseAbs().maxCoeff(), 0.01);
  // A long move stopped half way: the goal is cancelled and the arm halts short of the target.
  robot::JointVector far = target;
  far[0] -= 1.2;
  std::stop_source stop;
  robot::ExecutionResult stopped;
  std::jthread mover([&] {
    stopped = backend.execute(robot::straightLineTrajectory(backend.model(), target, far, 0.3), stop.get_token());
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  const auto stopAt = std::chrono::steady_clock::now();
  stop.request_stop();
  mover.join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - stopAt).count(), 3.0);
  EXPECT_EQ(stopped.code, robot::ExecutionCode::Preempted) << stopped.reason;
  EXPECT_GT((backend.joints() - far).cwiseAbs().maxCoeff(), 0.2) << "halted before the target";
  // Refused before sending: a first point away from the arm, a wrong joint name.
  robot::JointTrajectory away = robot::straightLineTrajectory(backend.model(), far, target, 0.5);
  const robot::ExecutionResult refused = backend.execute(away, {});
  EXPECT_EQ(refused.code, robot::ExecutionCode::InvalidGoal);
  EXPECT_NE(refused.reason.find("rad from the arm's joints"), std::string::npos) << refused.reason;
  robot::JointTrajectory renamed = move;
  renamed.jointNames[2] = "left_j2";
  EXPECT_EQ(backend.execute(renamed, {}).code, robot::ExecutionCode::InvalidJoints);
  // The controller's own rejection (sent past the local check): its code and text come back.
  const auto& names = robot::SawyerModel::jointNames();
  rosbridge::TrajectoryClient client("/robot/joint_states", "/robot/limb/right/follow_joint_trajectory",
                                     std::vector<std::string>(names.begin(), names.end()), 10.0);
  rosbridge::TrajectoryData bad;
  bad.jointNames = std::vector<std::string>(names.begin(), names.end());
  bad.points.push_back({std::vector<double>(7, 0.0), {}, {}, 0.0});
  bad.points.push_back({std::vector<double>(7, 0.0), {}, {}, 1.0});
  const rosbridge::GoalOutcome aborted = client.follow(bad, 10.0, {});
  EXPECT_EQ(aborted.state, rosbridge::GoalOutcome::State::Aborted);
  EXPECT_EQ(aborted.errorCode, -1) << aborted.errorName << ": " << aborted.text;
  EXPECT_EQ(aborted.errorName, "INVALID_GOAL");
  EXPECT_FALSE(aborted.text.empty());
}

TEST_F(RosTest, TheRosBackendRefusesToStartWithoutAWorkcellAndReadsOne) {
  // Never the simulated scene's obstacles around a real robot.
  const ProcessResult none =
      runProcess(program("pomeseg-armd"), {"--backend", "ros", "--listen", "127.0.0.1:0"}, std::chrono::seconds(30));
  EXPECT_EQ(none.exitCode, 1);
  EXPECT_NE(none.err.find("--workcell"), std::string::npos) << none.err;
  const TempDir dir;
  writeFile(dir / "bad.json", R"({"format": "pomeseg-workcell", "version": 1, "floor_z": -0.9,
                                  "obstacles": [{"type": "box", "centre": [1, 0, 0], "size": [0, 1, 1]}]})");
  const ProcessResult bad =
      runProcess(program("pomeseg-armd"),
                 {"--backend", "ros", "--workcell", (dir / "bad.json").string(), "--listen", "127.0.0.1:0"},
                 std::chrono::seconds(30));
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("obstacle 0"), std::string::npos) << bad.err;
}

/// pomeseg-armd's ros backend on a free port; the endpoint from its first line.
devices::ArmdEndpoint startArmd(std::unique_ptr<BackgroundProcess>& armd, const std::string& workcell) {
  armd = std::make_unique<BackgroundProcess>(
      program("pomeseg-armd"), std::vector<std::string>{"--backend", "ros", "--workcell", workcell, "--listen",
                                                        "127.0.0.1:0", "--quiet", "--ros-timeout", "20"});
  const auto line = armd->readLine(std::chrono::seconds(40));
  EXPECT_TRUE(line.has_value()) << "pomeseg-armd did not start";
  return {"127.0.0.1", line ? std::stoi(line->substr(line->find("127.0.0.1:") + 10)) : 1};
}

/// A long joint move (about 6 s of motion at real time) started on its own thread; its reply and when it came.
struct LongMove {
  explicit LongMove(const devices::ArmdEndpoint& endpoint) {
    thread = std::jthread([this, endpoint] {
      devices::ArmdClient client(endpoint);
      devices::MoveRequest request;
      robot::JointVector target = *robot::SawyerModel::namedPose("neutral");
      target[0] -= 1.2;
      target[3] += 0.4;
      request.joints = target;
      request.speedScale = 0.15;
      try {
        result = client.move(request);
      } catch (const std::exception& e) {
        result.reason = std::string("no reply: ") + e.what();
      }
      ended = std::chrono::steady_clock::now();
    });
  }
  devices::MoveResult result;
  std::chrono::steady_clock::time_point ended;
  std::jthread thread;
};

/// Kills roscore's rosmaster (its child: SIGKILL to roscore itself would leave the master running).
void killRosmaster(int roscorePid) {
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    std::ifstream stat(entry.path() / "stat");
    std::string pid;
    std::string comm;
    std::string state;
    int parent = 0;
    if (stat >> pid >> comm >> state >> parent && parent == roscorePid && comm == "(rosmaster)") {
      ::kill(std::stoi(pid), SIGKILL);
    }
  }
}

/// Joints from armd twice, 0.5 s apart: how far they moved (rad, the largest joint).
double driftOverHalfASecond(devices::ArmdClient& client) {
  const robot::JointVector a = client.state().joints;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  return (client.state().joints - a).cwiseAbs().maxCoeff();
}

TEST_F(RosTest, KillingTheMasterMidMoveStopsTheArmWithANamedErrorAndArmdServesOn) {
  startSimulatedSawyer(1.0);
  const std::string workcell = demoWorkcell();
  std::unique_ptr<BackgroundProcess> armd;
  const devices::ArmdEndpoint endpoint = startArmd(armd, workcell);
  devices::ArmdClient client(endpoint);
  const robot::JointVector before = client.state().joints;
  std::optional<LongMove> move;
  move.emplace(endpoint);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));  // planned, and under way
  ASSERT_TRUE(client.state().moving) << "the move did not start";
  const auto killedAt = std::chrono::steady_clock::now();
  killRosmaster(master->pid());
  move->thread.join();
  const double seconds = std::chrono::duration<double>(move->ended - killedAt).count();
  std::cout << "master killed mid-move: armd answered after " << seconds << " s: " << move->result.stage << ": "
            << move->result.reason << std::endl;
  EXPECT_FALSE(move->result.success);
  EXPECT_EQ(move->result.stage, "execute");
  EXPECT_NE(move->result.reason.find("ROS master"), std::string::npos) << move->result.reason;
  EXPECT_LT(seconds, 3.0);
  // The arm stopped where it was (the goal was cancelled over the connection the master set up), short of the target.
  EXPECT_LT(driftOverHalfASecond(client), 1e-3);
  EXPECT_GT((client.state().joints - before).cwiseAbs().maxCoeff(), 0.05) << "it had moved";
  // armd still serves: a ping, the state, and a new move refused at once, naming the master.
  EXPECT_GT(client.ping(), 0.0);
  devices::MoveRequest again;
  again.joints = before;
  const auto askedAt = std::chrono::steady_clock::now();
  const devices::MoveResult refused = client.move(again);
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.reason.find("ROS master"), std::string::npos) << refused.reason;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - askedAt).count(), 5.0);
}

TEST_F(RosTest, KillingTheActionServerMidMoveEndsTheMoveWithANamedErrorAndArmdServesOn) {
  startSimulatedSawyer(1.0);
  std::unique_ptr<BackgroundProcess> armd;
  const devices::ArmdEndpoint endpoint = startArmd(armd, demoWorkcell());
  devices::ArmdClient client(endpoint);
  std::optional<LongMove> move;
  move.emplace(endpoint);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  ASSERT_TRUE(client.state().moving) << "the move did not start";
  const auto killedAt = std::chrono::steady_clock::now();
  (void)sim->kill(SIGKILL);
  sim.reset();
  move->thread.join();
  const double seconds = std::chrono::duration<double>(move->ended - killedAt).count();
  std::cout << "action server killed mid-move: armd answered after " << seconds << " s: " << move->result.stage << ": "
            << move->result.reason << std::endl;
  EXPECT_FALSE(move->result.success);
  EXPECT_EQ(move->result.stage, "execute");
  EXPECT_NE(move->result.reason.find("/robot/limb/right/follow_joint_trajectory"), std::string::npos)
      << move->result.reason;
  EXPECT_LT(seconds, 3.0);
  EXPECT_GT(client.ping(), 0.0);
  // The Sawyer back: armd moves it again without a restart.
  startSimulatedSawyer(5.0);
  devices::MoveRequest toNeutral;
  toNeutral.joints = *robot::SawyerModel::namedPose("neutral");
  devices::MoveResult homed;
  for (int attempt = 0; attempt < 20 && !homed.success; ++attempt) {
    homed = client.move(toNeutral);
    if (!homed.success) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
  }
  EXPECT_TRUE(homed.success) << homed.stage << ": " << homed.reason;
}

TEST_F(RosTest, NoActionServerOrNoMasterEndsWithAClearMessageInTime) {
  // The master is up but nothing serves the arm: armd names the joint state topic.
  const auto started = std::chrono::steady_clock::now();
  const ProcessResult noServer =
      runProcess(program("pomeseg-armd"),
                 {"--backend", "ros", "--workcell", demoWorkcell(), "--ros-timeout", "2", "--listen", "127.0.0.1:0"},
                 std::chrono::seconds(60));
  EXPECT_FALSE(noServer.timedOut);
  EXPECT_EQ(noServer.exitCode, 1);
  EXPECT_NE(noServer.err.find("/robot/joint_states"), std::string::npos) << noServer.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 30.0);
  // No master at all: named, within the timeout.
  const std::string nowhere = "http://127.0.0.1:" + std::to_string(freePort());
  const ProcessResult noMaster =
      runProcess(program("pomeseg-armd"),
                 {"--backend", "ros", "--workcell", demoWorkcell(), "--ros-timeout", "1", "--listen", "127.0.0.1:0"},
                 std::chrono::seconds(30), {{"ROS_MASTER_URI", nowhere}});
  EXPECT_FALSE(noMaster.timedOut);
  EXPECT_EQ(noMaster.exitCode, 1);
  EXPECT_NE(noMaster.err.find("ROS master " + nowhere), std::string::npos) << noMaster.err;
  EXPECT_NE(noMaster.err.find("roscore"), std::string::npos) << noMaster.err;
}

}  // namespace
}  // namespace pomeseg::test
