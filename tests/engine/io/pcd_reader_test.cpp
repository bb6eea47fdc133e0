#include "engine/io/cloud_reader.h"
#include "engine/io/cloud_writer.h"
#include "tests/engine/io/io_test_helpers.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>

namespace pomeseg::io {
namespace {

using pomeseg::test::copyTruncated;
using pomeseg::test::readFile;
using pomeseg::test::TempDir;
using pomeseg::test::testData;
using pomeseg::test::writeFile;
using test::expectReadError;
using test::pcdHeader;

// ---- real sensor files -------------------------------------------------------------------------

TEST(PcdReader, ReadsTheRealAppleAsciiCloud) {
  const LoadedCloud loaded = readCloud(testData("uw-apple/apple.pcd"));
  EXPECT_EQ(loaded.info.encoding, "ascii");
  EXPECT_EQ(loaded.info.points, 3161U);
  ASSERT_EQ(loaded.cloud.size(), 3161U);
  EXPECT_TRUE(loaded.cloud.hasColors());
  ASSERT_NE(loaded.cloud.field("imX"), nullptr);
  EXPECT_FLOAT_EQ(loaded.cloud.field("imX")->values[0], 314.F);
  EXPECT_FLOAT_EQ(loaded.cloud.points[0].x(), -0.0077637597F);
  // A single apple ~8 cm across: every extent between 6 and 10 cm.
  const auto extent = loaded.cloud.bounds().extent();
  for (int a = 0; a < 3; ++a) {
    EXPECT_GT(extent[a], 0.06F);
    EXPECT_LT(extent[a], 0.10F);
  }
  // Mostly red: the mean red channel dominates green.
  double red = 0;
  double green = 0;
  for (const auto& c : loaded.cloud.colors) {
    red += c.r;
    green += c.g;
  }
  EXPECT_GT(red, green);
}

TEST(PcdReader, ReadsAnOrganisedLabelledTabletopScene) {
  const LoadedCloud loaded = readCloud(testData("pcl-data/mOSD/test55.pcd"));
  EXPECT_EQ(loaded.info.encoding, "binary_compressed");
  EXPECT_EQ(loaded.info.width, 640U);
  EXPECT_EQ(loaded.info.height, 480U);
  EXPECT_EQ(loaded.info.points, 307200U);
  EXPECT_GT(loaded.nonFinitePoints, 0U);
  EXPECT_EQ(loaded.cloud.size() + loaded.nonFinitePoints, 307200U);
  EXPECT_EQ(loaded.cloud.height, 1U);  // dropping NaN points unorganises the cloud
  EXPECT_TRUE(loaded.cloud.valid());
  ASSERT_EQ(loaded.warnings.size(), 1U);
  EXPECT_NE(loaded.warnings[0].find("NaN"), std::string::npos);
  const auto* label = loaded.cloud.field("label");
  ASSERT_NE(label, nullptr);
  // test55 is a complex scene: labels of at least 10 objects (label / 10 - 1 for label >= 20).
  std::set<int> objects;
  for (const float v : label->values) {
    if (v >= 20.F) {
      objects.insert(static_cast<int>(v) / 10 - 1);
    }
  }
  EXPECT_GE(objects.size(), 10U);
  for (const auto& p : loaded.cloud.points) {
    ASSERT_TRUE(p.allFinite());
  }
}

TEST(PcdReader, KeepsNonFinitePointsAndOrganisationOnRequest) {
  CloudReadOptions options;
  options.keepNonFinite = true;
  const LoadedCloud loaded =
      readCloud(testData("pcl-test/grabber_sequences/frame_20121214T142255.814212.pcd"), options);
  EXPECT_EQ(loaded.cloud.size(), 307200U);
  EXPECT_EQ(loaded.cloud.width, 640U);
  EXPECT_EQ(loaded.cloud.height, 480U);
  EXPECT_TRUE(loaded.cloud.isOrganized());
  EXPECT_GT(loaded.nonFinitePoints, 0U);
  EXPECT_TRUE(loaded.warnings.empty());
}

TEST(PcdReader, ReadsACloudWithoutColour) {
  const LoadedCloud loaded = readCloud(testData("pcl-data/tutorials/pairwise/capture0001.pcd"));
  EXPECT_FALSE(loaded.cloud.hasColors());
  EXPECT_GT(loaded.cloud.size(), 200000U);
  EXPECT_GT(loaded.cloud.bounds().min.z(), 0.5F);  // a sensor cloud: everything in front of the camera
}

TEST(PcdReader, ReadsTheGrabberSequence) {
  for (const auto& entry : std::filesystem::directory_iterator(testData("pcl-test/grabber_sequences"))) {
    const LoadedCloud loaded = readCloud(entry.path());
    EXPECT_EQ(loaded.info.points, 307200U) << entry.path();
    EXPECT_GT(loaded.cloud.size(), 100000U) << entry.path();
  }
}

// ---- broken files --------------------------------------------------------------------------------

/// Where a binary_compressed body starts (after "DATA binary_compressed\n"); fails the test if it has none.
std::size_t compressedDataOffset(const std::string& bytes) {
  const std::string marker = "DATA binary_compressed\n";
  const std::size_t at = bytes.find(marker);
  if (at == std::string::npos || at + marker.size() + 2000 > bytes.size()) {
    throw std::runtime_error("not a binary_compressed PCD of at least 2000 bytes of data");
  }
  return at + marker.size();
}

class BrokenPcd : public testing::Test {
 protected:
  TempDir dir;
};

TEST_F(BrokenPcd, MissingFile) {
  expectReadError(dir / "nope.pcd", {"no such file"});
}

TEST_F(BrokenPcd, Directory) {
  std::filesystem::create_directory(dir / "folder.pcd");
  expectReadError(dir / "folder.pcd", {"directory"});
}

TEST_F(BrokenPcd, ZeroBytes) {
  writeFile(dir / "zero.pcd", "");
  expectReadError(dir / "zero.pcd", {"empty file"});
}

TEST_F(BrokenPcd, RandomBytes) {
  std::string junk(4096, '\0');
  for (std::size_t i = 0; i < junk.size(); ++i) {
    junk[i] = static_cast<char>((i * 2654435761U) >> 13U);
  }
  writeFile(dir / "junk.pcd", junk);
  expectReadError(dir / "junk.pcd", {"not a PCD file"});
}

TEST_F(BrokenPcd, UnknownExtension) {
  expectReadError(dir / "cloud.xyz", {"unknown point cloud format"});
}

TEST_F(BrokenPcd, TruncatedBinaryCompressed) {
  copyTruncated(testData("pcl-data/mOSD/test55.pcd"), dir / "cut.pcd", 400000);
  expectReadError(dir / "cut.pcd", {"truncated"});
}

TEST_F(BrokenPcd, TruncatedJustAfterTheHeader) {
  const std::string full = readFile(testData("pcl-data/mOSD/test55.pcd"));
  const std::size_t data = compressedDataOffset(full);
  writeFile(dir / "cut.pcd", full.substr(0, data + 4));
  expectReadError(dir / "cut.pcd", {"truncated"});
}

TEST_F(BrokenPcd, CorruptCompressedPayload) {
  std::string bytes = readFile(testData("pcl-data/mOSD/test55.pcd"));
  const std::size_t data = compressedDataOffset(bytes);
  for (std::size_t i = data + 8; i < data + 2000; ++i) {
    bytes[i] = static_cast<char>(0xFF);  // LZF control bytes that reference data before the start
  }
  writeFile(dir / "corrupt.pcd", bytes);
  expectReadError(dir / "corrupt.pcd", {"malformed"});
}

TEST_F(BrokenPcd, CompressedSizesThatDisagreeWithTheHeader) {
  std::string bytes = readFile(testData("pcl-data/mOSD/test55.pcd"));
  const std::size_t data = compressedDataOffset(bytes);
  const std::uint32_t wrong = 12345;
  std::memcpy(bytes.data() + data + 4, &wrong, 4);
  writeFile(dir / "sizes.pcd", bytes);
  expectReadError(dir / "sizes.pcd", {"corrupt compressed data"});
}

TEST_F(BrokenPcd, TruncatedBinary) {
  core::PointCloud cloud;
  cloud.points = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  cloud.width = 3;
  writeCloud(dir / "full.pcd", cloud, CloudEncoding::Binary);
  // PCL pads binary files to a page; cut inside the point data itself.
  const std::string bytes = readFile(dir / "full.pcd");
  const std::size_t data = bytes.find("DATA binary\n") + 12;
  copyTruncated(dir / "full.pcd", dir / "cut.pcd", data + 20);
  expectReadError(dir / "cut.pcd", {"truncated", "36 bytes"});
}

TEST_F(BrokenPcd, TruncatedAscii) {
  copyTruncated(testData("uw-apple/apple.pcd"), dir / "cut.pcd", 60000);
  expectReadError(dir / "cut.pcd", {"line"});
}

TEST_F(BrokenPcd, FewerAsciiLinesThanDeclared) {
  writeFile(dir / "few.pcd", pcdHeader(4) + "1.0000 2.0000 3.0000\n4.0000 5.0000 6.0000\n\n");
  expectReadError(dir / "few.pcd", {"truncated", "declares 4 points", "has 2"});
}

TEST_F(BrokenPcd, NonNumericValue) {
  writeFile(dir / "abc.pcd", pcdHeader(2) + "1 2 3\n4 abc 6\n");
  expectReadError(dir / "abc.pcd", {"line 13", "'abc' is not a number"});
}

TEST_F(BrokenPcd, WrongNumberOfColumns) {
  writeFile(dir / "cols.pcd", pcdHeader(2) + "1.0 2.0 3.0\n4.0 5.0\n");
  expectReadError(dir / "cols.pcd", {"line 13", "has 2 values", "needs 3"});
}

TEST_F(BrokenPcd, FieldCountsThatDisagree) {
  writeFile(dir / "sizes.pcd", pcdHeader(1, "ascii", "x y z", "4 4", "F F F") + "1 2 3\n");
  expectReadError(dir / "sizes.pcd", {"3 FIELDS", "2 SIZE"});
}

TEST_F(BrokenPcd, BadType) {
  writeFile(dir / "type.pcd", pcdHeader(1, "ascii", "x y z", "4 4 4", "F F Q") + "1 2 3\n");
  expectReadError(dir / "type.pcd", {"field 'z'", "TYPE 'Q'"});
}

TEST_F(BrokenPcd, BadSize) {
  writeFile(dir / "size.pcd", pcdHeader(1, "ascii", "x y z", "4 4 3") + "1 2 3\n");
  expectReadError(dir / "size.pcd", {"field 'z'", "SIZE '3'"});
}

TEST_F(BrokenPcd, NoCoordinates) {
  writeFile(dir / "noxyz.pcd", pcdHeader(1, "ascii", "a b c") + "1 2 3\n");
  expectReadError(dir / "noxyz.pcd", {"no 'x' field"});
}

TEST_F(BrokenPcd, IntegerCoordinates) {
  writeFile(dir / "intxyz.pcd", pcdHeader(1, "ascii", "x y z", "4 4 4", "I F F") + "1 2 3\n");
  expectReadError(dir / "intxyz.pcd", {"field 'x'", "float"});
}

TEST_F(BrokenPcd, PointsThatDisagreeWithWidthTimesHeight) {
  std::string text = pcdHeader(3) + "1 2 3\n4 5 6\n7 8 9\n";
  text.replace(text.find("POINTS 3"), 8, "POINTS 2");
  writeFile(dir / "points.pcd", text);
  expectReadError(dir / "points.pcd", {"POINTS 2", "WIDTH x HEIGHT"});
}

TEST_F(BrokenPcd, NegativeWidth) {
  std::string text = pcdHeader(1) + "1 2 3\n";
  text.replace(text.find("WIDTH 1"), 7, "WIDTH -1");
  writeFile(dir / "neg.pcd", text);
  expectReadError(dir / "neg.pcd", {"WIDTH '-1'"});
}

TEST_F(BrokenPcd, DuplicateKeyword) {
  std::string text = pcdHeader(1) + "1 2 3\n";
  text.insert(text.find("WIDTH"), "WIDTH 1\n");
  writeFile(dir / "dup.pcd", text);
  expectReadError(dir / "dup.pcd", {"'WIDTH' appears twice"});
}

TEST_F(BrokenPcd, UnknownDataEncoding) {
  writeFile(dir / "enc.pcd", pcdHeader(1, "zipped") + "1 2 3\n");
  expectReadError(dir / "enc.pcd", {"DATA must be"});
}

TEST_F(BrokenPcd, HugePointCountFailsBeforeAllocating) {
  writeFile(dir / "huge.pcd", pcdHeader(100'000'000'000ULL, "binary") + "0123456789");
  expectReadError(dir / "huge.pcd", {"limit"});
}

TEST_F(BrokenPcd, LargeButAllowedCountWithNoDataIsTruncated) {
  writeFile(dir / "big.pcd", pcdHeader(50'000'000ULL, "binary") + "0123456789");
  expectReadError(dir / "big.pcd", {"truncated", "600000000 bytes"});
}

TEST_F(BrokenPcd, NoPoints) {
  writeFile(dir / "empty.pcd", pcdHeader(0));
  expectReadError(dir / "empty.pcd", {"contains no points"});
}

TEST_F(BrokenPcd, OnlyNonFinitePoints) {
  writeFile(dir / "nan.pcd", pcdHeader(3) + "nan nan nan\n1 inf 2\n-inf 0 0\n");
  expectReadError(dir / "nan.pcd", {"no point with finite coordinates", "all 3"});
}

TEST(PcdReaderNonFinite, SomeNonFinitePointsAreDroppedAndCounted) {
  TempDir dir;
  writeFile(dir / "some.pcd", pcdHeader(4) + "1 2 3\nnan 0 0\n4 5 inf\n7 8 9\n");
  const LoadedCloud loaded = readCloud(dir / "some.pcd");
  EXPECT_EQ(loaded.cloud.size(), 2U);
  EXPECT_EQ(loaded.nonFinitePoints, 2U);
  EXPECT_EQ(loaded.cloud.points[1], Eigen::Vector3f(7, 8, 9));
  ASSERT_EQ(loaded.warnings.size(), 1U);
  EXPECT_NE(loaded.warnings[0].find("dropped 2 points"), std::string::npos);
}

TEST(PcdReaderFields, UnknownAndMultiValuedFieldsAreKeptOrReported) {
  TempDir dir;
  writeFile(dir / "fields.pcd",
            pcdHeader(2, "ascii", "x y z curvature histogram", "4 4 4 4 4", "F F F F F", "1 1 1 1 3") +
                "1 2 3 0.5 1 2 3\n4 5 6 0.25 4 5 6\n");
  const LoadedCloud loaded = readCloud(dir / "fields.pcd");
  ASSERT_NE(loaded.cloud.field("curvature"), nullptr);
  EXPECT_FLOAT_EQ(loaded.cloud.field("curvature")->values[1], 0.25F);
  EXPECT_EQ(loaded.cloud.field("histogram"), nullptr);
  ASSERT_EQ(loaded.warnings.size(), 1U);
  EXPECT_NE(loaded.warnings[0].find("histogram"), std::string::npos);
}

TEST(PcdReaderFields, DoubleCoordinatesAndIntegerFields) {
  TempDir dir;
  writeFile(dir / "mixed.pcd", pcdHeader(1, "ascii", "x y z label weight", "8 8 8 2 1", "F F F U I", "1 1 1 1 1") +
                                   "1.5 -2.25 3 65535 -7\n");
  const LoadedCloud loaded = readCloud(dir / "mixed.pcd");
  EXPECT_EQ(loaded.cloud.points[0], Eigen::Vector3f(1.5F, -2.25F, 3.F));
  EXPECT_FLOAT_EQ(loaded.cloud.field("label")->values[0], 65535.F);
  EXPECT_FLOAT_EQ(loaded.cloud.field("weight")->values[0], -7.F);
}

}  // namespace
}  // namespace pomeseg::io
