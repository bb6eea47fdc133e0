#include "engine/io/cloud_reader.h"
#include "tests/engine/io/io_test_helpers.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace pomeseg::io {
namespace {

using pomeseg::test::copyTruncated;
using pomeseg::test::TempDir;
using pomeseg::test::writeFile;
using test::expectReadError;

std::string plyHeader(const std::string& format, const std::string& body) {
  return "ply\nformat " + format + " 1.0\ncomment made by a pomeseg test\n" + body + "end_header\n";
}

template <typename T>
void append(std::string& bytes, T value, bool bigEndian = false) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (bigEndian) {
    std::reverse(raw, raw + sizeof(T));
  }
  bytes.append(raw, sizeof(T));
}

class PlyReader : public testing::Test {
 protected:
  TempDir dir;
};

TEST_F(PlyReader, AsciiWithColourIntensityAndFaces) {
  writeFile(dir / "mesh.ply",
            plyHeader("ascii",
                      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float intensity\n"
                      "element face 1\nproperty list uchar int vertex_indices\n") +
                "1 2 3 255 0 0 0.5\n4 5 6 0 255 0 0.75\n7 8 9 0 0 255 1\n3 0 1 2\n");
  const LoadedCloud loaded = readCloud(dir / "mesh.ply");
  ASSERT_EQ(loaded.cloud.size(), 3U);
  EXPECT_EQ(loaded.cloud.points[2], Eigen::Vector3f(7, 8, 9));
  ASSERT_TRUE(loaded.cloud.hasColors());
  EXPECT_EQ(loaded.cloud.colors[0], (core::Rgb8{255, 0, 0}));
  EXPECT_EQ(loaded.cloud.colors[1], (core::Rgb8{0, 255, 0}));
  EXPECT_EQ(loaded.cloud.colors[2], (core::Rgb8{0, 0, 255}));
  ASSERT_NE(loaded.cloud.field("intensity"), nullptr);
  EXPECT_FLOAT_EQ(loaded.cloud.field("intensity")->values[1], 0.75F);
}

