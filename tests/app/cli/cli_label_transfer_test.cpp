// Label transfer between two scans of the same trellis: from a rough alignment several centimetres and degrees off,
// ICP finds the true one and the proposed labels agree with the second scan's ground truth.
#include "engine/annotation/label_transfer.h"
#include "engine/annotation/run_labels.h"
#include "engine/io/label_files.h"
#include "tests/app/cli/cli_test_helpers.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>

namespace pomeseg::test {
namespace {

TEST(LabelTransfer, AlignsTwoScansOfOneTrellisAndProposesTheRightLabels) {
  const TempDir dir;
  ASSERT_EQ(runCli({"simulate", "--preset", "trellis-demo", "--views", "3", "--seed", "1004", "--out",
                    (dir / "s").string(), "--quiet"})
                .exitCode,
            0);
  // Two scans of the session: another voxel size gives another set of map points (as another pass would).
  std::ofstream(dir / "coarse.json") << R"({"map": {"voxel": 0.004}})";
  ASSERT_EQ(runCli({"scan", "--session", (dir / "s").string(), "--out", (dir / "a").string(), "--quiet"}).exitCode, 0);
  ASSERT_EQ(runCli({"scan", "--session", (dir / "s").string(), "--config", (dir / "coarse.json").string(), "--out",
                    (dir / "b").string(), "--quiet"})
                .exitCode,
            0);
  const core::ClassTable table = core::ClassTable::standard();
  const annotation::RunLabels a = annotation::pointEstimateLabels(dir / "a", table);
  const annotation::RunLabels b = annotation::pointEstimateLabels(dir / "b", table);
  const auto truthA = annotation::simulatedGroundTruth(dir / "a", dir / "s" / "scene_gt.json", table);
  const auto truthB = annotation::simulatedGroundTruth(dir / "b", dir / "s" / "scene_gt.json", table);
  ASSERT_TRUE(truthA && truthB);
  // The labelled scan placed 3 cm and 4° off (a user's rough alignment, or another day's base).
  annotation::LabelTransferOptions options;
  options.initial =
      core::Pose(Eigen::Translation3d(0.02, -0.02, 0.01) *
                 Eigen::AngleAxisd(4.0 * 3.14159265 / 180.0, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()));
  const annotation::LabelTransfer t = annotation::transferLabels(a.map, *truthA, b.map, options);
  EXPECT_TRUE(t.aligned) << t.decision;
  EXPECT_LT(t.alignment.translation().norm(), 0.003) << "the scans share a frame: the true alignment is identity";
  EXPECT_LT(Eigen::AngleAxisd(t.alignment.rotation()).angle(), 0.005);
  std::size_t compared = 0;
  std::size_t right = 0;
  std::size_t appleBoth = 0;
  std::size_t appleEither = 0;
  for (std::size_t i = 0; i < b.map.size(); ++i) {
    if (truthB->classes[i] == 0 || t.suggestions.classes[i] == 0) {
      continue;
    }
    ++compared;
    const bool same =
        t.suggestions.classes[i] == truthB->classes[i] && t.suggestions.instances[i] == truthB->instances[i];
    right += same ? 1 : 0;
    const bool predictedApple = t.suggestions.classes[i] == 1;
    const bool trueApple = truthB->classes[i] == 1;
    appleBoth += predictedApple && trueApple && same ? 1 : 0;
    appleEither += predictedApple || trueApple ? 1 : 0;
  }
  ASSERT_GT(compared, b.map.size() / 2) << "most points get a proposal";
  const double accuracy = static_cast<double>(right) / static_cast<double>(compared);
  const double appleIou = static_cast<double>(appleBoth) / static_cast<double>(std::max<std::size_t>(1, appleEither));
  std::cout << "[ measured ] label transfer from 3 cm / 4° off: alignment error "
            << 1000.0 * t.alignment.translation().norm() << " mm; " << t.labelled << " of " << b.map.size()
            << " points proposed; class+instance accuracy " << accuracy << ", apple instance IoU " << appleIou << "\n";
  EXPECT_GT(accuracy, 0.97);
  EXPECT_GT(appleIou, 0.95);
}

TEST(LabelTransfer, TheCommandWritesTheProposalsAndRefusesBadInput) {
  const TempDir dir;
  ASSERT_EQ(runCli({"simulate", "--preset", "trellis-demo", "--views", "2", "--seed", "1005", "--out",
                    (dir / "s").string(), "--quiet"})
                .exitCode,
            0);
  ASSERT_EQ(runCli({"scan", "--session", (dir / "s").string(), "--out", (dir / "a").string(), "--quiet"}).exitCode, 0);
  const ProcessResult r = runCli({"transfer-labels", "--from", (dir / "a").string(), "--to", (dir / "a").string(),
                                  "--out", (dir / "proposed.ply").string(), "--initial", "0.01 0 0 0 0 0 1", "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["aligned"].get<bool>()) << r.out;
  EXPECT_GT(j["labelled"].get<int>(), 0);
  const io::LabelledCloud proposed = io::readLabelledCloud(dir / "proposed.ply", core::ClassTable::standard());
  EXPECT_TRUE(proposed.hadLabels);
  EXPECT_EQ(proposed.labels.entropy.size(), proposed.labels.size()) << "an entropy to review by";
  expectCliError({"transfer-labels", "--from", (dir / "a").string(), "--to", (dir / "a").string(), "--out",
                  (dir / "x.pcd").string(), "--initial", "1 2 3"},
                 {"--initial"});
  std::ofstream(dir / "short.label", std::ios::binary).write("\1\0\0\0", 4);
  expectCliError({"transfer-labels", "--from", (dir / "a").string(), "--labels", (dir / "short.label").string(), "--to",
                  (dir / "a").string(), "--out", (dir / "x.pcd").string()},
                 {"short.label"});
}

}  // namespace
}  // namespace pomeseg::test
