// pomeseg-cli batch on this machine: a manifest of simulated sessions (several presets and seeds) run two at a time,
// killed with SIGKILL mid-way and run again (finished items are not re-run, the killed one is re-done, every output
// equals a one-off scan of the same session and seed), bad rows named one line each while the others run, status
// and collect.
#include "tests/app/cli/batch_test_helpers.h"
#include "tests/support/background_process.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <set>

namespace pomeseg::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<SessionSpec>& sessions() {
  static const std::vector<SessionSpec> specs = {{"demo-1000", "trellis-demo", 3, 1000},
                                                 {"apple-5", "single-apple", 2, 5},
                                                 {"dense-1002", "trellis-dense", 2, 1002},
                                                 {"demo-1001", "trellis-demo", 3, 1001},
                                                 {"apple-6", "single-apple", 2, 6}};
  return specs;
}

std::map<std::string, std::string> itemStarts(const fs::path& out) {
  std::map<std::string, std::string> starts;
  for (const auto& entry : fs::directory_iterator(out / "items")) {
    const std::string name = entry.path().filename().string();
    if (name.front() == '.') {
      continue;
    }
    const json provenance = json::parse(readBytes(entry.path() / "provenance.json"));  // every item is whole
    EXPECT_EQ(provenance["status"], "done") << name;
    starts[name] = provenance["start"];
  }
  return starts;
}

