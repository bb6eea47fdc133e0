// Workcell files: every obstacle kind read back as written (distances agree), and every kind of bad file refused with
// the file's name and the entry at fault.
#include "engine/planning/workcell.h"

#include "engine/core/error.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pomeseg::planning {
namespace {

constexpr const char* kCell = R"({"format": "pomeseg-workcell", "version": 1, "floor_z": -0.92,
  "description": "a test cell",
  "obstacles": [
    {"type": "box", "name": "wall", "centre": [1.5, 0, 0], "size": [0.2, 4, 3], "rpy_deg": [0, 0, 30]},
    {"type": "cylinder", "name": "post", "a": [0.8, 0.5, -0.9], "b": [0.8, 0.5, 1.2], "radius": 0.04},
    {"type": "sphere", "centre": [0.5, -0.5, 0.2], "radius": 0.1}]})";

TEST(Workcell, ReadsEveryObstacleKindAndRoundTrips) {
  const PlanningScene cell = workcellFromJson(nlohmann::json::parse(kCell), "cell.json");
  ASSERT_EQ(cell.obstacles.size(), 3U);
  EXPECT_EQ(cell.floorZ, -0.92);
  EXPECT_EQ(cell.obstacles[0].kind, Obstacle::Kind::Box);
  EXPECT_EQ(cell.obstacles[1].kind, Obstacle::Kind::Capsule);
  EXPECT_NEAR(cell.obstacles[2].signedDistance({0.5, -0.5, 0.2}), -0.1, 1e-12);
  EXPECT_NEAR(cell.obstacles[1].signedDistance({0.9, 0.5, 0.0}), 0.06, 1e-12);
  const PlanningScene again = workcellFromJson(workcellToJson(cell), "again");
  ASSERT_EQ(again.obstacles.size(), cell.obstacles.size());
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(1.4, 0.2, 0.1), Eigen::Vector3d(0.7, 0.4, 0.0),
                                   Eigen::Vector3d(1.55, -1.0, 1.0), Eigen::Vector3d(0.2, 0.0, -0.5)}) {
    EXPECT_NEAR(again.signedDistance(x), cell.signedDistance(x), 1e-9) << x.transpose();
  }
}

TEST(Workcell, BadFilesNameTheFileAndTheEntry) {
  const pomeseg::test::TempDir dir;
  const auto expectError = [&](const std::string& text, const std::string& part) {
    pomeseg::test::writeFile(dir / "cell.json", text);
    try {
      (void)readWorkcell(dir / "cell.json");
      ADD_FAILURE() << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("cell.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  const std::string head = R"({"format": "pomeseg-workcell", "version": 1, "floor_z": -0.9, "obstacles": )";
  expectError("", "JSON");
  expectError(std::string(kCell).substr(0, 90), "JSON");
  expectError(R"({"format": "something", "version": 1})", "not a workcell");
  expectError(R"({"format": "pomeseg-workcell", "version": 7, "floor_z": 0, "obstacles": []})", "version 7");
  expectError(R"({"format": "pomeseg-workcell", "version": 1, "obstacles": []})", "floor_z");
  expectError(R"({"format": "pomeseg-workcell", "version": 1, "floor_z": 0})", "obstacles");
  expectError(R"({"format": "pomeseg-workcell", "version": 1, "floor_z": 0, "obstacles": [], "walls": 2})", "walls");
  expectError(head + R"([{"type": "cone", "centre": [0, 0, 0]}]})", "cone");
  expectError(head + R"([{"type": "box", "centre": [0, 0], "size": [1, 1, 1]}]})", "obstacle 0");
  expectError(head + R"([{"type": "box", "centre": [0, 0, 0], "size": [1, -1, 1]}]})", "positive");
  expectError(head + R"([{"type": "sphere", "centre": [0, 0, 1e9], "radius": 1}]})", "finite");
  expectError(head + R"([{"type": "sphere", "centre": [0, 0, 0], "radius": 0}]})", "radius");
  expectError(head + R"([{"type": "cylinder", "a": [0, 0, 0], "b": [0, 0, 1], "radius": 0.1, "colour": 3}]})",
              "colour");
  expectError(head + R"([3]})", "obstacle 0");
  try {
    (void)readWorkcell(dir / "missing.json");
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pomeseg::planning
