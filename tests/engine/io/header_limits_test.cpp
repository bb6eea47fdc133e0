#include "engine/core/memory_ceiling.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/label_files.h"
#include "tests/engine/io/io_test_helpers.h"
#include "tests/support/sparse_cloud.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace pomeseg::io {
namespace {

using pomeseg::test::TempDir;
using pomeseg::test::testData;
using pomeseg::test::writeFile;
using test::expectReadError;
using test::pcdHeader;

TEST(ReadLimits, ALowerPointLimitRejectsARealFile) {
  CloudReadOptions options;
  options.limits.maxPoints = 1000;
  expectReadError(testData("uw-apple/apple.pcd"), {"3161", "limit of 1000"}, options);
}

TEST(ReadLimits, TooManyValuesPerPoint) {
  TempDir dir;
  writeFile(dir / "wide.pcd", pcdHeader(1, "ascii", "x y z h", "4 4 4 4", "F F F F", "1 1 1 100000") + "1 2 3\n");
  expectReadError(dir / "wide.pcd", {"field 'h'", "COUNT"});
}

TEST(ReadLimits, HeaderWithoutNewlinesDoesNotHang) {
  TempDir dir;
  writeFile(dir / "oneline.pcd", std::string(3U << 20U, 'x'));
  expectReadError(dir / "oneline.pcd", {"no 'DATA' line"});
}

/// A binary x y z rgb PCD of `points` points whose body is a hole, in `dir`.
std::filesystem::path sparseCloud(const TempDir& dir, std::uint64_t points) {
  const auto path = dir / ("huge-" + std::to_string(points) + ".pcd");
  pomeseg::test::writeSparsePcd(path, points);
  return path;
}

TEST(MemoryCeiling, TheEstimateCountsPclsCopyAndOurs) {
  TempDir dir;
  const CloudFileInfo info = readCloudHeader(sparseCloud(dir, 1'000'000));
  // PCL's blob (16 bytes a point) and pomeseg's positions (12) and colours (3).
  EXPECT_EQ(estimatedReadBytes(info), 1'000'000U * (16 + 12 + 3));
  CloudFileInfo compressed = info;
  compressed.encoding = "binary_compressed";
  compressed.fileSize = 5'000'000;
  EXPECT_EQ(estimatedReadBytes(compressed), 1'000'000U * (2 * 16 + 12 + 3) + 5'000'000U);
  CloudFileInfo withIntensity = info;
  withIntensity.fields.push_back({"intensity", 'F', 4, 1});
  EXPECT_EQ(estimatedReadBytes(withIntensity), 1'000'000U * (20 + 12 + 3 + 4));
}

TEST(MemoryCeiling, A20MillionPointCloudAboveTheCeilingIsRefusedBeforeAnyAllocation) {
  TempDir dir;
  const auto path = sparseCloud(dir, 20'000'000);
  CloudReadOptions options;
  options.limits.maxMemoryBytes = 256U << 20U;
  expectReadError(path, {"20000000 points", "needs about 591 MiB", "memory ceiling of 256 MiB"}, options);
  // What the caller adds per point counts too: 1 M points fit in 256 MiB alone, not with 300 bytes each on top.
  const auto small = sparseCloud(dir, 1'000'000);
  options.extraBytesPerPoint = 300;
  expectReadError(small, {"needs about 316 MiB"}, options);
  // No ceiling (0): the read goes ahead and reaches the data (all zero here: a million points at the origin).
  options.limits.maxMemoryBytes = 0;
  options.extraBytesPerPoint = 0;
  EXPECT_EQ(readCloud(small, options).cloud.size(), 1'000'000U);
}

TEST(MemoryCeiling, SemanticKittiFilesAboveTheCeilingAreRefusedBeforeTheirBytesAreRead) {
  TempDir dir;
  const core::MemoryCeiling previous = core::memoryCeiling();
  core::setMemoryCeiling(256U << 20U, "the test's ceiling");
  // Sparse files: 25 M points of x y z intensity (400 MB) and 50 M labels (200 MB), reading each needs twice that.
  const auto bin = dir / "huge.bin";
  writeFile(bin, "");
  std::filesystem::resize_file(bin, 25'000'000ULL * 16U);
  const auto label = dir / "huge.label";
  writeFile(label, "");
  std::filesystem::resize_file(label, 50'000'000ULL * 4U);
  const auto expectRefused = [](const auto& read, const std::vector<std::string>& parts) {
    try {
      read();
      ADD_FAILURE() << "read above the ceiling";
    } catch (const core::InputError& e) {
      for (const std::string& part : parts) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      }
    }
  };
  expectRefused([&] { (void)readKittiBin(bin); },
                {"huge.bin", "25000000 points", "needs about 763 MiB", "memory ceiling of 256 MiB"});
  expectRefused([&] { (void)readSemanticKittiLabels(label, 50'000'000U, core::ClassTable::standard()); },
                {"huge.label", "50000000 labels", "needs about 381 MiB", "memory ceiling of 256 MiB"});
  core::setMemoryCeiling(previous.bytes, previous.source);
}

TEST(CloudHeader, ReportsFieldsWithoutReadingTheBody) {
  const CloudFileInfo info = readCloudHeader(testData("pcl-data/mOSD/test55.pcd"));
  EXPECT_EQ(info.format, CloudFormat::Pcd);
  EXPECT_EQ(info.points, 307200U);
  ASSERT_EQ(info.fields.size(), 5U);
  EXPECT_EQ(info.fields[0].name, "label");
  EXPECT_EQ(info.fields[0].type, 'U');
  EXPECT_EQ(info.fields[4].name, "rgba");
  EXPECT_EQ(info.pointStep(), 20U);
  EXPECT_TRUE(info.hasField("rgba"));
}

}  // namespace
}  // namespace pomeseg::io