TEST(LocalBatch, KilledMidwayResumesAndMatchesOneOffScans) {
  const TempDir dir;
  ASSERT_TRUE(writeSessionManifest(dir.path(), sessions()));
  const fs::path out = dir / "batch";
  std::map<std::string, std::string> before;
  {
    BackgroundProcess batch(program("pomeseg-cli"),
                            {"batch", "run", (dir / "manifest.csv").string(), "--out", out.string(), "--jobs", "2"});
    // Kill as soon as the first item is reported done: the other job is then half-way through its item.
    bool sawDone = false;
    while (const auto line = batch.readLine(std::chrono::seconds(120))) {
      if (line->find(" done in ") != std::string::npos) {
        sawDone = true;
        break;
      }
    }
    ASSERT_TRUE(sawDone) << "no item finished";
    batch.kill(SIGKILL);
  }
  before = itemStarts(out);
  ASSERT_GE(before.size(), 1U);
  ASSERT_LT(before.size(), sessions().size()) << "the batch finished before it was killed";
  std::size_t partial = 0;
  for (const auto& entry : fs::directory_iterator(out / "items")) {
    partial += entry.path().filename().string().rfind(".partial-", 0) == 0 ? 1 : 0;
  }
  EXPECT_GE(partial, 1U) << "the killed item's partial folder should be left (and never shown as an item)";

  const ProcessResult status = runCli({"batch", "status", out.string(), "--json"});
  const json counts = json::parse(status.out);
  EXPECT_EQ(counts["done"], before.size());
  EXPECT_EQ(counts["pending"], sessions().size() - before.size());

  const ProcessResult rerun =
      runCli({"batch", "run", (dir / "manifest.csv").string(), "--out", out.string(), "--jobs", "2", "--json"});
  ASSERT_EQ(rerun.exitCode, 0) << rerun.err;
  const json result = json::parse(rerun.out);
  for (const json& item : result["items"]) {
    const std::string id = item["id"];
    EXPECT_EQ(item["outcome"], before.count(id) > 0 ? "skipped" : "done") << id;
  }
  const std::map<std::string, std::string> after = itemStarts(out);
  EXPECT_EQ(after.size(), sessions().size());
  for (const auto& [id, start] : before) {
    EXPECT_EQ(after.at(id), start) << id << " was run again";
  }
  for (const auto& entry : fs::directory_iterator(out / "items")) {
    EXPECT_NE(entry.path().filename().string().rfind(".partial-", 0), 0U) << entry.path();
  }

  // Every item equals a one-off scan and evaluation of the same session with the same seed.
  for (const SessionSpec& s : sessions()) {
    const fs::path session = dir / "sessions" / s.id;
    const fs::path oneOff = dir / "one-off" / s.id;
    const ProcessResult scan = runCli(
        {"scan", "--session", session.string(), "--seed", std::to_string(s.seed), "--out", oneOff.string(), "--quiet"});
    ASSERT_EQ(scan.exitCode, 0) << scan.err;
    EXPECT_EQ(compareFolders(oneOff, out / "items" / s.id / "run"), "") << s.id;
    const ProcessResult evaluation = runCli({"evaluate", "--pred", (oneOff / "apples.json").string(), "--gt",
                                             (session / "scene_gt.json").string(), "--json"});
    ASSERT_EQ(evaluation.exitCode, 0) << evaluation.err;
    const json itemEvaluation = json::parse(readBytes(out / "items" / s.id / "evaluation.json"));
    EXPECT_EQ(json::parse(evaluation.out), itemEvaluation) << s.id;
    EXPECT_TRUE(itemEvaluation.contains("f1") && itemEvaluation.contains("labels")) << itemEvaluation.dump();
  }

  // Collect: one CSV row per item with its figures and configuration hash, and the report.
  const ProcessResult collect = runCli({"batch", "collect", out.string(), "--json"});
  ASSERT_EQ(collect.exitCode, 0) << collect.err;
  const std::string csv = readBytes(out / "collect" / "items.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(sessions().size() + 1)) << csv;
  EXPECT_NE(csv.find("id,status,kind,config_sha256"), std::string::npos);
  EXPECT_NE(csv.find("demo-1000,done,session,"), std::string::npos);
  const std::string report = readBytes(out / "collect" / "report.md");
  EXPECT_NE(report.find("| F1 |"), std::string::npos) << report;
  EXPECT_NE(report.find("n = 5"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "collect" / "batch1_f1.png"));

  // A second batch with other settings, compared with the first.
  std::ofstream(dir / "fewer.json") << R"({"segmentation": {"sweeps": 30, "burn_in": 10}})";
  const fs::path other = dir / "fewer-sweeps";
  ASSERT_EQ(runCli({"batch", "run", (dir / "manifest.csv").string(), "--out", other.string(), "--config",
                    (dir / "fewer.json").string(), "--quiet"})
                .exitCode,
            0);
  const ProcessResult compare =
      runCli({"batch", "collect", out.string(), other.string(), "--out", (dir / "comparison").string()});
  ASSERT_EQ(compare.exitCode, 0) << compare.err;
  const std::string comparison = readBytes(dir / "comparison" / "report.md");
  EXPECT_NE(comparison.find("## Comparison"), std::string::npos);
  EXPECT_NE(comparison.find("| figure | batch | fewer-sweeps |"), std::string::npos) << comparison;
  const std::string firstHash = json::parse(readBytes(out / "items" / "apple-5" / "provenance.json"))["config_sha256"];
  const std::string otherHash =
      json::parse(readBytes(other / "items" / "apple-5" / "provenance.json"))["config_sha256"];
  EXPECT_NE(firstHash, otherHash);
  EXPECT_NE(comparison.find(otherHash.substr(0, 12)), std::string::npos);

  // A folder is judged by the configuration it was run with (its batch.json), not the defaults.
  const ProcessResult stale = runCli({"batch", "status", other.string(), "--json"});
  EXPECT_EQ(json::parse(stale.out)["done"], sessions().size());
}

TEST(LocalBatch, BadRowsAreNamedOneLineEachAndTheOthersRun) {
  const TempDir dir;
  ASSERT_TRUE(writeSessionManifest(dir.path(), {{"good", "single-apple", 2, 3}}));
  const fs::path apple = testData("uw-apple/apple.pcd");
  std::ofstream(dir / "manifest.csv", std::ios::app) << "missing,session,sessions/none,scan,1\n"
                                                        "good,session,sessions/good,scan,2\n"
                                                        "typo,session,sessions/good,scan;segmnt,3\n"
                                                        "short,session\n"
                                                        "cloud,cloud," +
                                                            apple.string() + ",scan;export:ply,4\n";
  const fs::path out = dir / "batch";
  const ProcessResult r = runCli({"batch", "run", (dir / "manifest.csv").string(), "--out", out.string(), "--quiet"});
  EXPECT_EQ(r.exitCode, 4) << r.out << r.err;  // the exit status counts the rows that failed
  const auto lines = r.errLines();
  ASSERT_EQ(lines.size(), 4U) << r.err;
  EXPECT_NE(lines[0].find("manifest.csv:3 (item missing): input"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("manifest.csv:4 (item good): duplicate id 'good' (first on row 2)"), std::string::npos);
  EXPECT_NE(lines[2].find("manifest.csv:5 (item typo): unknown step 'segmnt'"), std::string::npos);
  EXPECT_NE(lines[3].find("manifest.csv:6 (item short): has 2 fields, the header 5"), std::string::npos);
  for (const std::string& line : lines) {
    EXPECT_EQ(line.rfind("pomeseg-cli: batch: ", 0), 0U) << line;
  }
  EXPECT_TRUE(fs::exists(out / "items" / "good" / "run" / "apples.json"));
  EXPECT_TRUE(fs::exists(out / "items" / "cloud" / "export" / "ply" / "labels.ply"));  // a real cloud, segmented

  // A configuration the pipeline refuses fails that item alone, with the pipeline's own message.
  std::ofstream(dir / "m.json") << R"([{"id": "ok", "input": "sessions/good", "steps": "scan", "seed": 3},
                                      {"id": "bad", "input": "sessions/good", "config": {"segmentation": {"chains": 0}}}])";
  const ProcessResult j =
      runCli({"batch", "run", (dir / "m.json").string(), "--out", (dir / "b2").string(), "--quiet"});
  EXPECT_EQ(j.exitCode, 1) << j.err;
  ASSERT_EQ(j.errLines().size(), 1U) << j.err;
  EXPECT_NE(j.errLines()[0].find("bad failed: item bad config"), std::string::npos) << j.err;
  EXPECT_NE(j.errLines()[0].find("chains"), std::string::npos) << j.err;
  const json status = json::parse(runCli({"batch", "status", (dir / "b2").string(), "--json"}).out);
  EXPECT_EQ(status["done"], 1);
  EXPECT_EQ(status["failed"], 1);

  // The same session for "ok" as for "good" with the same seed: identical runs, whatever the batch.
  EXPECT_EQ(compareFolders(dir / "b2" / "items" / "ok" / "run", out / "items" / "good" / "run"), "");

  // Not a batch folder, a missing manifest, a bad shard: one line, nothing written.
  expectCliError({"batch", "status", dir.path().string()}, {"not a batch folder"});
  expectCliError({"batch", "run", (dir / "absent.csv").string(), "--out", (dir / "b3").string()}, {"absent.csv"});
  expectCliError({"batch", "run", (dir / "m.json").string(), "--out", (dir / "b3").string(), "--shard", "2/2"},
                 {"--shard '2/2'"});
  EXPECT_FALSE(fs::exists(dir / "b3"));
}

}  // namespace
}  // namespace pomeseg::test

