#include "tests/app/cli/cli_test_helpers.h"
#include "tests/support/sparse_cloud.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pomeseg::test {
namespace {

TEST(CliInfo, DescribesARealCloud) {
  const auto file = testData("pcl-data/mOSD/test55.pcd").string();
  const ProcessResult r = runCli({"info", file});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("points:    307200 (organised 640 x 480)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("label:U4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bounds:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("NaN or infinite"), std::string::npos) << r.out;
  EXPECT_TRUE(r.errLines().empty()) << r.err;  // info keeps NaN points: nothing dropped, nothing to warn about
}

TEST(CliInfo, JsonIsOneObjectWithTheContractFields) {
  const auto file = testData("uw-apple/apple.pcd").string();
  const ProcessResult r = runCli({"info", "--json", file});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  ASSERT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"], 3161);
  EXPECT_EQ(j["finite_points"], 3161);
  EXPECT_EQ(j["format"], "pcd");
  EXPECT_EQ(j["encoding"], "ascii");
  EXPECT_EQ(j["has_color"], true);
  ASSERT_EQ(j["fields"].size(), 6U);
  EXPECT_EQ(j["fields"][3]["name"], "rgb");
  const auto& lo = j["bounds"]["min"];
  const auto& hi = j["bounds"]["max"];
  for (int a = 0; a < 3; ++a) {
    const double extent = hi[a].get<double>() - lo[a].get<double>();
    EXPECT_GT(extent, 0.06);
    EXPECT_LT(extent, 0.10);
  }
}

TEST(CliInfo, PlyFile) {
  TempDir dir;
  writeFile(
      dir / "p.ply",
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
      "0 0 0\n1 2 3\n");
  const ProcessResult r = runCli({"info", "--json", (dir / "p.ply").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "ply");
  EXPECT_EQ(j["points"], 2);
  EXPECT_EQ(j["bounds"]["max"][2], 3.0);
}

TEST(CliInfoErrors, MissingFile) {
  expectCliError({"info", "/nonexistent/cloud.pcd"}, {"/nonexistent/cloud.pcd", "no such file"});
}

TEST(CliInfoErrors, TruncatedFile) {
  TempDir dir;
  copyTruncated(testData("pcl-data/tutorials/pairwise/capture0002.pcd"), dir / "cut.pcd", 5000);
  expectCliError({"info", (dir / "cut.pcd").string()}, {"cut.pcd", "truncated"});
}

TEST(CliInfoErrors, ACloudAboveTheMemoryCeilingIsRefusedInOneLine) {
  // 20 M points declared, the body a hole: the refusal comes from the header, before any point is read.
  TempDir dir;
  writeSparsePcd(dir / "huge.pcd", 20'000'000);
  const std::string file = (dir / "huge.pcd").string();
  expectCliError({"--memory-limit", "256M", "info", file}, {"huge.pcd", "20000000 points", "needs about 591 MiB",
                                                            "memory ceiling of 256 MiB (--memory-limit 256M)"});
  const ProcessResult fromEnvironment =
      runProcess(program("pomeseg-cli"), {"info", file}, std::chrono::seconds(60), {{"POMESEG_MEMORY_LIMIT", "300M"}});
  EXPECT_EQ(fromEnvironment.exitCode, 1);
  EXPECT_NE(fromEnvironment.err.find("memory ceiling of 300 MiB (POMESEG_MEMORY_LIMIT=300M)"), std::string::npos)
      << fromEnvironment.err;
  const ProcessResult badSize = runCli({"--memory-limit", "lots", "info", file});
  EXPECT_EQ(badSize.exitCode, 2);
  EXPECT_NE(badSize.err.find("'lots' is not a size such as 512M or 8G"), std::string::npos) << badSize.err;
}

TEST(CliInfoErrors, MalformedHeader) {
  TempDir dir;
  writeFile(dir / "bad.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expectCliError({"info", (dir / "bad.pcd").string()}, {"bad.pcd", "SIZE"});
}

TEST(CliInfo, HugeBoundsArePrintedWhole) {
  // The largest float has 39 digits before the point: six of them once overflowed a fixed-size line.
  TempDir dir;
  writeFile(dir / "huge.ply",
            "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
            "end_header\n-3.4e38 -3.4e38 -3.4e38\n3.4e38 3.4e38 3.4e38\n");
  const ProcessResult r = runCli({"info", (dir / "huge.ply").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto bounds = r.out.find("bounds:");
  ASSERT_NE(bounds, std::string::npos) << r.out;
  const std::string line = r.out.substr(bounds, r.out.find('\n', bounds) - bounds);
  EXPECT_EQ(line.substr(line.size() - 2), " m") << line;
  EXPECT_NE(
      line.find("z [-339999995214436424907732413799364296704.0000, 339999995214436424907732413799364296704.0000]"),
      std::string::npos)
      << line;
  EXPECT_NE(r.out.find("extent:"), std::string::npos);
}

TEST(CliInfoErrors, EmptyCloud) {
  TempDir dir;
  writeFile(dir / "empty.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n");
  expectCliError({"info", (dir / "empty.pcd").string()}, {"empty.pcd", "contains no points"});
}

TEST(CliInfoErrors, AllNaN) {
  TempDir dir;
  writeFile(dir / "nan.pcd",
            "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\nnan nan nan\ninf 0 0\n");
  expectCliError({"info", (dir / "nan.pcd").string()}, {"nan.pcd", "no point with finite coordinates"});
}

TEST(CliInfoErrors, UnknownFieldType) {
  TempDir dir;
  writeFile(dir / "field.pcd",
            "FIELDS x y z w\nSIZE 4 4 4 4\nTYPE F F F X\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 4\n");
  expectCliError({"info", (dir / "field.pcd").string()}, {"field 'w'", "TYPE 'X'"});
}

TEST(CliInfoErrors, HugeDeclaredCount) {
  TempDir dir;
  writeFile(dir / "huge.ply",
            "ply\nformat binary_little_endian 1.0\nelement vertex 9000000000\nproperty float x\n"
            "property float y\nproperty float z\nend_header\n");
  expectCliError({"info", (dir / "huge.ply").string()}, {"huge.ply", "limit"});
}

TEST(CliInfoErrors, MaxPointsOption) {
  expectCliError({"info", "--max-points", "10", testData("uw-apple/apple.pcd").string()}, {"apple.pcd", "limit of 10"});
}

}  // namespace
}  // namespace pomeseg::test
