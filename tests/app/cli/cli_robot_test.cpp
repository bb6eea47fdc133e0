#include "tests/app/cli/cli_test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pomeseg::test {
namespace {

nlohmann::json fkJson(const std::vector<std::string>& joints) {
  std::vector<std::string> args = {"robot", "fk", "--json"};
  args.insert(args.end(), joints.begin(), joints.end());
  const ProcessResult r = runCli(args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

// docs/hardware.md, "Forward-kinematics check values": the reference values, to 1 mm.
TEST(CliRobotFk, AllZeroReference) {
  const auto j = fkJson({"0", "0", "0", "0", "0", "0", "0"});
  EXPECT_NEAR(j["position"][0].get<double>(), 1.0155, 1e-3);
  EXPECT_NEAR(j["position"][1].get<double>(), 0.1603, 1e-3);
  EXPECT_NEAR(j["position"][2].get<double>(), 0.317, 1e-3);
  EXPECT_NEAR(j["z_axis"][0].get<double>(), 1.0, 1e-3);
  EXPECT_EQ(j["link"], "right_hand");
  EXPECT_EQ(j["frame"], "base");
  EXPECT_EQ(j["within_limits"], true);
}

TEST(CliRobotFk, NeutralReference) {
  const auto j = fkJson({"0", "-1.18", "0", "2.18", "0", "0.57", "3.3161"});
  EXPECT_NEAR(j["position"][0].get<double>(), 0.4496, 1e-3);
  EXPECT_NEAR(j["position"][1].get<double>(), 0.1603, 1e-3);
  EXPECT_NEAR(j["position"][2].get<double>(), 0.2158, 1e-3);
  EXPECT_NEAR(j["z_axis"][2].get<double>(), -1.0, 2e-3);
}

TEST(CliRobotFk, HumanReadableOutput) {
  const ProcessResult r = runCli({"robot", "fk", "0", "0", "0", "0", "0", "0", "0"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("position:    1.0155 0.1603 0.3170 m"), std::string::npos) << r.out;
}

TEST(CliRobotFk, OutOfLimitJointsWarnButStillAnswer) {
  const ProcessResult r = runCli({"robot", "fk", "--json", "0", "0", "0", "3.5", "0", "0", "0"});
  ASSERT_EQ(r.exitCode, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["within_limits"], false);
  ASSERT_EQ(r.errLines().size(), 1U);
  EXPECT_NE(r.errLines()[0].find("right_j3"), std::string::npos);
}

TEST(CliRobotFk, BadJointValues) {
  expectCliError({"robot", "fk", "0", "0", "0"}, {"Q"});
  expectCliError({"robot", "fk", "0", "0", "0", "zero", "0", "0", "0"}, {"zero"});
  expectCliError({"robot", "fk", "0", "0", "0", "nan", "0", "0", "0"}, {"right_j3", "not a finite number"});
  expectCliError({"robot", "fk", "--frame", "elbow", "0", "0", "0", "0", "0", "0", "0"}, {"--frame", "elbow"});
}

TEST(CliRobotIk, RoundTripsThroughFk) {
  const ProcessResult ik =
      runCli({"robot", "ik", "--json", "--frame", "camera", "--pose", "0.42 0.1 0.4 -0.5 0.5 -0.5 0.5"});
  ASSERT_EQ(ik.exitCode, 0) << ik.err;
  const auto solution = nlohmann::json::parse(ik.out);
  std::vector<std::string> args = {"robot", "fk", "--json", "--frame", "camera"};
  for (const auto& q : solution["joints"]) {
    args.push_back(std::to_string(q.get<double>()));
  }
  const ProcessResult fk = runCli(args);
  ASSERT_EQ(fk.exitCode, 0) << fk.err;
  const auto pose = nlohmann::json::parse(fk.out);
  EXPECT_NEAR(pose["position"][0].get<double>(), 0.42, 1e-4);
  EXPECT_NEAR(pose["position"][1].get<double>(), 0.1, 1e-4);
  EXPECT_NEAR(pose["position"][2].get<double>(), 0.4, 1e-4);
}

TEST(CliRobotIk, UnreachableAndMalformedPoses) {
  expectCliError({"robot", "ik", "--pose", "3 0 0 0 0 0 1"}, {"--pose", "no joint solution"});
  expectCliError({"robot", "ik", "--pose", "0.4 0 0.4 0 0 0 2"}, {"--pose", "unit quaternion"});
  expectCliError({"robot", "ik", "--pose", "0.4 0 0.4"}, {"--pose"});
}

}  // namespace
}  // namespace pomeseg::test