namespace pomeseg::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(LocalBatch, ARunsOwnMapSegmentsAgainWithOnePartField) {
  // A batch of clouds may well hold an earlier run's map: its part field is replaced, not doubled.
  const TempDir dir;
  const std::string apple = testData("uw-apple/apple.pcd").string();
  ASSERT_EQ(runCli({"segment", "--cloud", apple, "--out", (dir / "r1").string(), "--quiet"}).exitCode, 0);
  const ProcessResult again =
      runCli({"segment", "--cloud", (dir / "r1" / "map.pcd").string(), "--out", (dir / "r2").string(), "--quiet"});
  ASSERT_EQ(again.exitCode, 0) << again.err;
  const ProcessResult info = runCli({"info", (dir / "r2" / "map.pcd").string()});
  ASSERT_EQ(info.exitCode, 0) << info.err;
  const auto fields = info.out.substr(info.out.find("fields:"));
  const std::string line = fields.substr(0, fields.find('\n'));
  EXPECT_EQ(line.find("part"), line.rfind("part")) << line;
  const ProcessResult exported =
      runCli({"export", "--run", (dir / "r2").string(), "--format", "ply", "--out", (dir / "labels.ply").string()});
  EXPECT_EQ(exported.exitCode, 0) << exported.err;
}

TEST(LocalBatch, SnakemakeDrivesTheShardsWithTheDocumentedSnakefile) {
  const ProcessResult version = runProcess("/usr/bin/env", {"snakemake", "--version"});
  if (version.exitCode != 0) {
    GTEST_SKIP() << "snakemake is not installed (Debian package snakemake; scripts/setup-debian12.sh installs it)";
  }
  const TempDir dir;
  ASSERT_TRUE(writeSessionManifest(
      dir.path(), {{"a21", "single-apple", 2, 21}, {"a22", "single-apple", 2, 22}, {"a23", "single-apple", 2, 23}}));
  const fs::path snakefile = testsSource().parent_path() / "docs" / "examples" / "Snakefile";
  const fs::path out = dir / "season";
  const ProcessResult run =
      runProcess("/usr/bin/env",
                 {"snakemake", "-s", snakefile.string(), "--directory", dir.path().string(), "--cores", "2", "--quiet",
                  "--config", "manifest=" + (dir / "manifest.csv").string(), "out=" + out.string(), "shards=3",
                  "pomeseg=" + program("pomeseg-cli").string()},
                 std::chrono::seconds(240));
  ASSERT_EQ(run.exitCode, 0) << run.out << run.err;
  EXPECT_TRUE(fs::exists(out / "collect" / "report.md"));
  const json status = json::parse(runCli({"batch", "status", out.string(), "--json"}).out);
  EXPECT_EQ(status["done"], 3) << status.dump();
  // The same items as a one-off run of each.
  const ProcessResult local =
      runCli({"batch", "run", (dir / "manifest.csv").string(), "--out", (dir / "local").string(), "--quiet"});
  ASSERT_EQ(local.exitCode, 0) << local.err;
  for (const char* id : {"a21", "a22", "a23"}) {
    EXPECT_EQ(compareFolders(dir / "local" / "items" / id / "run", out / "items" / id / "run"), "") << id;
  }
}

