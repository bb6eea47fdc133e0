// Round trips with the real CloudCompare (Debian's 2.11, `CloudCompare -SILENT`): pomeseg's labelled PLY opens with
// every field, CloudCompare's save of it (float scalar_* fields) imports back exactly, and the CLI takes it.
#include "engine/io/label_files.h"
#include "engine/segmentation/surface.h"
#include "tests/app/cli/cli_test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <random>
#include <sstream>

namespace pomeseg::test {
namespace {

const std::filesystem::path kCloudCompare = "/usr/bin/CloudCompare";

/// Opens `in` in CloudCompare and saves it as an ASCII PLY `out` (what a user's File > Save does).
ProcessResult throughCloudCompare(const std::filesystem::path& in, const std::filesystem::path& out) {
  return runProcess(kCloudCompare,
                    {"-SILENT", "-AUTO_SAVE", "OFF", "-O", in.string(), "-C_EXPORT_FMT", "PLY", "-PLY_EXPORT_FMT",
                     "ASCII", "-SAVE_CLOUDS", "FILE", out.string()},
                    std::chrono::seconds(120));
}

std::string headerOf(const std::filesystem::path& ply) {
  std::ifstream in(ply);
  std::string header;
  std::string line;
  while (std::getline(in, line) && line != "end_header") {
    header += line + "\n";
  }
  return header;
}

TEST(CloudCompare, OpensALabelledPlyWithEveryFieldAndItsSaveImportsBackExactly) {
  ASSERT_TRUE(std::filesystem::exists(kCloudCompare)) << "CloudCompare is missing: run scripts/setup-debian12.sh";
  const TempDir dir;
  const core::ClassTable table = core::ClassTable::standard();
  core::PointCloud cloud;
  core::PointLabels labels;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  for (int i = 0; i < 500; ++i) {
    cloud.points.emplace_back(u(rng), u(rng), u(rng));
    cloud.colors.push_back({static_cast<std::uint8_t>(rng() % 256), 40, 40});
    labels.classes.push_back(static_cast<std::uint16_t>(std::array{1, 2, 5}[rng() % 3]));
    labels.instances.push_back(labels.classes.back() == 1 ? static_cast<std::uint16_t>(1 + rng() % 9) : 0);
    labels.entropy.push_back(static_cast<float>(rng() % 1000) / 1000.0F);
  }
  cloud.width = 500;
  io::writeLabelledCloud(dir / "labels.ply", cloud, labels);
  const ProcessResult cc = throughCloudCompare(dir / "labels.ply", dir / "cc.ply");
  ASSERT_EQ(cc.exitCode, 0) << cc.out << cc.err;
  const std::string header = headerOf(dir / "cc.ply");
  for (const char* field : {"scalar_class", "scalar_instance", "scalar_entropy"}) {
    EXPECT_NE(header.find(field), std::string::npos) << field << " was dropped by CloudCompare:\n" << header;
  }
  const io::LabelledCloud back = io::readLabelledCloud(dir / "cc.ply", table);
  ASSERT_TRUE(back.hadLabels);
  EXPECT_EQ(back.labels.classes, labels.classes);
  EXPECT_EQ(back.labels.instances, labels.instances);
  ASSERT_EQ(back.labels.entropy.size(), labels.entropy.size());
  for (std::size_t i = 0; i < labels.entropy.size(); ++i) {
    ASSERT_NEAR(back.labels.entropy[i], labels.entropy[i], 1e-5F) << i;
  }
  // The CLI takes CloudCompare's file as labels: identical to what went in.
  const ProcessResult eval = runCli(
      {"evaluate", "--pred-labels", (dir / "cc.ply").string(), "--gt-labels", (dir / "labels.ply").string(), "--json"});
  ASSERT_EQ(eval.exitCode, 0) << eval.err;
  const auto j = nlohmann::json::parse(eval.out);
  EXPECT_DOUBLE_EQ(j["labels"]["accuracy"].get<double>(), 1.0) << eval.out;
}

TEST(CloudCompare, AnApplesSurfaceMeshKeepsItsUncertainty) {
  ASSERT_TRUE(std::filesystem::exists(kCloudCompare)) << "CloudCompare is missing: run scripts/setup-debian12.sh";
  const TempDir dir;
  segmentation::SurfaceMesh mesh;
  mesh.vertices = {{0, 0, 0}, {0.01F, 0, 0}, {0, 0.01F, 0}, {0, 0, 0.01F}};
  mesh.stddev = {0.001F, 0.002F, 0.003F, 0.004F};
  mesh.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  segmentation::writeSurfacePly(dir / "surface.ply", mesh);
  const ProcessResult cc =
      runProcess(kCloudCompare,
                 {"-SILENT", "-AUTO_SAVE", "OFF", "-O", (dir / "surface.ply").string(), "-M_EXPORT_FMT", "PLY",
                  "-PLY_EXPORT_FMT", "ASCII", "-SAVE_MESHES", "FILE", (dir / "cc.ply").string()},
                 std::chrono::seconds(120));
  ASSERT_EQ(cc.exitCode, 0) << cc.out << cc.err;
  const std::string header = headerOf(dir / "cc.ply");
  EXPECT_NE(header.find("scalar_std"), std::string::npos) << header;
  EXPECT_NE(header.find("element face 4"), std::string::npos) << header;
}

TEST(CloudCompare, APlyWithoutLabelsNamesTheFieldsThatWouldDo) {
  const TempDir dir;
  std::ofstream(dir / "plain.ply") << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                      "property float z\nend_header\n0 0 0\n";
  expectCliError(
      {"evaluate", "--pred-labels", (dir / "plain.ply").string(), "--gt-labels", (dir / "plain.ply").string()},
      {"plain.ply", "scalar_class", "label"});
}

TEST(CliLabels, AnOrganisedCloudWithNaNPointsPairsWithALabelFileCoveringEveryPoint) {
  const TempDir dir;
  const core::ClassTable table = core::ClassTable::standard();
  core::PointCloud cloud;
  core::PointLabels labels;
  for (int i = 0; i < 12; ++i) {
    cloud.points.emplace_back(i % 3 == 0 ? NAN : 0.1F * i, 0.0F, 1.0F);
    labels.classes.push_back(i % 2 == 0 ? 1 : 5);
    labels.instances.push_back(i % 2 == 0 ? 1 : 0);
  }
  cloud.width = 4;
  cloud.height = 3;
  io::writeLabelledCloud(dir / "organised.pcd", cloud, labels);
  io::writeSemanticKittiLabels(dir / "all.label", labels);
  const ProcessResult r = runCli({"evaluate", "--pred-labels", (dir / "all.label").string(), "--gt-labels",
                                  (dir / "organised.pcd").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["labels"]["accuracy"].get<double>(), 1.0) << r.out;
}

}  // namespace
}  // namespace pomeseg::test
