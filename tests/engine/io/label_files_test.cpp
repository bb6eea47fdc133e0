// Label files round-trip losslessly (SemanticKITTI .label + .bin, labelled PCD and PLY, class
// tables), and bad imports fail with a clear error without touching what was there.
#include "engine/io/label_files.h"

#include "engine/core/error.h"
#include "engine/io/cloud_reader.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <tuple>

namespace pomeseg::io {
namespace {

using test::TempDir;

core::PointCloud randomCloud(std::size_t n, std::uint32_t seed = 1) {
  core::PointCloud c;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  for (std::size_t i = 0; i < n; ++i) {
    c.points.emplace_back(u(rng), u(rng), u(rng));
    c.colors.push_back({static_cast<std::uint8_t>(rng() % 256), static_cast<std::uint8_t>(rng() % 256),
                        static_cast<std::uint8_t>(rng() % 256)});
  }
  c.width = static_cast<std::uint32_t>(n);
  return c;
}

core::PointLabels randomLabels(std::size_t n, bool entropy, std::uint32_t seed = 2) {
  core::PointLabels l = core::PointLabels::unlabelled(n);
  std::mt19937 rng(seed);
  for (std::size_t i = 0; i < n; ++i) {
    l.classes[i] = static_cast<std::uint16_t>(rng() % 6);
    l.instances[i] = l.classes[i] == 1 ? static_cast<std::uint16_t>(1 + rng() % 65000) : 0;
  }
  if (entropy) {
    l.entropy.resize(n);
    for (auto& e : l.entropy) {
      e = static_cast<float>(rng() % 1000) / 317.0F;
    }
  }
  return l;
}

std::string bytesOf(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(LabelFiles, SemanticKittiRoundTripsWithItsBitLayout) {
  TempDir dir;
  const core::PointLabels labels = randomLabels(5000, false);
  writeSemanticKittiLabels(dir / "scan.label", labels);
  EXPECT_EQ(std::filesystem::file_size(dir / "scan.label"), 5000U * 4U);
  // Lower 16 bits class, upper 16 instance, little-endian.
  const std::string bytes = bytesOf(dir / "scan.label");
  std::uint32_t first = 0;
  std::memcpy(&first, bytes.data(), 4);
  EXPECT_EQ(first & 0xFFFFU, labels.classes[0]);
  EXPECT_EQ(first >> 16U, labels.instances[0]);
  EXPECT_EQ(readSemanticKittiLabels(dir / "scan.label", 5000, core::ClassTable::standard()), labels);

  const core::PointCloud cloud = randomCloud(5000);
  writeKittiBin(dir / "scan.bin", cloud);
  EXPECT_EQ(std::filesystem::file_size(dir / "scan.bin"), 5000U * 16U);
  const core::PointCloud back = readKittiBin(dir / "scan.bin");
  ASSERT_EQ(back.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_EQ(back.points[i], cloud.points[i]) << i;
  }
  ASSERT_NE(back.field("intensity"), nullptr);
}

TEST(LabelFiles, BadSemanticKittiImportsNameTheirFault) {
  TempDir dir;
  const core::ClassTable table = core::ClassTable::standard();
  const auto expectError = [&](const std::filesystem::path& p, std::size_t points, const std::string& part) {
    try {
      (void)readSemanticKittiLabels(p, points, table);
      ADD_FAILURE() << "accepted " << p;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos) << e.what();
    }
  };
  expectError(dir / "missing.label", 10, "no such file");
  writeSemanticKittiLabels(dir / "ten.label", core::PointLabels::unlabelled(10));
  expectError(dir / "ten.label", 11, "has 10 labels but the cloud has 11 points");
  { std::ofstream(dir / "odd.label", std::ios::binary) << "abcdefg"; }
  expectError(dir / "odd.label", 2, "not a SemanticKITTI label file");
  core::PointLabels unknown = core::PointLabels::unlabelled(3);
  unknown.classes[2] = 77;
  writeSemanticKittiLabels(dir / "unknown.label", unknown);
  expectError(dir / "unknown.label", 3, "class id 77 at point 2 is not in the class table");
  EXPECT_THROW((void)readKittiBin(dir / "odd.label"), core::InputError);
  std::ofstream(dir / "empty.bin", std::ios::binary).flush();
  EXPECT_THROW((void)readKittiBin(dir / "empty.bin"), core::InputError);
}

TEST(LabelFiles, LabelledPcdAndPlyRoundTripLosslessly) {
  TempDir dir;
  const core::ClassTable table = core::ClassTable::standard();
  const core::PointCloud cloud = randomCloud(3000);
  const core::PointLabels labels = randomLabels(3000, true);
  for (const char* name : {"labelled.pcd", "labelled.ply"}) {
    for (const CloudEncoding encoding : {CloudEncoding::Binary, CloudEncoding::Ascii}) {
      writeLabelledCloud(dir / name, cloud, labels, encoding);
      const LabelledCloud back = readLabelledCloud(dir / name, table);
      EXPECT_TRUE(back.hadLabels);
      EXPECT_EQ(back.labels.classes, labels.classes) << name;
      EXPECT_EQ(back.labels.instances, labels.instances) << name;
      ASSERT_EQ(back.labels.entropy.size(), labels.entropy.size()) << name;
      if (encoding == CloudEncoding::Binary) {
        EXPECT_EQ(back.labels.entropy, labels.entropy) << name << ": binary files are bit-exact";
      }
      for (std::size_t i = 0; i < labels.entropy.size(); ++i) {
        ASSERT_NEAR(back.labels.entropy[i], labels.entropy[i], 1e-5F * (1.0F + labels.entropy[i])) << name << " " << i;
      }
      ASSERT_EQ(back.cloud.size(), cloud.size());
      EXPECT_EQ(back.cloud.colors, cloud.colors);
      EXPECT_TRUE(back.cloud.fields.empty()) << "label fields are taken out of the cloud";
    }
  }
  // PCL's PointXYZRGBL convention: `label` is an unsigned 32-bit field; `object` beside it.
  writeLabelledCloud(dir / "pcl.pcd", cloud, labels, CloudEncoding::Ascii);
  const std::string header = bytesOf(dir / "pcl.pcd").substr(0, 400);
  EXPECT_NE(header.find("FIELDS x y z rgb label object entropy"), std::string::npos) << header;
  EXPECT_NE(header.find("TYPE F F F "), std::string::npos) << header;
  EXPECT_NE(header.find(" U U F\n"), std::string::npos) << header;  // label, object: uint32; entropy: float
  const std::string ply = bytesOf(dir / "labelled.ply").substr(0, 1200);
  // CloudCompare loads a PLY property only when its name starts with scalar_ (tests/app/cli/cli_cloudcompare_test).
  EXPECT_NE(ply.find("property uint scalar_class"), std::string::npos) << ply;
  EXPECT_NE(ply.find("property uint scalar_instance"), std::string::npos) << ply;
  EXPECT_NE(ply.find("property float scalar_entropy"), std::string::npos) << ply;
}

TEST(LabelFiles, EveryNamingOfTheLabelFieldsReads) {
  TempDir dir;
  const core::ClassTable table = core::ClassTable::standard();
  // As CloudCompare saves edited labels: floats named scalar_*; as older pomeseg and PCL wrote: class / label.
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string body = "end_header\n0 0 0 1 7 0.5\n1 0 0 2 0 0.25\n0 1 0 1 7 0\n";
  for (const auto& [cls, instance, entropy] :
       {std::tuple{"scalar_class", "scalar_instance", "scalar_entropy"}, std::tuple{"class", "instance", "entropy"},
        std::tuple{"label", "object", "entropy"}, std::tuple{"scalar_label", "scalar_object", "scalar_entropy"}}) {
    std::ofstream(dir / "named.ply") << header << "property float " << cls << "\nproperty float " << instance
                                     << "\nproperty float " << entropy << "\n"
                                     << body;
    const LabelledCloud back = readLabelledCloud(dir / "named.ply", table);
    EXPECT_TRUE(back.hadLabels) << cls;
    EXPECT_EQ(back.labels.classes, (std::vector<std::uint16_t>{1, 2, 1})) << cls;
    EXPECT_EQ(back.labels.instances, (std::vector<std::uint16_t>{7, 0, 7})) << instance;
    EXPECT_EQ(back.labels.entropy, (std::vector<float>{0.5F, 0.25F, 0.0F})) << entropy;
    EXPECT_TRUE(back.cloud.fields.empty()) << cls;
  }
}

TEST(LabelFiles, AnOrganisedCloudKeepsOneLabelPerPointNaNIncludedWhenAsked) {
  TempDir dir;
  const core::ClassTable table = core::ClassTable::standard();
  core::PointCloud cloud = randomCloud(6);
  cloud.points[2] = Eigen::Vector3f::Constant(NAN);
  cloud.points[4] = Eigen::Vector3f::Constant(NAN);
  cloud.width = 3;
  cloud.height = 2;
  core::PointLabels labels = core::PointLabels::unlabelled(6);
  labels.classes = {1, 1, 0, 2, 0, 5};
  writeLabelledCloud(dir / "organised.pcd", cloud, labels);
  const LabelledCloud kept = readLabelledCloud(dir / "organised.pcd", table, true);
  EXPECT_EQ(kept.labels.classes, labels.classes) << "every stored point keeps its label";
  EXPECT_EQ(kept.cloud.size(), 6U);
  const LabelledCloud dropped = readLabelledCloud(dir / "organised.pcd", table);
  EXPECT_EQ(dropped.labels.classes, (std::vector<std::uint16_t>{1, 1, 2, 5})) << "NaN points go with their labels";
}

TEST(LabelFiles, ACloudWithoutLabelFieldsIsUnlabelledAndBadFieldsAreRefused) {
  TempDir dir;
  const core::ClassTable table = core::ClassTable::standard();
  const LabelledCloud plain = readLabelledCloud(test::testData("uw-apple/apple.pcd"), table);
  EXPECT_FALSE(plain.hadLabels);
  EXPECT_EQ(plain.labels.size(), plain.cloud.size());
  // A fractional or unknown class id in a file is an error naming the point; the file stays.
  core::PointCloud cloud = randomCloud(4);
  cloud.fields.push_back({"label", {1.0F, 2.5F, 1.0F, 0.0F}});
  writeCloud(dir / "fraction.pcd", cloud, CloudEncoding::Ascii);
  const std::string before = bytesOf(dir / "fraction.pcd");
  try {
    (void)readLabelledCloud(dir / "fraction.pcd", table);
    ADD_FAILURE() << "accepted a fractional class";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at point 1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(bytesOf(dir / "fraction.pcd"), before);
  cloud.fields.back().values = {1.0F, 9.0F, 1.0F, 0.0F};
  writeCloud(dir / "unknown.pcd", cloud, CloudEncoding::Ascii);
  EXPECT_THROW((void)readLabelledCloud(dir / "unknown.pcd", table), core::InputError);
  // A mismatched write is refused and leaves the previous file.
  EXPECT_THROW(writeLabelledCloud(dir / "fraction.pcd", cloud, core::PointLabels::unlabelled(3)), core::InputError);
  EXPECT_EQ(bytesOf(dir / "fraction.pcd"), before);
}

TEST(LabelFiles, ClassTablesRoundTripAndBadOnesAreRefused) {
  TempDir dir;
  core::ClassTable table = core::ClassTable::standard();
  table.entries.push_back({9, "pear", {10, 200, 30}, true});
  writeClassTable(dir / "classes.json", table);
  const core::ClassTable back = readClassTable(dir / "classes.json");
  ASSERT_EQ(back.entries.size(), table.entries.size());
  EXPECT_EQ(back.find(9)->name, "pear");
  EXPECT_TRUE(back.find(std::string("pear"))->things);
  EXPECT_EQ(back.find(1)->color, (core::Rgb8{220, 40, 40}));
  const auto bad = [&](const std::string& text, const std::string& part) {
    std::ofstream(dir / "bad.json") << text;
    try {
      (void)readClassTable(dir / "bad.json");
      ADD_FAILURE() << "accepted " << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  bad(R"({"classes":[{"id":1,"name":"apple","color":[1,2,3]}]})", "no class 0");
  bad(R"({"classes":[{"id":0,"name":"a","color":[1,2,3]},{"id":0,"name":"b","color":[1,2,3]}]})", "appears twice");
  bad(R"({"classes":[{"id":0,"name":"a","color":[1,2]}]})", "color");
  bad(R"({"classes":[{"id":70000,"name":"a","color":[1,2,3]}]})", "outside");
  bad(R"({"classes":[{"id":0,"name":"a"}]})", "not a class table");
  // Numbers that are not integers (found by folder_fuzzer: 4.2e52 overflowed an int): refused, not truncated.
  bad(R"({"classes":[{"id":0,"name":"a","color":[1,4.22e52,3]}]})", "a colour channel must be an integer in 0..255");
  bad(R"({"classes":[{"id":0.5,"name":"a","color":[1,2,3]}]})", "class id must be an integer");
  bad(R"({"classes":[{"id":0,"name":"a","color":[1,2,300]}]})", "a colour channel is 300, outside 0..255");
  bad("not json", "not valid JSON");
}

}  // namespace
}  // namespace pomeseg::io