TEST(LocalBatch, EveryInputKindRuns) {
  // Sessions and simulated scans are the other tests' items; here an RGB-D frame (a simulated session's first view
  // with its intrinsics) and a real RealSense .bag (imported to a session first; needs the ROS build).
  const TempDir dir;
  ASSERT_TRUE(writeSessionManifest(dir.path(), {{"s", "trellis-demo", 2, 31}}));
  const json session = json::parse(readBytes(dir / "sessions" / "s" / "session.json"));
  std::ofstream(dir / "intrinsics.json") << session["camera"].dump();
  const bool haveBags = runCli({"import-bag", "--help"}).exitCode == 0;
  std::string manifest =
      "id,kind,input,steps,seed\n"
      "frame,rgbd,sessions/s/color/000000.png;sessions/s/depth/000000.png;intrinsics.json,"
      "scan;export:pcd,3\n";
  if (haveBags) {
    manifest += "bag,bag," + testData("librealsense/single_depth_color_640x480.bag").string() + ",scan;export:coco,4\n";
  }
  std::ofstream(dir / "kinds.csv") << manifest;
  const ProcessResult r =
      runCli({"batch", "run", (dir / "kinds.csv").string(), "--out", (dir / "b").string(), "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "b" / "items" / "frame" / "cloud.pcd"));
  EXPECT_TRUE(fs::exists(dir / "b" / "items" / "frame" / "export" / "pcd" / "labels.pcd"));
  // The frame's item equals importing and segmenting it by hand.
  const fs::path manual = dir / "manual";
  ASSERT_EQ(runCli({"import-rgbd", "--color", (dir / "sessions" / "s" / "color" / "000000.png").string(), "--depth",
                    (dir / "sessions" / "s" / "depth" / "000000.png").string(), "--intrinsics",
                    (dir / "intrinsics.json").string(), "--out", (dir / "manual.pcd").string()})
                .exitCode,
            0);
  ASSERT_EQ(
      runCli({"segment", "--cloud", (dir / "manual.pcd").string(), "--seed", "3", "--out", manual.string(), "--quiet"})
          .exitCode,
      0);
  EXPECT_EQ(readBytes(manual / "apples.json"), readBytes(dir / "b" / "items" / "frame" / "run" / "apples.json"));
  if (haveBags) {
    EXPECT_TRUE(fs::exists(dir / "b" / "items" / "bag" / "session" / "session.json"));
    EXPECT_TRUE(fs::exists(dir / "b" / "items" / "bag" / "export" / "coco" / "annotations.json"));
  }
}

}  // namespace
}  // namespace pomeseg::test
