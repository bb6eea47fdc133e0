// pomeseg-cli bench planners, active scans (farthest / information), and scans through pomeseg-armd.
#include "engine/robot/mount_file.h"
#include "tests/app/cli/cli_test_helpers.h"
#include "tests/support/background_process.h"

#include <nlohmann/json.hpp>

#include <csignal>
#include <iostream>
#include <sstream>
#include <thread>

namespace pomeseg::test {
namespace {

std::vector<nlohmann::json> jsonLines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) {
      lines.push_back(nlohmann::json::parse(line));
    }
  }
  return lines;
}

/// pomeseg-armd on a free port; returns the port from its first line.
struct Armd {
  explicit Armd(std::vector<std::string> extra = {}, const std::string& listen = "127.0.0.1:0") {
    std::vector<std::string> args{"--listen", listen, "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    process = std::make_unique<BackgroundProcess>(program("pomeseg-armd"), args);
    const auto line = process->readLine(std::chrono::seconds(20));
    if (!line) {
      ADD_FAILURE() << "pomeseg-armd did not start";
      return;
    }
    const auto colon = line->find("127.0.0.1:");
    port = std::stoi(line->substr(colon + 10));
    firstLine = *line;
  }
  std::unique_ptr<BackgroundProcess> process;
  int port = 0;
  std::string firstLine;
};

TEST(CliBenchPlanners, ReportsEveryPlannerAsJson) {
  const ProcessResult r =
      runCli({"bench", "planners", "--targets", "6", "--seed", "2", "--planners", "chomp", "ranked+rrt", "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto lines = jsonLines(r.out);
  ASSERT_EQ(lines.size(), 3U) << r.out;
  EXPECT_EQ(lines[0]["type"], "setup");
  EXPECT_GT(lines[0]["reachable_candidates"].get<int>(), 6);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["type"], "planner");
    EXPECT_EQ(lines[i]["targets"].get<int>(), 6);
    const auto successes = lines[i]["successes"].get<int>();
    EXPECT_NEAR(lines[i]["success_rate"].get<double>(), successes / 6.0, 1e-12);
    EXPECT_EQ(lines[i]["failures"].size(), static_cast<std::size_t>(6 - successes)) << "each failure with its reason";
    // A target whose straight joint-space line is free is planned by every optimiser.
    EXPECT_GE(successes, lines[0]["straight_line_valid"].get<int>()) << lines[i]["planner"];
    EXPECT_GT(lines[i]["mean_s"].get<double>(), 0.0);
    // Every executed path checked against the true scene: none touches a post, wire, the floor or the wall.
    EXPECT_EQ(lines[i]["paths_checked"].get<int>(), successes);
    EXPECT_EQ(lines[i]["fixed_contacts"].get<int>(), 0) << lines[i]["contacts"].dump();
    std::cout << "[ measured ] " << lines[i]["planner"] << ": canopy contacts " << lines[i]["canopy_contacts"] << " of "
              << lines[i]["paths_checked"] << " (canopy known to the planner)\n";
  }
  EXPECT_EQ(lines[2]["planner"], "ranked+rrt");
  EXPECT_DOUBLE_EQ(lines[2]["success_rate"].get<double>(), 1.0);
}

TEST(CliBenchPlanners, WithTheCanopyUnknownPathsStillMissEveryFixedObstacle) {
  const ProcessResult r = runCli(
      {"bench", "planners", "--targets", "6", "--seed", "3", "--planners", "ranked+rrt", "--canopy-unknown", "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto lines = jsonLines(r.out);
  ASSERT_EQ(lines.size(), 2U) << r.out;
  EXPECT_EQ(lines[0]["canopy"], "unknown");
  EXPECT_EQ(lines[0]["canopy_voxels"].get<int>(), 0);
  EXPECT_EQ(lines[1]["fixed_contacts"].get<int>(), 0) << lines[1]["contacts"].dump();
  const double rate = lines[1]["canopy_contact_rate"].get<double>();
  EXPECT_GE(rate, 0.0);
  EXPECT_LE(rate, 1.0);
  std::cout << "[ measured ] ranked+rrt, canopy unknown: " << lines[1]["canopy_contacts"] << " of "
            << lines[1]["paths_checked"] << " executed paths touch the canopy\n";
}

TEST(CliBenchPlanners, RefusesAnUnknownPlanner) {
  const ProcessResult r = runCli({"bench", "planners", "--planners", "teleport"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("teleport"), std::string::npos) << r.err;
}

TEST(CliActiveScan, InformationSelectionScansAndRecordsItsMoves) {
  const TempDir dir;
  const ProcessResult r =
      runCli({"scan", "--preset", "trellis-demo", "--views", "3", "--seed", "3", "--selection", "information",
              "--sweeps", "40", "--out", (dir.path() / "run").string(), "--json", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto summary = jsonLines(r.out).at(0);
  EXPECT_EQ(summary["views_used"].get<int>(), 3);
  EXPECT_GT(summary["apples"].get<int>(), 2);
  const nlohmann::json report = nlohmann::json::parse(readFile(dir.path() / "run" / "report.json"));
  const auto& input = report["input"];
  EXPECT_EQ(input["selection"], "information");
  ASSERT_EQ(input["moves"].size(), 2U);
  for (const auto& m : input["moves"]) {
    EXPECT_FALSE(m["planner"].get<std::string>().empty());
    EXPECT_GT(m["trajectory_s"].get<double>(), 0.0);
    // Each view's interim posterior (the second continues the first's chains) and how long the update took.
    EXPECT_GT(m["posterior_ms"].get<double>(), 0.0) << m.dump();
    EXPECT_EQ(m["posterior_continued"].get<bool>(), m["view"].get<int>() > 1) << m.dump();
    std::cout << "[ measured ] view " << m["view"] << ": interim posterior updated in " << m["posterior_ms"] << " ms\n";
  }
  // The final segmentation continued the streamed posterior: a third of the burn-in, as many kept sweeps.
  EXPECT_TRUE(summary["segmentation_continued"].get<bool>()) << summary.dump();
  const nlohmann::json seg = nlohmann::json::parse(readFile(dir.path() / "run" / "segmentation.json"));
  EXPECT_TRUE(seg["samples"]["continued"].get<bool>());
  EXPECT_LT(seg["samples"]["sweeps"].get<int>(), 40) << seg["samples"].dump();
}

TEST(CliActiveScan, AStreamedPosteriorIsContinuedByTheFinalSegmentationInAnySelectionMode) {
  const TempDir dir;
  const auto scan = [&](const std::string& name, bool stream) {
    std::vector<std::string> args{"scan",
                                  "--preset",
                                  "trellis-demo",
                                  "--views",
                                  "2",
                                  "--seed",
                                  "5",
                                  "--sweeps",
                                  "60",
                                  "--out",
                                  (dir.path() / name).string(),
                                  "--json",
                                  "--quiet"};
    if (stream) {
      args.emplace_back("--stream-posterior");
    }
    const ProcessResult r = runCli(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return r.exitCode == 0 ? jsonLines(r.out).at(0) : nlohmann::json::object();
  };
  const nlohmann::json fresh = scan("fresh", false);
  const nlohmann::json streamed = scan("streamed", true);
  ASSERT_FALSE(fresh.empty());
  ASSERT_FALSE(streamed.empty());
  EXPECT_FALSE(fresh["segmentation_continued"].get<bool>());
  EXPECT_TRUE(streamed["segmentation_continued"].get<bool>());
  const nlohmann::json report = nlohmann::json::parse(readFile(dir.path() / "streamed" / "report.json"));
  ASSERT_EQ(report["input"]["moves"].size(), 1U);
  EXPECT_GT(report["input"]["moves"][0]["posterior_ms"].get<double>(), 0.0);
  // Continuing reaches the same kind of answer: a streamed scan finds apples like a fresh one (the scans' maps
  // differ a little, the planners run against the clock).
  EXPECT_GT(streamed["apples"].get<int>(), 0);
  EXPECT_NEAR(streamed["apples"].get<int>(), fresh["apples"].get<int>(), 3);
  std::cout << "[ measured ] final segmentation " << streamed["segmentation_seconds"] << " s continued, "
            << fresh["segmentation_seconds"] << " s fresh\n";
}

TEST(CliArmd, ScanDrivesTheArmThroughArmdAndFailsCleanlyWhenItDies) {
  {
    Armd armd;
    const TempDir dir;
    const ProcessResult r =
        runCli({"scan", "--preset", "trellis-demo", "--views", "3", "--seed", "1", "--sweeps", "30", "--armd",
                "127.0.0.1:" + std::to_string(armd.port), "--out", (dir.path() / "run").string(), "--quiet"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json report = nlohmann::json::parse(readFile(dir.path() / "run" / "report.json"));
    EXPECT_NE(report["input"]["arm"].get<std::string>().find("pomeseg-armd at 127.0.0.1:"), std::string::npos);
  }
  // Killed mid-scan: moves are paced in real time, the kill lands while the arm moves.
  Armd armd({"--real-time", "1"});
  const int port = armd.port;
  const TempDir dir;
  ProcessResult scan;
  std::jthread runner([&] {
    scan = runCli({"scan", "--preset", "trellis-demo", "--views", "6", "--armd", "127.0.0.1:" + std::to_string(port),
                   "--out", (dir.path() / "run").string(), "--quiet"});
  });
  std::this_thread::sleep_for(std::chrono::seconds(3));
  armd.process->kill(SIGKILL);
  runner.join();
  EXPECT_FALSE(scan.timedOut);
  EXPECT_EQ(scan.exitCode, 1) << scan.err;
  const auto lines = scan.errLines();
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines.back().find("pomeseg-armd at 127.0.0.1:" + std::to_string(port)), std::string::npos) << lines.back();
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "run" / "apples.json"));
  // A new armd on the same port: the next scan connects and completes.
  Armd again({}, "127.0.0.1:" + std::to_string(port));
  ASSERT_EQ(again.port, port);
  const ProcessResult retry =
      runCli({"scan", "--preset", "trellis-demo", "--views", "2", "--sweeps", "30", "--armd",
              "127.0.0.1:" + std::to_string(port), "--out", (dir.path() / "run").string(), "--quiet"});
  EXPECT_EQ(retry.exitCode, 0) << retry.err;
}

TEST(CliArmd, NoServerIsOneClearError) {
  expectCliError({"scan", "--preset", "trellis-demo", "--views", "2", "--armd", "127.0.0.1:1", "--out",
                  "/tmp/pomeseg-never", "--quiet"},
                 {"pomeseg-armd at 127.0.0.1:1", "cannot connect"});
  expectCliError({"scan", "--preset", "trellis-demo", "--armd", "nonsense", "--out", "/tmp/pomeseg-never", "--quiet"},
                 {"--armd", "HOST:PORT"});
}

TEST(CliArmd, ArmdPlansWithTheCalibratedMountAndRefusesABadOne) {
  const TempDir dir;
  robot::MountRecord calibrated;
  calibrated.mount.handToCamera.translation() += Eigen::Vector3d(0.004, 0.0, 0.006);
  calibrated.source = "calibrate hand-eye";
  robot::writeMountFile(dir / "mount.json", calibrated);
  {
    Armd armd({"--mount", (dir / "mount.json").string()});
    EXPECT_NE(armd.firstLine.find("mount " + (dir / "mount.json").string()), std::string::npos) << armd.firstLine;
    const ProcessResult r = runCli({"scan", "--preset", "trellis-demo", "--views", "2", "--sweeps", "20", "--armd",
                                    "127.0.0.1:" + std::to_string(armd.port), "--mount", (dir / "mount.json").string(),
                                    "--out", (dir / "run").string(), "--quiet"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json report = nlohmann::json::parse(readFile(dir / "run" / "report.json"));
    EXPECT_EQ(report["input"]["mount"]["source"], "calibrate hand-eye");
  }
  writeFile(dir / "bad.json", "{\"format\": \"pomeseg-mount\", \"version\": 1}");
  const ProcessResult bad = runProcess(program("pomeseg-armd"), {"--mount", (dir / "bad.json").string()});
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("translation_m"), std::string::npos) << bad.err;
}

TEST(CliArmd, ArmdRefusesBadOptions) {
  const ProcessResult r = runProcess(program("pomeseg-armd"), {"--listen", "127.0.0.1:99999"});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("--listen"), std::string::npos) << r.err;
  const ProcessResult token = runProcess(program("pomeseg-armd"), {"--token-file", "/nonexistent/token"});
  EXPECT_EQ(token.exitCode, 1);
  EXPECT_NE(token.err.find("/nonexistent/token"), std::string::npos) << token.err;
  const ProcessResult help = runProcess(program("pomeseg-armd"), {"--help"});
  EXPECT_EQ(help.exitCode, 0);
  EXPECT_NE(help.out.find("--listen"), std::string::npos);
}

}  // namespace
}  // namespace pomeseg::test
