#include "engine/io/cloud_writer.h"

#include "engine/io/atomic_file.h"
#include "engine/io/cloud_reader.h"
#include "tests/engine/io/io_test_helpers.h"
#include "tests/support/eigen_matchers.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace pomeseg::io {
namespace {

using pomeseg::test::readFile;
using pomeseg::test::TempDir;
using pomeseg::test::testData;
using pomeseg::test::writeFile;

core::PointCloud sampleCloud() {
  core::PointCloud cloud;
  for (int i = 0; i < 100; ++i) {
    cloud.points.emplace_back(0.01F * i, -0.5F + 0.003F * i, 1.0F + 0.0001F * i * i);
    cloud.colors.push_back(
        {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(255 - i), static_cast<std::uint8_t>(2 * i)});
  }
  cloud.fields.push_back({"label", {}});
  for (int i = 0; i < 100; ++i) {
    cloud.fields[0].values.push_back(static_cast<float>(i % 7));
  }
  cloud.width = 100;
  return cloud;
}

void expectSameCloud(const core::PointCloud& a, const core::PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_APPROX_WITHIN(a.points[i], b.points[i], 1e-6F) << "point " << i;
  }
  EXPECT_EQ(a.colors, b.colors);
  ASSERT_EQ(a.fields.size(), b.fields.size());
  for (std::size_t f = 0; f < a.fields.size(); ++f) {
    EXPECT_EQ(a.fields[f].name, b.fields[f].name);
    EXPECT_EQ(a.fields[f].values, b.fields[f].values);
  }
}

struct Case {
  const char* name;
  CloudEncoding encoding;
};

class CloudRoundTrip : public testing::TestWithParam<Case> {};

TEST_P(CloudRoundTrip, WritesAndReadsBackLosslessly) {
  TempDir dir;
  const core::PointCloud cloud = sampleCloud();
  const auto path = dir / GetParam().name;
  writeCloud(path, cloud, GetParam().encoding);
  const LoadedCloud loaded = readCloud(path);
  expectSameCloud(cloud, loaded.cloud);
  EXPECT_TRUE(loaded.warnings.empty());
}

INSTANTIATE_TEST_SUITE_P(Formats, CloudRoundTrip,
                         testing::Values(Case{"c.pcd", CloudEncoding::BinaryCompressed},
                                         Case{"b.pcd", CloudEncoding::Binary}, Case{"a.pcd", CloudEncoding::Ascii},
                                         Case{"b.ply", CloudEncoding::Binary}, Case{"a.ply", CloudEncoding::Ascii}),
                         [](const testing::TestParamInfo<Case>& param) {
                           std::string name = param.param.name;
                           name[1] = '_';
                           return name;
                         });

TEST(CloudWriter, RoundTripsARealSensorCloud) {
  TempDir dir;
  const LoadedCloud original = readCloud(testData("pcl-data/mOSD/test55.pcd"));
  writeCloud(dir / "copy.pcd", original.cloud);
  const LoadedCloud copy = readCloud(dir / "copy.pcd");
  expectSameCloud(original.cloud, copy.cloud);
}

TEST(CloudWriter, KeepsOrganisation) {
  TempDir dir;
  CloudReadOptions keep;
  keep.keepNonFinite = true;
  const LoadedCloud original = readCloud(testData("pcl-test/grabber_sequences/frame_20121214T142255.814212.pcd"), keep);
  writeCloud(dir / "organised.pcd", original.cloud);
  const LoadedCloud copy = readCloud(dir / "organised.pcd", keep);
  EXPECT_EQ(copy.cloud.width, 640U);
  EXPECT_EQ(copy.cloud.height, 480U);
  EXPECT_EQ(copy.nonFinitePoints, original.nonFinitePoints);
}

TEST(CloudWriter, MissingFolderIsAClearErrorAndCreatesNothing) {
  TempDir dir;
  try {
    writeCloud(dir / "no" / "such" / "out.pcd", sampleCloud());
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "no"));
}

TEST(CloudWriter, RefusesInconsistentClouds) {
  TempDir dir;
  core::PointCloud cloud = sampleCloud();
  cloud.colors.pop_back();
  EXPECT_THROW(writeCloud(dir / "bad.pcd", cloud), core::InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.pcd"));
}

TEST(CloudWriter, UnknownExtensionIsRejected) {
  TempDir dir;
  EXPECT_THROW(writeCloud(dir / "cloud.txt", sampleCloud()), core::InputError);
}

TEST(AtomicFile, AFailedWriteKeepsThePreviousFileAndLeavesNoTemporary) {
  TempDir dir;
  writeFile(dir / "map.pcd", "previous content");
  EXPECT_THROW(replaceFileAtomically(dir / "map.pcd",
                                     [](const std::filesystem::path& tmp) {
                                       writeFile(tmp, "half");
                                       throw std::runtime_error("disk full");
                                     }),
               std::runtime_error);
  EXPECT_EQ(readFile(dir / "map.pcd"), "previous content");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator{}), 1);
}

TEST(AtomicFile, ASuccessfulWriteReplacesTheFile) {
  TempDir dir;
  writeFile(dir / "map.pcd", "previous content");
  replaceFileAtomically(dir / "map.pcd", [](const std::filesystem::path& tmp) { writeFile(tmp, "new content"); });
  EXPECT_EQ(readFile(dir / "map.pcd"), "new content");
}

TEST(AtomicFile, TheFirstSaveIntoAFolderRemovesTheTemporariesOfDeadWritersOfThisHostOnly) {
  TempDir dir;
  const pid_t dead = ::fork();
  ASSERT_GE(dead, 0);
  if (dead == 0) {
    ::_exit(0);
  }
  ASSERT_EQ(::waitpid(dead, nullptr, 0), dead);  // a process id that no longer runs
  char host[256] = {};
  ASSERT_EQ(::gethostname(host, sizeof host - 1), 0);
  const std::string here = host;
  const std::string deadTemporary = ".map.pcd.tmp-" + here + "-" + std::to_string(dead) + "-3";
  const std::vector<std::string> kept = {
      ".map.pcd.tmp-" + here + "-" + std::to_string(::getppid()) + "-0",  // a live process is still writing it
      ".map.pcd.tmp-another-host-" + std::to_string(dead) + "-0",         // another host sharing the folder
      ".map.pcd.tmp-" + std::to_string(dead) + "-0",                      // the old name, without the host
      "map.pcd.tmp-" + here + "-" + std::to_string(dead) + "-0"};         // not hidden: not one of ours
  writeFile(dir / deadTemporary, "half a save");
  for (const std::string& name : kept) {
    writeFile(dir / name, "x");
  }
  replaceFileAtomically(dir / "map.pcd", [](const std::filesystem::path& tmp) { writeFile(tmp, "new content"); });
  EXPECT_EQ(readFile(dir / "map.pcd"), "new content");
  EXPECT_FALSE(std::filesystem::exists(dir / deadTemporary));
  for (const std::string& name : kept) {
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  }
}

}  // namespace
}  // namespace pomeseg::io
