#include "engine/devices/armd_server.h"

#include "engine/core/error.h"
#include "engine/devices/armd_client.h"
#include "engine/devices/motion_service.h"
#include "engine/planning/planning_scene.h"
#include "engine/simrig/simulated_arm_backend.h"
#include "tests/support/eigen_matchers.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <thread>

namespace pomeseg::devices {
namespace {

using namespace std::chrono_literals;
using simrig::SimulatedArmBackend;

const robot::JointVector kNeutral = *robot::SawyerModel::namedPose("neutral");

/// A server on a free loopback port with the simulated Sawyer behind it, serving on a thread.
struct RunningServer {
  explicit RunningServer(ArmdServerOptions options = {}, double realTime = 0.0) {
    arm = std::make_shared<sim::SimulatedArm>();
    controller = std::make_shared<MotionService>(std::make_shared<SimulatedArmBackend>(arm, realTime),
                                                 planning::PlanningScene{});
    options.port = 0;
    server = std::make_unique<ArmdServer>(controller, options);
    thread = std::jthread([this](const std::stop_token& st) { server->serve(st); });
  }
  ~RunningServer() {
    thread.request_stop();
    thread.join();
  }
  [[nodiscard]] ArmdEndpoint endpoint() const { return {"127.0.0.1", server->port()}; }
  std::shared_ptr<sim::SimulatedArm> arm;
  std::shared_ptr<MotionService> controller;
  std::unique_ptr<ArmdServer> server;
  std::jthread thread;
};

/// Sends raw bytes and returns the reply text ("" when the server closed without one).
std::string rawExchange(const ArmdEndpoint& e, const std::string& bytes, std::chrono::milliseconds wait = 3000ms) {
  TcpSocket s = TcpSocket::connect(e.host, e.port, 1000ms);
  EXPECT_EQ(s.writeAll(bytes.data(), bytes.size(), std::chrono::steady_clock::now() + 1000ms), IoStatus::Ok);
  std::string reply;
  const FrameStatus status = readArmdMessage(s, reply, kArmdDefaultMaxMessage, wait, wait);
  return status == FrameStatus::Ok ? reply : std::string();
}

std::string framed(const std::string& json) {
  const auto n = static_cast<std::uint32_t>(json.size());
  std::string out{static_cast<char>(n >> 24U), static_cast<char>(n >> 16U), static_cast<char>(n >> 8U),
                  static_cast<char>(n)};
  return out + json;
}

TEST(ArmdServer, RoundTripStateMoveAndCanopy) {
  RunningServer running;
  ArmdClient client(running.endpoint());
  EXPECT_GT(client.ping(), 0.0);
  const ArmState state = client.state();
  EXPECT_APPROX_WITHIN(state.joints, kNeutral, 1e-9);
  EXPECT_EQ(state.backend, "simulated Sawyer");
  EXPECT_FALSE(state.moving);

  robot::JointVector target = kNeutral;
  target[0] += 0.3;
  target[5] -= 0.2;
  MoveRequest request;
  request.joints = target;
  request.planner = "ranked+rrt";
  const MoveResult moved = client.move(request);
  ASSERT_TRUE(moved.success) << moved.stage << ": " << moved.reason;
  EXPECT_EQ(moved.stage, "done");
  EXPECT_GT(moved.trajectoryDuration, 0.1);
  EXPECT_FALSE(moved.attempts.empty());
  EXPECT_LT((client.state().joints - target).cwiseAbs().maxCoeff(), 0.01);

  // A camera pose goal, with the canopy in front of the robot as an obstacle.
  std::vector<Eigen::Vector3f> canopy;
  for (float y = -0.6F; y <= 0.6F; y += 0.03F) {
    for (float z = -0.3F; z <= 0.6F; z += 0.03F) {
      canopy.emplace_back(0.85F, y, z);
    }
  }
  client.setCanopy(canopy, 0.03);
  MoveRequest toCamera;
  toCamera.camera = core::lookAt({0.42, 0.05, 0.3}, {1.2, 0.0, 0.3}, Eigen::Vector3d::UnitZ());
  const MoveResult cameraMove = client.move(toCamera);
  ASSERT_TRUE(cameraMove.success) << cameraMove.stage << ": " << cameraMove.reason;
  EXPECT_LT((client.state().camera.translation() - toCamera.camera->translation()).norm(), 0.01);

  // Targets inside the canopy are refused before anything moves.
  MoveRequest inside;
  inside.camera = core::lookAt({0.86, 0.0, 0.2}, {1.5, 0.0, 0.2}, Eigen::Vector3d::UnitZ());
  const robot::JointVector before = client.state().joints;
  const MoveResult refused = client.move(inside);
  EXPECT_FALSE(refused.success);
  EXPECT_EQ(refused.stage, "ik");
  EXPECT_APPROX_WITHIN(client.state().joints, before, 1e-12);
}

TEST(ArmdServer, PreviewsAMoveWithoutMovingThenFollowsThePreviewedPath) {
  RunningServer running;
  ArmdClient client(running.endpoint());
  robot::JointVector target = kNeutral;
  target[0] -= 0.4;
  target[3] += 0.3;
  MoveRequest preview;
  preview.joints = target;
  preview.execute = false;
  const MoveResult planned = client.move(preview);
  ASSERT_TRUE(planned.success) << planned.stage << ": " << planned.reason;
  EXPECT_EQ(planned.stage, "planned");
  ASSERT_GE(planned.path.size(), 2U);
  EXPECT_LT((planned.path.back() - target).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_GT(planned.trajectoryDuration, 0.1);
  EXPECT_APPROX_WITHIN(running.arm->joints(), kNeutral, 1e-12) << "a preview must not move the arm";

  MoveRequest follow;
  follow.path = planned.path;
  const MoveResult moved = client.move(follow);
  ASSERT_TRUE(moved.success) << moved.stage << ": " << moved.reason;
  EXPECT_EQ(moved.stage, "done");
  EXPECT_EQ(moved.planner, "given path");
  EXPECT_LT((running.arm->joints() - target).cwiseAbs().maxCoeff(), 0.01);

  // The same path again no longer starts at the arm: refused, the arm stays.
  const MoveResult replay = client.move(follow);
  EXPECT_FALSE(replay.success);
  EXPECT_EQ(replay.stage, "request");
  EXPECT_NE(replay.reason.find("does not start at the arm"), std::string::npos) << replay.reason;

  // A given path through an obstacle is refused by validation, never executed.
  const robot::JointVector here = running.arm->joints();
  robot::JointVector intoTheFloor = here;
  intoTheFloor[1] = 1.6;  // shoulder down: the hand goes through the floor
  intoTheFloor[3] = 0.0;
  MoveRequest bad;
  bad.path = {here, intoTheFloor};
  const MoveResult refused = client.move(bad);
  EXPECT_FALSE(refused.success);
  EXPECT_EQ(refused.stage, "validate") << refused.reason;
  EXPECT_APPROX_WITHIN(running.arm->joints(), here, 1e-9);
}

TEST(ArmdServer, StaysUpThroughTheHostileCorpusAndServesTheNextClient) {
  ArmdServerOptions options;
  options.maxMessageBytes = 1 << 16;
  options.messageTimeout = 300ms;
  RunningServer running(options);
  const ArmdEndpoint e = running.endpoint();
  // Malformed JSON, wrong types, unknown commands: an error reply on the same connection.
  for (const std::string bad : {"garbage", R"({"type":"explode"})", R"({"type":"move","joints":[1,2,3]})",
                                R"({"type":"move","joints":[0,0,0,0,0,0,1e999]})", R"({"type":"ping","id":"x"})"}) {
    const std::string reply = rawExchange(e, framed(bad));
    ASSERT_FALSE(reply.empty()) << bad;
    const auto j = nlohmann::json::parse(reply);
    EXPECT_FALSE(j["ok"].get<bool>());
    EXPECT_FALSE(j["error"].get<std::string>().empty());
  }
  // Oversized length prefix: refused without reading the body, connection closed.
  {
    const std::string reply = rawExchange(e, std::string("\x7f\xff\xff\xff", 4));
    ASSERT_FALSE(reply.empty());
    EXPECT_NE(reply.find("larger than"), std::string::npos) << reply;
  }
  // A half-sent message (header promises more than arrives): dropped after the message timeout.
  {
    const std::string reply = rawExchange(e, std::string("\x00\x00\x00\x40{\"type\"", 12), 2000ms);
    EXPECT_NE(reply.find("not completed"), std::string::npos) << reply;
  }
  // A client that connects and closes at once, and one that sends half a header then vanishes.
  { TcpSocket s = TcpSocket::connect(e.host, e.port, 1000ms); }
  {
    TcpSocket s = TcpSocket::connect(e.host, e.port, 1000ms);
    (void)s.writeAll("\x00\x00", 2, std::chrono::steady_clock::now() + 1000ms);
  }
  ArmdClient client(e);
  EXPECT_APPROX_WITHIN(client.state().joints, kNeutral, 1e-9);
  // The server counts a vanished client when its connection thread sees it go: on a loaded machine that may come
  // after the next client is served, so wait for it (bounded).
  ArmdServerStats stats = running.server->stats();
  for (int i = 0; i < 300 && (stats.rejected < 5U || stats.dropped < 2U); ++i) {
    std::this_thread::sleep_for(10ms);
    stats = running.server->stats();
  }
  EXPECT_GE(stats.rejected, 5U);
  EXPECT_GE(stats.dropped, 2U);
}

TEST(ArmdServer, ClosesIdleConnections) {
  ArmdServerOptions options;
  options.idleTimeout = 300ms;
  RunningServer running(options);
  TcpSocket s = TcpSocket::connect("127.0.0.1", running.server->port(), 1000ms);
  std::string reply;
  const auto start = std::chrono::steady_clock::now();
  const FrameStatus status = readArmdMessage(s, reply, 1024, 3000ms, 3000ms);
  EXPECT_EQ(status, FrameStatus::Closed);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2500ms);
}

TEST(ArmdServer, RequiresTheTokenWhenConfigured) {
  ArmdServerOptions options;
  options.token = "s3cret";
  RunningServer running(options);
  ArmdClient wrong(running.endpoint(), "guess");
  EXPECT_THROW((void)wrong.state(), core::InputError);
  ArmdClient none(running.endpoint());
  EXPECT_THROW((void)none.state(), core::InputError);
  ArmdClient right(running.endpoint(), "s3cret");
  EXPECT_APPROX_WITHIN(right.state().joints, kNeutral, 1e-9);
}

TEST(ArmdServer, ServesConcurrentClientsAndRefusesASecondMove) {
  RunningServer running({}, 1.0);  // real time: a move takes a while
  const ArmdEndpoint e = running.endpoint();
  std::atomic<int> states{0};
  std::atomic<int> failures{0};
  std::vector<std::jthread> readers;
  for (int c = 0; c < 4; ++c) {
    readers.emplace_back([&] {
      ArmdClient client(e);
      for (int i = 0; i < 20; ++i) {
        try {
          if (client.state().joints.allFinite()) {
            ++states;
          }
        } catch (const core::InputError&) {
          ++failures;
        }
      }
    });
  }
  robot::JointVector target = kNeutral;
  target[0] += 0.6;
  MoveResult first;
  std::jthread mover([&] {
    ArmdClient client(e);
    MoveRequest r;
    r.joints = target;
    first = client.move(r);
  });
  // While the first move runs, a second one is refused as busy.
  std::this_thread::sleep_for(400ms);
  ArmdClient other(e);
  MoveRequest second;
  second.joints = kNeutral;
  const MoveResult busy = other.move(second);
  EXPECT_FALSE(busy.success);
  EXPECT_NE(busy.reason.find("busy"), std::string::npos) << busy.reason;
  mover.join();
  readers.clear();
  EXPECT_TRUE(first.success) << first.reason;
  EXPECT_EQ(states.load(), 80);
  EXPECT_EQ(failures.load(), 0);
}

TEST(ArmdServer, StopFromAnotherClientPreemptsAMove) {
  RunningServer running({}, 1.0);
  const ArmdEndpoint e = running.endpoint();
  robot::JointVector target = kNeutral;
  target[0] += 1.2;
  MoveResult result;
  std::jthread mover([&] {
    ArmdClient client(e);
    MoveRequest r;
    r.joints = target;
    r.speedScale = 0.2;
    result = client.move(r);
  });
  std::this_thread::sleep_for(800ms);
  ArmdClient(e).stop();
  mover.join();
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.stage, "execute");
  EXPECT_NE(result.reason.find("reempted"), std::string::npos) << result.reason;
  EXPECT_GT((ArmdClient(e).state().joints - target).cwiseAbs().maxCoeff(), 0.05);
}

TEST(ArmdClient, ReportsALostServerAndReconnectsToANewOne) {
  ArmdEndpoint endpoint;
  {
    RunningServer first;
    endpoint = first.endpoint();
    ArmdClient client(endpoint);
    EXPECT_NO_THROW((void)client.state());
  }
  ArmdClient client(endpoint);
  try {
    (void)client.state();
    FAIL() << "no server, yet state() succeeded";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pomeseg-armd"), std::string::npos) << e.what();
  }
  ArmdServerOptions options;
  options.port = endpoint.port;
  auto arm = std::make_shared<sim::SimulatedArm>();
  auto controller =
      std::make_shared<MotionService>(std::make_shared<SimulatedArmBackend>(arm), planning::PlanningScene{});
  options.port = endpoint.port;
  ArmdServer again(controller, options);
  std::jthread serving([&](const std::stop_token& st) { again.serve(st); });
  EXPECT_NO_THROW((void)client.state());
}

}  // namespace
}  // namespace pomeseg::devices
