// The label formats: one list for the CLI and the GUI, extensions, and the writer every export goes through.
#include "engine/annotation/label_export.h"

#include "engine/core/error.h"
#include "engine/io/json_file.h"
#include "engine/io/label_files.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace pomeseg::annotation {
namespace {

/// 400 points: a sphere of apple instance 3 (r = 4 cm) and some leaf points.
void sphereAndLeaves(core::PointCloud& cloud, core::PointLabels& labels) {
  labels = core::PointLabels::unlabelled(0);
  for (int i = 0; i < 400; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / 300.0;
    const bool apple = i < 300;
    const double r = apple ? std::sqrt(std::max(0.0, 1.0 - z * z)) : 0.0;
    const double phi = i * 2.39996;
    cloud.points.emplace_back(apple ? Eigen::Vector3f(static_cast<float>(0.04 * r * std::cos(phi)),
                                                      static_cast<float>(0.04 * r * std::sin(phi)),
                                                      static_cast<float>(0.04 * z))
                                    : Eigen::Vector3f(0.2F + 0.001F * static_cast<float>(i), 0.F, 0.F));
    cloud.colors.push_back({200, 30, 30});
    labels.classes.push_back(apple ? 1 : 2);
    labels.instances.push_back(apple ? 3 : 0);
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
}

TEST(LabelFormats, OneListWithNamesExtensionsAndWhatReadsBack) {
  const auto& formats = labelFormats();
  ASSERT_EQ(formats.size(), 4U);
  for (const auto& f : formats) {
    EXPECT_EQ(labelFormatFromName(f.name), f.format) << f.name;
    EXPECT_EQ(labelFormatOfPath(std::string("x") + f.extension), f.format) << f.extension;
  }
  EXPECT_EQ(labelFormatOfPath("SCAN.LABEL"), LabelFormat::SemanticKitti) << "any case";
  EXPECT_FALSE(labelFormatOfPath("scan.xyz").has_value());
  EXPECT_FALSE(labelFormatFromName("kitti").has_value());
  EXPECT_FALSE(formats.back().readable) << "apples.json cannot be imported as labels";
  EXPECT_EQ(withLabelExtension("run/scan", LabelFormat::SemanticKitti), "run/scan.label");
  EXPECT_EQ(withLabelExtension("run/scan.pcd", LabelFormat::Ply), "run/scan.ply");
  EXPECT_EQ(withLabelExtension("run/scan.v2", LabelFormat::Pcd), "run/scan.v2.pcd");
}

TEST(WriteLabels, EveryFormatWritesWhatReadsBack) {
  test::TempDir dir;
  core::PointCloud cloud;
  core::PointLabels labels;
  sphereAndLeaves(cloud, labels);
  const core::ClassTable table = core::ClassTable::standard();

  const auto kitti = writeLabels(dir / "scan", LabelFormat::SemanticKitti, cloud, labels, table, {.cloudBeside = true});
  ASSERT_EQ(kitti.size(), 3U);
  EXPECT_EQ(io::readSemanticKittiLabels(kitti[0], cloud.size(), table).classes, labels.classes);
  EXPECT_EQ(io::readKittiBin(kitti[1]).size(), cloud.size());
  EXPECT_TRUE(std::filesystem::exists(dir / "scan.pcd"));
  EXPECT_EQ(writeLabels(dir / "gui", LabelFormat::SemanticKitti, cloud, labels, table).size(), 2U)
      << "the GUI's save writes no cloud beside";

  for (const LabelFormat format : {LabelFormat::Pcd, LabelFormat::Ply}) {
    const auto files = writeLabels(dir / "labelled", format, cloud, labels, table);
    ASSERT_EQ(files.size(), 1U);
    const io::LabelledCloud back = io::readLabelledCloud(files[0], table);
    EXPECT_EQ(back.labels.classes, labels.classes) << files[0];
    EXPECT_EQ(back.labels.instances, labels.instances) << files[0];
  }

  const auto apples = writeLabels(dir / "apples", LabelFormat::ApplesJson, cloud, labels, table);
  const nlohmann::json j = io::readJsonFile(apples.at(0));
  ASSERT_EQ(j["apples"].size(), 1U);
  EXPECT_EQ(j["apples"][0]["id"], 3);
  EXPECT_NEAR(j["apples"][0]["radius"].get<double>(), 0.04, 0.002);

  EXPECT_THROW((void)writeLabels(dir / "no" / "folder" / "x", LabelFormat::Pcd, cloud, labels, table),
               core::InputError);
}

}  // namespace
}  // namespace pomeseg::annotation
