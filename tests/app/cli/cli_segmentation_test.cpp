// pomeseg-cli scan/segment with segmentation, evaluate, and bench gibbs.
#include "engine/annotation/instance_spheres.h"
#include "engine/io/cloud_reader.h"
#include "tests/app/cli/cli_test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <unistd.h>

namespace pomeseg::test {
namespace {

/// One simulated 3-view scan of trellis-demo, shared by the tests of this file: fixed poses (`--selection pattern`),
/// so that the run is the same every time (an active scan's planners race, and the poses they reach differ).
class CliSegmentedScan : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    const ProcessResult r = runCli({"scan", "--preset", "trellis-demo", "--views", "3", "--seed", "2", "--sweeps", "60",
                                    "--selection", "pattern", "--out", (*dir_ / "run").string(), "--save-session",
                                    (*dir_ / "session").string(), "--json", "--quiet"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    summary_ = nlohmann::json::parse(r.out);
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::filesystem::path run() { return *dir_ / "run"; }
  static std::filesystem::path groundTruth() { return *dir_ / "session" / "scene_gt.json"; }
  static inline std::unique_ptr<TempDir> dir_;
  static inline nlohmann::json summary_;
};

TEST_F(CliSegmentedScan, WritesApplesSegmentationAndSurfaces) {
  EXPECT_EQ(summary_["method"], "dp-gpis");
  EXPECT_GE(summary_["apples"].get<int>(), 5);
  const auto apples = nlohmann::json::parse(readFile(run() / "apples.json"));
  EXPECT_EQ(apples["frame"], "base");
  EXPECT_EQ(apples["units"], "m");
  ASSERT_EQ(apples["apples"].size(), summary_["apples"].get<std::size_t>());
  for (const auto& a : apples["apples"]) {
    for (const char* key : {"id", "center", "center_std", "radius", "radius_ci", "n_parts", "probability"}) {
      EXPECT_TRUE(a.contains(key)) << key;
    }
    EXPECT_GE(a["n_parts"].get<int>(), 3);
    EXPECT_LE(a["radius_ci"][0].get<double>(), a["radius"].get<double>());
    EXPECT_GE(a["radius_ci"][1].get<double>(), a["radius"].get<double>());
    EXPECT_TRUE(std::filesystem::exists(run() / "surfaces" / (std::to_string(a["id"].get<int>()) + ".ply")));
  }
  const auto seg = nlohmann::json::parse(readFile(run() / "segmentation.json"));
  EXPECT_EQ(seg["samples"]["sweeps"], 60);
  // Each part's association entropy is a probability's: at most log2 of the choices (the point estimate's
  // clusters, another fruit, background), and the parts are mostly certain.
  const double most = std::log2(static_cast<double>(seg["objects"].size()) + 2.0);
  std::size_t certain = 0;
  for (const auto& p : seg["parts"]) {
    ASSERT_TRUE(p.contains("entropy"));
    EXPECT_LE(p["entropy"].get<double>(), most + 1e-9);
    certain += p["entropy"].get<double>() < 0.1 ? 1 : 0;
  }
  EXPECT_GT(certain, seg["parts"].size() / 2);
}

TEST_F(CliSegmentedScan, EvaluateReportsDetectionAndEntropyMetrics) {
  const ProcessResult r =
      runCli({"evaluate", "--pred", (run() / "apples.json").string(), "--gt", groundTruth().string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto m = nlohmann::json::parse(r.out);
  for (const char* key : {"precision", "recall", "f1", "median_center_error_mm", "median_radius_error_mm",
                          "entropy_auroc", "wrong_parts"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  // Sanity bounds for one 3-view scan of the realistic simulator (the quality figures come from `bench quality`):
  // measured precision 1.0, recall 0.75 (3 of the 4 apples at least 25 % visible).
  EXPECT_GE(m["precision"].get<double>(), 0.8);
  EXPECT_GE(m["recall"].get<double>(), 0.7) << "apples at least 25 % visible";
  EXPECT_GE(m["f1"].get<double>(), 0.75);
  // Every apple, and each visibility bin: the bins hold every true apple once, and what they found adds up.
  ASSERT_EQ(m["bins"].size(), 4U);
  std::size_t truths = 0;
  std::size_t matched = 0;
  for (const auto& bin : m["bins"]) {
    truths += bin["truths"].get<std::size_t>();
    matched += bin["matched"].get<std::size_t>();
  }
  EXPECT_EQ(truths, m["truths"].get<std::size_t>());
  EXPECT_EQ(matched, m["matched"].get<std::size_t>());
  EXPECT_NEAR(m["recall_all"].get<double>(), static_cast<double>(matched) / static_cast<double>(truths), 1e-9);
  EXPECT_LT(m["recall_all"].get<double>(), m["recall"].get<double>()) << "three views leave apples unseen";
  if (m["bins"][3]["truths"].get<int>() > 0) {
    EXPECT_GE(m["bins"][3]["recall"].get<double>(), 0.9) << "the apples more than half seen are found";
  } else {
    EXPECT_TRUE(m["bins"][3]["recall"].is_null()) << "an empty bin has no recall";
  }
  // Sanity bounds for one 3-view scan; the quality figures come from `bench quality` on the test seeds.
  EXPECT_LE(m["median_center_error_mm"].get<double>(), 8.0);
  EXPECT_LE(m["median_radius_error_mm"].get<double>(), 4.0);
  // Fruit size as growers use it: the diameter's mean absolute error, and its bias beside it.
  EXPECT_GE(m["diameter_mae_mm"].get<double>(), std::abs(m["diameter_bias_mm"].get<double>()));
  EXPECT_LE(m["diameter_mae_mm"].get<double>(), 8.0);
  EXPECT_TRUE(m["bins"][2].contains("diameter_bias_mm"));
  // On this scan the parts' entropy does tell wrongly associated parts (0.46 vs 0.01 bits, AUROC 0.80).
  EXPECT_GT(m["mean_entropy_wrong"].get<double>(), m["mean_entropy_correct"].get<double>());
  EXPECT_GT(m["entropy_auroc"].get<double>(), 0.7);
  const ProcessResult human =
      runCli({"evaluate", "--pred", (run() / "apples.json").string(), "--gt", groundTruth().string()});
  ASSERT_EQ(human.exitCode, 0) << human.err;
  EXPECT_NE(human.out.find("F1"), std::string::npos);
}

TEST_F(CliSegmentedScan, BaselineOnTheSameSession) {
  const ProcessResult r = runCli({"scan", "--session", (*dir_ / "session").string(), "--method", "baseline", "--out",
                                  (*dir_ / "baseline").string(), "--json", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["method"], "baseline");
  const auto apples = nlohmann::json::parse(readFile(*dir_ / "baseline" / "apples.json"));
  EXPECT_EQ(apples["method"], "baseline");
  EXPECT_FALSE(apples["apples"].empty());
  const ProcessResult m = runCli(
      {"evaluate", "--pred", (*dir_ / "baseline" / "apples.json").string(), "--gt", groundTruth().string(), "--json"});
  ASSERT_EQ(m.exitCode, 0) << m.err;
  EXPECT_GT(nlohmann::json::parse(m.out)["f1"].get<double>(), 0.3);
}

TEST_F(CliSegmentedScan, EvaluateBadInput) {
  const TempDir dir;
  expectCliError({"evaluate", "--pred", (dir / "none.json").string(), "--gt", groundTruth().string()},
                 {"none.json", "no such file"});
  writeFile(dir / "bad.json", R"({"apples": [{"id": 1, "center": [0, 0], "radius": 0.04}]})");
  expectCliError({"evaluate", "--pred", (dir / "bad.json").string(), "--gt", groundTruth().string()},
                 {"bad.json", "[x, y, z]"});
  writeFile(dir / "trunc.json", readFile(run() / "apples.json").substr(0, 40));
  expectCliError({"evaluate", "--pred", (dir / "trunc.json").string(), "--gt", groundTruth().string()},
                 {"trunc.json", "not valid JSON"});
  expectCliError({"evaluate", "--pred", (run() / "apples.json").string(), "--gt", (dir / "trunc.json").string()},
                 {"trunc.json"});
  expectCliError({"evaluate", "--pred", (run() / "apples.json").string()}, {"--gt"});
}

TEST_F(CliSegmentedScan, ExportsThePointEstimateInEveryFormatAndTheyAgree) {
  TempDir out;
  for (const char* format : {"semantickitti", "pcd", "ply", "json"}) {
    const ProcessResult r = runCli({"export", "--run", run().string(), "--format", format, "--out",
                                    (out / (std::string("x-") + format)).string(), "--json"});
    ASSERT_EQ(r.exitCode, 0) << format << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GE(j["instances"].get<int>(), 5) << format;
    for (const auto& f : j["files"]) {
      EXPECT_TRUE(std::filesystem::exists(f.get<std::string>())) << f;
    }
  }
  EXPECT_TRUE(std::filesystem::exists(out / "x-semantickitti.bin"));
  EXPECT_TRUE(std::filesystem::exists(out / "x-semantickitti.pcd"));
  // The three label exports say the same thing point for point (and match the run itself).
  for (const auto& [pred, gt] : std::vector<std::pair<std::string, std::string>>{
           {"x-semantickitti.label", "x-pcd.pcd"}, {"x-ply.ply", "x-pcd.pcd"}, {"x-pcd.pcd", run().string()}}) {
    const std::string p = pred.front() == '/' ? pred : (out / pred).string();
    const std::string g = gt.front() == '/' ? gt : (out / gt).string();
    const ProcessResult r = runCli({"evaluate", "--pred-labels", p, "--gt-labels", g, "--json"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto m = nlohmann::json::parse(r.out)["labels"];
    EXPECT_DOUBLE_EQ(m["accuracy"].get<double>(), 1.0) << pred << " vs " << gt;
    EXPECT_DOUBLE_EQ(m["ari"].get<double>(), 1.0) << pred << " vs " << gt;
    EXPECT_DOUBLE_EQ(m["pq"].get<double>(), 1.0) << pred << " vs " << gt;
  }
  // apples.json from the labelled instances finds the apples as well as the segmentation does.
  const ProcessResult fromLabels =
      runCli({"evaluate", "--pred", (out / "x-json.json").string(), "--gt", groundTruth().string(), "--json"});
  ASSERT_EQ(fromLabels.exitCode, 0) << fromLabels.err;
  const ProcessResult fromSegmentation =
      runCli({"evaluate", "--pred", (run() / "apples.json").string(), "--gt", groundTruth().string(), "--json"});
  ASSERT_EQ(fromSegmentation.exitCode, 0) << fromSegmentation.err;
  EXPECT_NEAR(nlohmann::json::parse(fromLabels.out)["f1"].get<double>(),
              nlohmann::json::parse(fromSegmentation.out)["f1"].get<double>(), 0.1);
}

TEST_F(CliSegmentedScan, EvaluateGivesLabelMetricsAndAReportAgainstTheSimulatedTruth) {
  TempDir out;
  const ProcessResult r = runCli({"evaluate", "--pred", (run() / "apples.json").string(), "--gt",
                                  groundTruth().string(), "--report", (out / "report").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto m = nlohmann::json::parse(r.out)["labels"];
  EXPECT_GT(m["class_iou"]["apple"].get<double>(), 0.8);
  EXPECT_GT(m["pq"].get<double>(), 0.8);
  EXPECT_GT(m["ari"].get<double>(), 0.8);
  EXPECT_GE(m["instances_matched"].get<int>(), 5);
  // Whether entropy flags the wrongly labelled points is a measured figure, not a given (on this scan it does not:
  // 0.44); it is reported, as a probability.
  const double auroc = m["entropy_auroc_points"].get<double>();
  EXPECT_GE(auroc, 0.0);
  EXPECT_LE(auroc, 1.0);
  EXPECT_EQ(m["reliability"].size(), 10U);
  const std::string report = readFile(out / "report" / "report.md");
  for (const char* part : {"## Classes", "| apple |", "panoptic quality", "adjusted Rand index", "Entropy calibration",
                           "class_iou.png", "reliability.png"}) {
    EXPECT_NE(report.find(part), std::string::npos) << part;
  }
  // The sizes with their credible intervals and the parts' calibration (the scan's run is a refit one: its intervals
  // are reported as they are, whatever they cover).
  for (const char* part : {"## Apple sizes", "diameter MAE", "Credible intervals over", "## Part associations",
                           "expected calibration error", "association_reliability.png"}) {
    EXPECT_NE(report.find(part), std::string::npos) << part;
  }
  const auto full = nlohmann::json::parse(r.out);
  ASSERT_TRUE(full["interval_coverage"].is_object()) << full.dump();
  EXPECT_GT(full["interval_coverage"]["apples"].get<int>(), 0);
  EXPECT_TRUE(full["ece"].is_number());
  for (const char* png : {"class_iou.png", "reliability.png", "association_reliability.png"}) {
    const std::string bytes = readFile(out / "report" / png);
    ASSERT_GT(bytes.size(), 1000U) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
}

/// pomeseg-cli as a user without root's permission override (CI runs as root, who writes into read-only folders).
ProcessResult runCliAsAnyUser(const std::vector<std::string>& args) {
  std::vector<std::string> wrapped = {"--bounding-set", "-dac_override,-dac_read_search,-fowner",
                                      program("pomeseg-cli").string()};
  wrapped.insert(wrapped.end(), args.begin(), args.end());
  return geteuid() == 0 ? runProcess("/usr/bin/setpriv", wrapped) : runCli(args);
}

TEST_F(CliSegmentedScan, AReadOnlyOutputFolderIsOneLineAndNothingIsWritten) {
  if (geteuid() == 0 && !std::filesystem::exists("/usr/bin/setpriv")) {
    GTEST_SKIP() << "running as root without setpriv (util-linux) to drop the permission override";
  }
  TempDir dir;
  const auto folder = dir / "read-only";
  std::filesystem::create_directories(folder);
  { std::ofstream(folder / "keep.txt") << "kept"; }
  std::filesystem::permissions(folder, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  const auto expectRefused = [&](const std::vector<std::string>& args) {
    const ProcessResult r = runCliAsAnyUser(args);
    EXPECT_NE(r.exitCode, 0) << args[0];
    EXPECT_NE(r.exitCode, -1) << args[0] << ": crashed";
    const auto lines = r.errLines();
    ASSERT_EQ(lines.size(), 1U) << args[0] << ": " << r.err;
    EXPECT_NE(lines[0].find(folder.string()), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find("read-only"), std::string::npos) << lines[0];
  };
  expectRefused({"export", "--run", run().string(), "--format", "ply", "--out", (folder / "map.ply").string()});
  expectRefused({"scan", "--preset", "single-apple", "--views", "1", "--sweeps", "10", "--out",
                 (folder / "run").string(), "--quiet"});
  { std::ofstream(dir / "manifest.csv") << "id,kind,input,steps,seed\napple,simulated,preset:single-apple,scan,1\n"; }
  expectRefused({"batch", "run", (dir / "manifest.csv").string(), "--out", (folder / "batch").string()});
  std::filesystem::permissions(folder, std::filesystem::perms::owner_write, std::filesystem::perm_options::add);
  std::vector<std::string> left;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    left.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(left, std::vector<std::string>{"keep.txt"});
  EXPECT_EQ(readFile(folder / "keep.txt"), "kept");
}

TEST_F(CliSegmentedScan, LabelCommandsRefuseBadInputWithOneLine) {
  TempDir out;
  // A label file for another cloud: the count mismatch is named.
  { std::ofstream(out / "short.label", std::ios::binary) << std::string(40, '\0'); }
  expectCliError({"evaluate", "--pred-labels", (out / "short.label").string(), "--gt-labels", run().string()},
                 {"short.label", "has 10 labels but the cloud has"});
  expectCliError({"evaluate", "--pred-labels", (out / "short.label").string()}, {"--gt-labels"});
  expectCliError({"export", "--run", run().string(), "--format", "xyz", "--out", (out / "a").string()}, {"--format"});
  expectCliError({"export", "--run", (out / "nowhere").string(), "--format", "pcd", "--out", (out / "a").string()},
                 {"--run"});
  expectCliError({"export", "--run", run().string(), "--format", "pcd", "--out", (out / "no" / "a").string()},
                 {"does not exist"});
  // A truncated labelled cloud: a clear error naming it.
  const ProcessResult ok =
      runCli({"export", "--run", run().string(), "--format", "pcd", "--out", (out / "full").string()});
  ASSERT_EQ(ok.exitCode, 0) << ok.err;
  copyTruncated(out / "full.pcd", out / "cut.pcd", std::filesystem::file_size(out / "full.pcd") / 2);
  expectCliError({"evaluate", "--pred-labels", (out / "cut.pcd").string(), "--gt-labels", run().string()}, {"cut.pcd"});
}

TEST(CliSegmentMethod, UnknownMethodAndSweepsAreRejected) {
  const TempDir dir;
  expectCliError({"segment", "--cloud", testData("uw-apple/apple.pcd").string(), "--method", "kmeans", "--out",
                  (dir / "r").string()},
                 {"--method"});
  expectCliError(
      {"segment", "--cloud", testData("uw-apple/apple.pcd").string(), "--sweeps", "0", "--out", (dir / "r").string()},
      {"--sweeps"});
}

TEST(CliSegmentMethod, TheRealAppleIsOneApple) {
  const TempDir dir;
  const ProcessResult r = runCli({"segment", "--cloud", testData("uw-apple/apple.pcd").string(), "--out",
                                  (dir / "run").string(), "--json", "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto apples = nlohmann::json::parse(readFile(dir / "run" / "apples.json"));
  ASSERT_EQ(apples["apples"].size(), 1U) << apples.dump();
  // The reference: a least-squares sphere through all of the apple's points (it sees the same cap the camera did).
  const core::PointCloud cloud = io::readCloud(testData("uw-apple/apple.pcd")).cloud;
  core::PointLabels all = core::PointLabels::unlabelled(cloud.size());
  std::fill(all.classes.begin(), all.classes.end(), std::uint16_t{1});
  std::fill(all.instances.begin(), all.instances.end(), std::uint16_t{1});
  const auto spheres = annotation::fitInstanceSpheres(cloud, all, core::ClassTable::standard());
  ASSERT_EQ(spheres.size(), 1U);
  const auto& found = apples["apples"][0];
  const double radius = found["radius"].get<double>();
  const Eigen::Vector3d centre(found["center"][0].get<double>(), found["center"][1].get<double>(),
                               found["center"][2].get<double>());
  std::cout << "[ measured ] real apple: radius " << radius * 1000 << " mm (least squares " << spheres[0].radius * 1000
            << " mm), centres " << (centre - spheres[0].centre).norm() * 1000 << " mm apart\n";
  EXPECT_NEAR(radius, spheres[0].radius, 0.004);
  EXPECT_LT((centre - spheres[0].centre).norm(), 0.01);
}

TEST(CliBenchGibbs, JsonLinesWithEveryReference) {
  for (const char* shapes : {"refit", "sampled"}) {
    const ProcessResult r = runCli(
        {"bench", "gibbs", "--parts", "100", "200", "--warmup", "3", "--sweeps", "2", "--shapes", shapes, "--json"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::istringstream lines(r.out);
    int sweeps = 0;
    bool summary = false;
    for (std::string line; std::getline(lines, line);) {
      const auto j = nlohmann::json::parse(line);
      if (j["type"] == "gibbs_sweep") {
        ++sweeps;
        EXPECT_GT(j["sampler_ms_per_sweep"].get<double>(), 0.0);
        EXPECT_GT(j["naive_ms_per_sweep"].get<double>(), 0.0);
        EXPECT_GT(j["unculled_ms_per_sweep"].get<double>(), 0.0) << "the cached-factor, unculled reference";
        EXPECT_NEAR(j["culling_speedup"].get<double>() * j["algebra_speedup"].get<double>(), j["speedup"].get<double>(),
                    1e-9 * j["speedup"].get<double>());
        EXPECT_EQ(j["shapes"], shapes);
        EXPECT_GT(j["apple_part_accuracy"].get<double>(), 0.5);
      } else if (j["type"] == "gibbs_summary") {
        summary = true;
        EXPECT_TRUE(j.contains("sampler_exponent"));
      }
    }
    EXPECT_EQ(sweeps, 2);
    EXPECT_TRUE(summary);
  }
}

}  // namespace
}  // namespace pomeseg::test
