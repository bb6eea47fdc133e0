#include "engine/io/cloud_reader.h"
#include "tests/engine/io/io_test_helpers.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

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
