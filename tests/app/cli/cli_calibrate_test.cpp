// pomeseg-cli calibrate hand-eye end to end: a simulated calibration session, the mount file it writes, scans that
// use it, and every bad input.
#include "engine/io/json_file.h"
#include "engine/robot/mount_file.h"
#include "tests/app/cli/cli_test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pomeseg::test {
namespace {

/// A board session of the simulated cell `seed`, whose camera sits 10 mm and 2° off the nominal mount.
std::filesystem::path boardSession(const TempDir& dir, int views = 12) {
  const std::filesystem::path session = dir / "board";
  const ProcessResult r = runCli({"simulate", "--scene", (datasets() / "scenes" / "calibration-board.json").string(),
                                  "--views", std::to_string(views), "--roll-deg", "25", "--mount-error", "10,2",
                                  "--joint-offset-deg", "0", "--seed", "7", "--out", session.string(), "--quiet"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return session;
}

TEST(CliCalibrate, RecoversTheSimulatedMountAndWritesAMountFile) {
  const TempDir dir;
  const std::filesystem::path session = boardSession(dir);
  const ProcessResult r = runCli({"calibrate", "hand-eye", "--session", session.string(), "--board",
                                  "chessboard:9x6:0.03", "--out", (dir / "mount.json").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(r.out);
  const nlohmann::json& c = summary["calibration"];
  EXPECT_EQ(c["views_used"], 12);
  EXPECT_EQ(c["board"], "chessboard:9x6:0.03");
  EXPECT_LT(c["error_against_simulated_truth"]["translation_mm"].get<double>(), 2.0) << c.dump();
  EXPECT_LT(c["error_against_simulated_truth"]["rotation_deg"].get<double>(), 0.2) << c.dump();
  EXPECT_GT(c["change_from_recorded_mount"]["translation_mm"].get<double>(), 5.0) << "the nominal mount was 10 mm off";
  std::vector<std::string> methods;
  for (const auto& m : c["methods"]) {
    methods.push_back(m["method"]);
    EXPECT_TRUE(m.contains("reprojection_px") && m.contains("board_spread_mm")) << m.dump();
  }
  for (const char* name : {"tsai", "park", "daniilidis"}) {
    EXPECT_NE(std::find(methods.begin(), methods.end(), name), methods.end()) << name << " is compared";
  }
  const robot::MountRecord written = robot::readMountFile(dir / "mount.json");
  EXPECT_EQ(written.source, "calibrate hand-eye");
  EXPECT_EQ(written.calibration["views_used"], 12);

  // The human-readable report: a table of methods, the chosen one marked.
  const ProcessResult text =
      runCli({"calibrate", "hand-eye", "--session", session.string(), "--board", "chessboard:9x6:0.03", "--quiet"});
  ASSERT_EQ(text.exitCode, 0) << text.err;
  EXPECT_NE(text.out.find("<- chosen"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("daniilidis"), std::string::npos) << text.out;
}

TEST(CliCalibrate, ScansWithTheCalibratedMountStartFromBetterPoses) {
  const TempDir dir;
  const std::filesystem::path board = boardSession(dir);
  ASSERT_EQ(runCli({"calibrate", "hand-eye", "--session", board.string(), "--board", "chessboard:9x6:0.03", "--out",
                    (dir / "mount.json").string(), "--quiet"})
                .exitCode,
            0);
  robot::writeMountFile(dir / "nominal.json", robot::MountRecord{});
  // The same cell (seed 7) scanning the trellis: its recorded joints re-composed with each mount.
  const std::filesystem::path trellis = dir / "trellis";
  ASSERT_EQ(runCli({"simulate", "--preset", "trellis-demo", "--views", "3", "--mount-error", "10,2",
                    "--joint-offset-deg", "0", "--seed", "7", "--out", trellis.string(), "--quiet"})
                .exitCode,
            0);
  double prior[2] = {0.0, 0.0};
  int k = 0;
  for (const char* mount : {"nominal.json", "mount.json"}) {
    const std::filesystem::path run = dir / (std::string("run-") + mount);
    const ProcessResult r = runCli({"scan", "--session", trellis.string(), "--mount", (dir / mount).string(),
                                    "--sweeps", "20", "--out", run.string(), "--json", "--quiet"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json report = io::readJsonFile(run / "report.json");
    prior[k++] = report["registration_summary"]["median_error_prior"]["translation_mm"].get<double>();
    EXPECT_EQ(report["input"]["mount_file"], (dir / mount).string()) << "the run records the mount it used";
  }
  std::cout << "[ measured ] median prior pose error: nominal mount " << prior[0] << " mm, calibrated " << prior[1]
            << " mm\n";
  EXPECT_GT(prior[0], 5.0);
  EXPECT_LT(prior[1], 2.0);
  EXPECT_LT(prior[1], prior[0] / 3.0);
}

TEST(CliCalibrate, BadInputIsOneClearLine) {
  const TempDir dir;
  const std::filesystem::path session = boardSession(dir, 4);
  const std::string s = session.string();
  expectCliError({"calibrate", "hand-eye", "--session", s, "--board", "chessboard:9x6"}, {"--board", "not a board"});
  expectCliError({"calibrate", "hand-eye", "--session", s, "--board", "chessboard:9x6:30"}, {"not millimetres"});
  expectCliError({"calibrate", "hand-eye", "--session", (dir / "none").string(), "--board", "chessboard:9x6:0.03"},
                 {"none"});
  // The wrong board: no view finds it.
  const ProcessResult wrong =
      runCli({"calibrate", "hand-eye", "--session", s, "--board", "chessboard:7x5:0.03", "--quiet"});
  EXPECT_NE(wrong.exitCode, 0);
  EXPECT_NE(wrong.err.find("found in 0 view(s)"), std::string::npos) << wrong.err;
  // A mount file that is not one, for a scan.
  writeFile(dir / "bad-mount.json", R"({"format": "pomeseg-mount", "version": 1, "translation_m": [0, 0]})");
  expectCliError(
      {"scan", "--session", s, "--mount", (dir / "bad-mount.json").string(), "--out", (dir / "run").string()},
      {"bad-mount.json", "translation_m"});
  expectCliError({"calibrate", "hand-eye", "--board", "chessboard:9x6:0.03"}, {"--session"});
}

}  // namespace
}  // namespace pomeseg::test