TEST_F(PlyReader, BinaryLittleEndian) {
  std::string bytes = plyHeader("binary_little_endian",
                                "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
                                "property uchar red\nproperty uchar green\nproperty uchar blue\n");
  for (const float v : {1.F, 2.F, 3.F}) {
    append(bytes, v);
  }
  bytes += std::string("\x0a\x14\x1e", 3);
  for (const float v : {4.F, 5.F, 6.F}) {
    append(bytes, v);
  }
  bytes += std::string("\x28\x32\x3c", 3);
  writeFile(dir / "bin.ply", bytes);
  const LoadedCloud loaded = readCloud(dir / "bin.ply");
  ASSERT_EQ(loaded.cloud.size(), 2U);
  EXPECT_EQ(loaded.cloud.points[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(loaded.cloud.colors[1], (core::Rgb8{40, 50, 60}));
}

TEST_F(PlyReader, BinaryBigEndianDoubles) {
  std::string bytes =
      plyHeader("binary_big_endian", "element vertex 2\nproperty double x\nproperty double y\nproperty double z\n");
  for (const double v : {1.5, 2.5, 3.5, -4.0, 5.0, 6.0}) {
    append(bytes, v, true);
  }
  writeFile(dir / "be.ply", bytes);
  const LoadedCloud loaded = readCloud(dir / "be.ply");
  ASSERT_EQ(loaded.cloud.size(), 2U);
  EXPECT_EQ(loaded.cloud.points[0], Eigen::Vector3f(1.5F, 2.5F, 3.5F));
  EXPECT_EQ(loaded.cloud.points[1], Eigen::Vector3f(-4.F, 5.F, 6.F));
}

TEST_F(PlyReader, TruncatedBinary) {
  std::string bytes =
      plyHeader("binary_little_endian", "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n");
  for (int i = 0; i < 10; ++i) {
    append(bytes, static_cast<float>(i));
  }
  writeFile(dir / "cut.ply", bytes);
  expectReadError(dir / "cut.ply", {"truncated", "48 bytes"});
}

TEST_F(PlyReader, TruncatedAscii) {
  writeFile(dir / "cut.ply",
            plyHeader("ascii", "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n") +
                "1.000 2.000 3.000\n4.000 5.000 6.000\n");
  expectReadError(dir / "cut.ply", {"truncated", "declares 3 points", "has 2"});
}

TEST_F(PlyReader, NonNumericValue) {
  writeFile(dir / "abc.ply",
            plyHeader("ascii", "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n") +
                "1 2 3\n4 5 abc\n");
  expectReadError(dir / "abc.ply", {"line 10", "'abc' is not a number"});
}

TEST_F(PlyReader, WrongNumberOfValues) {
  writeFile(dir / "cols.ply",
            plyHeader("ascii", "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n") +
                "1 2 3 4\n4 5 6\n");
  expectReadError(dir / "cols.ply", {"line 9", "has 4 values"});
}

TEST_F(PlyReader, ElementsBeforeTheVertices) {
  writeFile(dir / "camera.ply", plyHeader("ascii",
                                          "element camera 1\nproperty float view_px\nproperty float view_py\n"
                                          "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n") +
                                    "0.5 0.25\n1 2 3\n4 5 6\n");
  const LoadedCloud loaded = readCloud(dir / "camera.ply");
  ASSERT_EQ(loaded.cloud.size(), 2U);
  EXPECT_EQ(loaded.cloud.points[0], Eigen::Vector3f(1, 2, 3));
}

TEST_F(PlyReader, NotAPlyFile) {
  writeFile(dir / "text.ply", "hello\nworld\nend_header\n");
  expectReadError(dir / "text.ply", {"not a PLY file", "first line"});
}

TEST_F(PlyReader, NoEndHeader) {
  writeFile(dir / "open.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n");
  expectReadError(dir / "open.ply", {"no 'end_header'"});
}

TEST_F(PlyReader, BadFormatLine) {
  writeFile(dir / "fmt.ply", "ply\nformat utf8 1.0\nelement vertex 0\nend_header\n");
  expectReadError(dir / "fmt.ply", {"header line 2", "format must be"});
}

TEST_F(PlyReader, UnknownPropertyType) {
  writeFile(dir / "type.ply",
            plyHeader("ascii", "element vertex 1\nproperty float x\nproperty float y\nproperty half z\n") + "1 2 3\n");
  expectReadError(dir / "type.ply", {"unknown property type 'half'"});
}

// Found by cloud_file_fuzzer: PCL's reader packs uchar red, green, blue into one field and wrote past its buffer
// (Debian's build then aborts on an assertion) for 'blue' without 'red'; other layouts shift the fields silently.
TEST_F(PlyReader, ColourPropertiesPclCannotPackAreRefusedBeforePclReadsThem) {
  const std::string xyz = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  const auto colours = [&](const std::string& names) {
    std::string body = xyz;
    std::string values = "1 2 3";
    std::istringstream words(names);
    for (std::string name; words >> name;) {
      body += "property uchar " + name + "\n";
      values += " 7";
    }
    return plyHeader("ascii", body) + values + "\n";
  };
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"rel gredn blue", "(it has 'blue')"},  // the fuzzer's file
      {"green blue", "(it has 'green', 'blue')"},
      {"red green", "(it has 'red', 'green')"},
      {"blue green red", "side by side in that order"},
      {"red green intensity blue", "side by side"},
      {"red green blue red", "(it has 'red', 'green', 'blue', 'red')"},
      {"alpha", "'alpha' but no red, green, blue"},
      {"red alpha green blue", "side by side"},
      {"red green blue alpha alpha", "one 'alpha' after them"}};
  for (const auto& [names, expected] : refused) {
    writeFile(dir / "colours.ply", colours(names));
    SCOPED_TRACE(names);
    expectReadError(dir / "colours.ply", {"colour properties must be uchar red, green, blue", expected.c_str()});
  }
  for (const std::string names : {"red green blue", "diffuse_red diffuse_green diffuse_blue", "red green blue alpha",
                                  "red green blue intensity alpha"}) {
    writeFile(dir / "colours.ply", colours(names));
    SCOPED_TRACE(names);
    const LoadedCloud loaded = readCloud(dir / "colours.ply");
    ASSERT_EQ(loaded.cloud.size(), 1U);
    ASSERT_TRUE(loaded.cloud.hasColors());
    EXPECT_EQ(loaded.cloud.colors[0], (core::Rgb8{7, 7, 7}));
  }
  // A colour name of another type is an ordinary field.
  writeFile(dir / "float-red.ply", plyHeader("ascii", xyz + "property float red\n") + "1 2 3 0.5\n");
  const LoadedCloud floatRed = readCloud(dir / "float-red.ply");
  ASSERT_NE(floatRed.cloud.field("red"), nullptr);
  EXPECT_FLOAT_EQ(floatRed.cloud.field("red")->values[0], 0.5F);
}

TEST_F(PlyReader, NoVertexElement) {
  writeFile(dir / "faces.ply",
            plyHeader("ascii", "element face 1\nproperty list uchar int vertex_indices\n") + "3 0 1 2\n");
  expectReadError(dir / "faces.ply", {"no 'vertex' element"});
}

TEST_F(PlyReader, VertexWithoutZ) {
  writeFile(dir / "flat.ply", plyHeader("ascii", "element vertex 1\nproperty float x\nproperty float y\n") + "1 2\n");
  expectReadError(dir / "flat.ply", {"no 'z' property"});
}

TEST_F(PlyReader, ListPropertyOnVertices) {
  writeFile(dir / "list.ply", plyHeader("ascii",
                                        "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                                        "property list uchar float weights\n") +
                                  "1 2 3 2 0.5 0.5\n");
  expectReadError(dir / "list.ply", {"'weights' is a list"});
}

TEST_F(PlyReader, HugeVertexCount) {
  writeFile(dir / "huge.ply",
            plyHeader("binary_little_endian",
                      "element vertex 99999999999\nproperty float x\nproperty float y\nproperty float z\n") +
                "abc");
  expectReadError(dir / "huge.ply", {"limit"});
}

TEST_F(PlyReader, NoVertices) {
  writeFile(dir / "none.ply",
            plyHeader("ascii", "element vertex 0\nproperty float x\nproperty float y\nproperty float z\n"));
  expectReadError(dir / "none.ply", {"contains no points"});
}

TEST_F(PlyReader, NanCoordinatesAreCounted) {
  writeFile(dir / "nan.ply",
            plyHeader("ascii", "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n") +
                "1 2 3\nnan 1 1\n4 5 6\n");
  const LoadedCloud loaded = readCloud(dir / "nan.ply");
  EXPECT_EQ(loaded.cloud.size(), 2U);
  EXPECT_EQ(loaded.nonFinitePoints, 1U);
}

}  // namespace
}  // namespace pomeseg::io
