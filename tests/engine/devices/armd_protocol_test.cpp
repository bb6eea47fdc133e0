#include "engine/devices/armd_protocol.h"

#include "engine/core/error.h"
#include "tests/support/eigen_matchers.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace pomeseg::devices {
namespace {

TEST(ArmdProtocol, ParsesEveryCommand) {
  EXPECT_EQ(parseArmdRequest(R"({"type":"ping"})").command, ArmdCommand::Ping);
  const ArmdRequest state = parseArmdRequest(R"({"type":"get_state","id":7,"token":"s3cret"})");
  EXPECT_EQ(state.command, ArmdCommand::GetState);
  EXPECT_EQ(state.id, 7);
  EXPECT_EQ(state.token, "s3cret");
  EXPECT_EQ(parseArmdRequest(R"({"type":"stop"})").command, ArmdCommand::Stop);
  const ArmdRequest move = parseArmdRequest(
      R"({"type":"move","camera":{"position":[0.4,0,0.3],"orientation":[0,0.7071068,0,0.7071068]},"planner":"chomp","timeout":1.5,"speed_scale":0.25})");
  ASSERT_TRUE(move.move.camera.has_value());
  EXPECT_NEAR(move.move.camera->translation().x(), 0.4, 1e-12);
  EXPECT_EQ(move.move.planner, "chomp");
  EXPECT_DOUBLE_EQ(move.move.timeout, 1.5);
  EXPECT_DOUBLE_EQ(move.move.speedScale, 0.25);
  const ArmdRequest joints = parseArmdRequest(R"({"type":"move","joints":[0,-1.18,0,2.18,0,0.57,3.3161]})");
  ASSERT_TRUE(joints.move.joints.has_value());
  EXPECT_DOUBLE_EQ((*joints.move.joints)[6], 3.3161);
  const ArmdRequest canopy =
      parseArmdRequest(R"({"type":"set_canopy","voxel":0.03,"centres":[[0.8,0,0.1],[0.8,0.03,0.1]]})");
  ASSERT_EQ(canopy.canopy.size(), 2U);
  EXPECT_FLOAT_EQ(canopy.canopy[1].y(), 0.03F);
}

TEST(ArmdProtocol, RequestJsonRoundTrips) {
  ArmdRequest r;
  r.command = ArmdCommand::Move;
  r.id = 42;
  r.token = "abc";
  r.move.camera = core::lookAt({0.42, 0.1, 0.3}, {1.2, 0.0, 0.3}, Eigen::Vector3d::UnitZ());
  r.move.planner = "ranked";
  r.move.timeout = 0.7;
  const ArmdRequest back = parseArmdRequest(armdRequestJson(r).dump());
  EXPECT_EQ(back.id, 42);
  EXPECT_EQ(back.token, "abc");
  EXPECT_EQ(back.move.planner, "ranked");
  ASSERT_TRUE(back.move.camera.has_value());
  EXPECT_APPROX_WITHIN(*back.move.camera, *r.move.camera, 1e-9);

  // A previewed path to follow, and a plan-only request.
  ArmdRequest follow;
  follow.command = ArmdCommand::Move;
  follow.move.path = {robot::JointVector::Zero(), robot::JointVector::Constant(0.1), robot::JointVector::Constant(0.2)};
  const ArmdRequest followBack = parseArmdRequest(armdRequestJson(follow).dump());
  ASSERT_EQ(followBack.move.path.size(), 3U);
  EXPECT_APPROX(followBack.move.path[2], follow.move.path[2]);
  EXPECT_TRUE(followBack.move.execute);
  EXPECT_FALSE(followBack.move.joints || followBack.move.camera);
  ArmdRequest planOnly = r;
  planOnly.move.execute = false;
  EXPECT_FALSE(parseArmdRequest(armdRequestJson(planOnly).dump()).move.execute);

  ArmState s;
  s.joints << 0.1, -1.0, 0.2, 2.0, -0.3, 0.5, 3.0;
  s.camera = *r.move.camera;
  s.moving = true;
  s.backend = "simulated Sawyer";
  const ArmState sBack = armStateFromJson(armStateJson(s));
  EXPECT_APPROX(sBack.joints, s.joints);
  EXPECT_APPROX_WITHIN(sBack.camera, s.camera, 1e-9);
  EXPECT_TRUE(sBack.moving);

  MoveResult m;
  m.success = false;
  m.stage = "plan";
  m.reason = "every optimiser failed";
  m.attempts.push_back({"chomp", false, false, 0.12, "right_l5 with the environment"});
  m.planMs = 120.0;
  nlohmann::json j = moveResultJson(m);
  j["ok"] = false;
  const MoveResult mBack = moveResultFromJson(j);
  EXPECT_FALSE(mBack.success);
  EXPECT_EQ(mBack.stage, "plan");
  ASSERT_EQ(mBack.attempts.size(), 1U);
  EXPECT_EQ(mBack.attempts[0].reason, "right_l5 with the environment");
  EXPECT_DOUBLE_EQ(mBack.planMs, 120.0);
}

/// The hostile corpus: every entry must be refused with a reason, never crash or be accepted.
const std::vector<std::string>& hostileCorpus() {
  static const std::vector<std::string> corpus{
      "",
      "not json",
      "{",
      "[]",
      "null",
      "42",
      R"("move")",
      R"({})",
      R"({"type":5})",
      R"({"type":"explode"})",
      R"({"type":"ping","extra":1})",
      R"({"type":"ping","id":"seven"})",
      R"({"type":"ping","id":1.5})",
      R"({"type":"ping","token":7})",
      R"({"type":"move"})",
      R"({"type":"move","joints":[0,0,0,0,0,0]})",
      R"({"type":"move","joints":[0,0,0,0,0,0,0,0]})",
      R"({"type":"move","joints":[0,0,0,0,0,0,"x"]})",
      R"({"type":"move","joints":[0,0,0,0,0,0,1e999]})",
      R"({"type":"move","joints":[0,0,0,0,0,0,NaN]})",
      R"({"type":"move","joints":[0,0,0,0,0,0,1e300]})",
      R"({"type":"move","joints":{"a":1}})",
      R"({"type":"move","joints":[0,0,0,0,0,0,0],"camera":{"position":[0,0,0],"orientation":[0,0,0,1]}})",
      R"({"type":"move","camera":{"position":[0,0,0]}})",
      R"({"type":"move","camera":{"position":[0,0,0],"orientation":[0,0,0,0]}})",
      R"({"type":"move","camera":{"position":[0,0,0],"orientation":[0,0,0,2]}})",
      R"({"type":"move","camera":{"position":[0,0,100],"orientation":[0,0,0,1]}})",
      R"({"type":"move","camera":{"position":[0,0,0],"orientation":[0,0,0,1],"scale":2}})",
      R"({"type":"move","camera":"here"})",
      R"({"type":"move","joints":[0,0,0,0,0,0,0],"planner":"teleport"})",
      R"({"type":"move","joints":[0,0,0,0,0,0,0],"planner":3})",
      R"({"type":"move","joints":[0,0,0,0,0,0,0],"timeout":-1})",
      R"({"type":"move","joints":[0,0,0,0,0,0,0],"timeout":0})",
      R"({"type":"move","joints":[0,0,0,0,0,0,0],"timeout":1e9})",
      R"({"type":"move","joints":[0,0,0,0,0,0,0],"timeout":"1"})",
      R"({"type":"move","joints":[0,0,0,0,0,0,0],"speed_scale":2})",
      R"({"type":"move","joints":[0,0,0,0,0,0,0],"speed_scale":0})",
      R"({"type":"move","path":[]})",
      R"({"type":"move","path":[[0,0,0,0,0,0,0]]})",
      R"({"type":"move","path":[[0,0,0,0,0,0,0],[0,0,0,0,0,0]]})",
      R"({"type":"move","path":[[0,0,0,0,0,0,0],[0,0,0,0,0,0,NaN]]})",
      R"({"type":"move","path":"there"})",
      R"({"type":"move","path":[[0,0,0,0,0,0,0],[0,0,0,0,0,0,0]],"joints":[0,0,0,0,0,0,0]})",
      R"({"type":"move","joints":[0,0,0,0,0,0,0],"execute":"no"})",
      R"({"type":"move","joints":[0,0,0,0,0,0,0],"execute":0})",
      R"({"type":"set_canopy"})",
      R"({"type":"set_canopy","voxel":0.03})",
      R"({"type":"set_canopy","voxel":0,"centres":[]})",
      R"({"type":"set_canopy","voxel":0.03,"centres":[[1,2]]})",
      R"({"type":"set_canopy","voxel":0.03,"centres":[[1,2,"3"]]})",
      R"({"type":"set_canopy","voxel":0.03,"centres":[[1,2,1e6]]})",
      R"({"type":"set_canopy","voxel":0.03,"centres":{"x":1}})",
      std::string("{\"type\":\"ping\"}\0trailing", 25),
      std::string(200, '['),
  };
  return corpus;
}

TEST(ArmdProtocol, RefusesEveryHostileRequestWithAReason) {
  for (const auto& text : hostileCorpus()) {
    try {
      (void)parseArmdRequest(text);
      ADD_FAILURE() << "accepted: " << text.substr(0, 120);
    } catch (const ProtocolError& e) {
      EXPECT_GT(std::string(e.what()).size(), 5U) << text.substr(0, 120);
    }
  }
}

TEST(ArmdProtocol, RefusesAPathLongerThanTheCap) {
  std::string text = R"({"type":"move","path":[)";
  for (std::size_t i = 0; i <= kArmdMaxPathPoints; ++i) {
    text += std::string(i == 0 ? "" : ",") + "[0,0,0,0,0,0,0]";
  }
  text += "]}";
  EXPECT_THROW((void)parseArmdRequest(text), ProtocolError);
}

TEST(ArmdProtocol, RefusesAHugeCanopy) {
  std::string text = R"({"type":"set_canopy","voxel":0.03,"centres":[)";
  for (int i = 0; i < 500001; ++i) {
    text += i == 0 ? "[0,0,0]" : ",[0,0,0]";
  }
  text += "]}";
  EXPECT_THROW((void)parseArmdRequest(text), ProtocolError);
}

TEST(ArmdEndpoint, ParsesHostAndPortAndRefusesGarbage) {
  const ArmdEndpoint e = ArmdEndpoint::parse("127.0.0.1:4000", "--armd");
  EXPECT_EQ(e.host, "127.0.0.1");
  EXPECT_EQ(e.port, 4000);
  EXPECT_EQ(ArmdEndpoint::parse(":5000", "--armd").host, "127.0.0.1");
  for (const char* bad : {"localhost", "host:", "host:abc", "host:99999", "host:-1", "host:123456"}) {
    EXPECT_THROW((void)ArmdEndpoint::parse(bad, "--armd"), core::InputError) << bad;
  }
}

TEST(ArmdTokenFile, ReadsTheFirstLineAndRefusesMissingOrEmptyFiles) {
  const test::TempDir dir;
  test::writeFile(dir.path() / "token", "  s3cret \nignored\n");
  EXPECT_EQ(readTokenFile((dir.path() / "token").string()), "s3cret");
  test::writeFile(dir.path() / "empty", "\n");
  EXPECT_THROW((void)readTokenFile((dir.path() / "empty").string()), core::InputError);
  EXPECT_THROW((void)readTokenFile((dir.path() / "missing").string()), core::InputError);
}

}  // namespace
}  // namespace pomeseg::devices
