// Inconsistent sessions are rejected with a message naming the file.
#include "engine/core/error.h"
#include "engine/io/image_io.h"
#include "engine/session/session_reader.h"
#include "engine/session/session_writer.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

namespace pomeseg::session {
namespace {

/// A valid two-frame session at 64 x 48 to break in each test.
class BrokenSession : public testing::Test {
 protected:
  void SetUp() override {
    core::CameraIntrinsics k;
    k.width = 64;
    k.height = 48;
    k.fx = k.fy = 50;
    k.cx = 32;
    k.cy = 24;
    k.depthScale = 0.001;
    SessionWriter writer(dir.path(), k);
    for (int i = 0; i < 2; ++i) {
      Frame f;
      f.info.index = i;
      f.info.stamp = 1.0 + i;
      f.info.joints = std::array<double, 7>{0, -1, 0, 2, 0, 0.5, 3};
      f.color = core::ImageRgb8(64, 48, 3, 100);
      f.depth = core::ImageU16(64, 48, 1, 800);
      f.labels = core::ImageU16(64, 48, 1, 0);
      f.reportedPose = core::Pose::Identity();
      writer.add(f);
    }
    writer.finish();
    manifest = pomeseg::test::readFile(dir / "session.json");
  }

  void expectError(const std::string& file, const std::string& part, bool onRead = false) {
    try {
      const SessionReader reader(dir.path());
      if (onRead) {
        for (std::size_t i = 0; i < reader.size(); ++i) {
          (void)reader.readFrame(i);
        }
      }
      ADD_FAILURE() << "the broken session was accepted";
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file), std::string::npos) << "does not name " << file << ": " << what;
      EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
    }
  }
  void replaceInManifest(const std::string& from, const std::string& to) {
    const auto at = manifest.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    manifest.replace(at, from.size(), to);
    pomeseg::test::writeFile(dir / "session.json", manifest);
  }

  pomeseg::test::TempDir dir;
  std::string manifest;
};

TEST_F(BrokenSession, TheValidOneOpens) {
  const SessionReader reader(dir.path());
  EXPECT_EQ(reader.size(), 2U);
  EXPECT_EQ(reader.readFrame(1).depth.at(3, 3), 800);
  EXPECT_FALSE(reader.groundTruth().has_value());
}

TEST_F(BrokenSession, NoFolder) {
  try {
    const SessionReader reader(dir / "nope");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no such folder"), std::string::npos);
  }
}

TEST_F(BrokenSession, MissingManifest) {
  std::filesystem::remove(dir / "session.json");
  expectError("session.json", "no such file");
}

TEST_F(BrokenSession, MalformedJson) {
  pomeseg::test::writeFile(dir / "session.json", manifest.substr(0, manifest.size() / 2));
  expectError("session.json", "not valid JSON");
}

TEST_F(BrokenSession, NumberTooLargeForJson) {
  const auto at = manifest.find("\"stamp\": ");
  ASSERT_NE(at, std::string::npos) << manifest;
  pomeseg::test::writeFile(dir / "session.json", manifest.substr(0, at) + "\"stamp\": 1e999, " + manifest.substr(at));
  expectError("session.json", "not valid JSON");
}

TEST_F(BrokenSession, WrongFormatAndVersion) {
  replaceInManifest("\"pomeseg-session\"", "\"rosbag\"");
  expectError("session.json", "'format'");
  replaceInManifest("\"rosbag\"", "\"pomeseg-session\"");
  replaceInManifest("\"version\": 1", "\"version\": 2");
  expectError("session.json", "'version'");
  // 4294967297 is not version 1: get<int>() would have wrapped it to 1.
  replaceInManifest("\"version\": 2", "\"version\": 4294967297");
  expectError("session.json", "'version'");
}

TEST_F(BrokenSession, BadIntrinsics) {
  replaceInManifest("\"fx\": 50.0", "\"fx\": 0.0");
  expectError("session.json", "fx must be a positive number");
}

TEST_F(BrokenSession, MissingImageFile) {
  std::filesystem::remove(dir / "color" / "000001.png");
  expectError("color/000001.png", "missing");
}

TEST_F(BrokenSession, PathOutsideTheSession) {
  replaceInManifest("\"color/000001.png\"", "\"../../etc/passwd\"");
  expectError("session.json", "leaves the session folder");
}

TEST_F(BrokenSession, ALinkOutOfTheSession) {
  const pomeseg::test::TempDir elsewhere;
  std::filesystem::copy_file(dir / "color" / "000001.png", elsewhere / "secret.png");
  std::filesystem::remove(dir / "color" / "000001.png");
  std::filesystem::create_symlink(elsewhere / "secret.png", dir / "color" / "000001.png");
  expectError("color/000001.png", "leads out of the session folder");
  // A link that stays inside the session is fine.
  std::filesystem::remove(dir / "color" / "000001.png");
  std::filesystem::create_symlink("000000.png", dir / "color" / "000001.png");
  EXPECT_NO_THROW(SessionReader{dir.path()});
}

TEST_F(BrokenSession, WrongImageSize) {
  io::writeU16Png(dir / "depth" / "000001.png", core::ImageU16(32, 24, 1, 5));
  expectError("depth/000001.png", "32 x 24", true);
}

/// A real PNG's bytes with its IHDR's width and height replaced (the CRC left stale: the size is read first).
std::string withDeclaredSize(std::string png, std::uint32_t width, std::uint32_t height) {
  for (int k = 0; k < 4; ++k) {
    png[static_cast<std::size_t>(16 + k)] = static_cast<char>(width >> (24U - 8U * static_cast<unsigned>(k)));
    png[static_cast<std::size_t>(20 + k)] = static_cast<char>(height >> (24U - 8U * static_cast<unsigned>(k)));
  }
  return png;
}

TEST_F(BrokenSession, AHugeDeclaredImageSizeIsRefusedBeforeDecoding) {
  // 60000 x 60000 RGB would be 10 GiB decoded: named from the header alone, nothing allocated.
  const auto path = dir / "color" / "000001.png";
  pomeseg::test::writeFile(path, withDeclaredSize(pomeseg::test::readFile(path), 60000, 60000));
  const auto start = std::chrono::steady_clock::now();
  expectError("color/000001.png", "60000 x 60000 pixels, session.json's camera is 64 x 48", true);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

TEST(PngHeader, OutOfRangeSizesAreRefusedBeforeDecoding) {
  const pomeseg::test::TempDir dir;
  io::writeColorPng(dir / "ok.png", core::ImageRgb8(8, 6, 3, 7));
  const std::string png = pomeseg::test::readFile(dir / "ok.png");
  const auto header = io::readPngHeader(dir / "ok.png");
  ASSERT_TRUE(header.has_value());
  EXPECT_EQ(header->width, 8U);
  EXPECT_EQ(header->height, 6U);
  EXPECT_EQ(header->channels, 3);
  EXPECT_EQ(header->decodedBytes(), 8U * 6U * 3U);
  // Above the memory ceiling: refused by the reader itself, naming the size and the ceiling.
  pomeseg::test::writeFile(dir / "huge.png", withDeclaredSize(png, 2'000'000'000, 2'000'000'000));
  try {
    (void)io::readColorImage(dir / "huge.png");
    ADD_FAILURE() << "accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("declares 2000000000 x 2000000000 pixels"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("memory ceiling"), std::string::npos) << e.what();
  }
  // Sizes PNG cannot have.
  pomeseg::test::writeFile(dir / "zero.png", withDeclaredSize(png, 0, 6));
  EXPECT_THROW((void)io::readU16Image(dir / "zero.png"), core::InputError);
  pomeseg::test::writeFile(dir / "wide.png", withDeclaredSize(png, 0x80000000U, 1));
  EXPECT_THROW((void)io::readPngHeader(dir / "wide.png"), core::InputError);
  std::string badType = png;
  badType[25] = 5;
  pomeseg::test::writeFile(dir / "type.png", badType);
  EXPECT_THROW((void)io::readPngHeader(dir / "type.png"), core::InputError);
  // Not a PNG: no header, the decoder decides.
  pomeseg::test::writeFile(dir / "text.png", "hello");
  EXPECT_FALSE(io::readPngHeader(dir / "text.png").has_value());
}

TEST_F(BrokenSession, EightBitDepth) {
  io::writeColorPng(dir / "depth" / "000000.png", core::ImageRgb8(64, 48, 3, 1));
  expectError("depth/000000.png", "16-bit single-channel", true);
}

TEST_F(BrokenSession, TruncatedPng) {
  pomeseg::test::copyTruncated(dir / "color" / "000000.png", dir / "color" / "cut.png", 40);
  std::filesystem::rename(dir / "color" / "cut.png", dir / "color" / "000000.png");
  expectError("color/000000.png", "truncated PNG", true);
}

TEST_F(BrokenSession, DecreasingStamps) {
  replaceInManifest("\"stamp\": 2.0", "\"stamp\": 0.5");
  expectError("session.json", "must increase");
}

TEST_F(BrokenSession, JointsOfTheWrongLength) {
  replaceInManifest("[\n        0.0,", "[\n");
  expectError("session.json", "joints must be 7");
}

TEST_F(BrokenSession, NoFrames) {
  const auto begin = manifest.find("\"frames\": [");
  const auto end = manifest.find(']', manifest.rfind("\"stamp\""));
  manifest.replace(begin, end - begin + 1, "\"frames\": []");
  pomeseg::test::writeFile(dir / "session.json", manifest);
  expectError("session.json", "no frames");
}

TEST_F(BrokenSession, PosesWithTooFewNumbers) {
  pomeseg::test::writeFile(dir / "poses.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 1\n");
  expectError("poses.txt", "line 2: expected 8 numbers");
}

TEST_F(BrokenSession, PosesWithABadQuaternion) {
  pomeseg::test::writeFile(dir / "poses.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 2\n");
  expectError("poses.txt", "quaternion");
}

TEST_F(BrokenSession, PosesForTheWrongNumberOfFrames) {
  pomeseg::test::writeFile(dir / "poses.txt", "1.0 0 0 0 0 0 0 1\n");
  expectError("poses.txt", "1 poses for 2 frames");
}

TEST_F(BrokenSession, PoseStampsThatDoNotMatch) {
  pomeseg::test::writeFile(dir / "poses.txt", "1.0 0 0 0 0 0 0 1\n7.0 0 0 0 0 0 0 1\n");
  expectError("poses.txt", "does not match frame 1");
}

TEST_F(BrokenSession, NaNInPoses) {
  pomeseg::test::writeFile(dir / "poses.txt", "1.0 0 0 0 0 0 0 1\n2.0 nan 0 0 0 0 0 1\n");
  expectError("poses.txt", "line 2");
}

TEST_F(BrokenSession, BadGroundTruth) {
  pomeseg::test::writeFile(dir / "scene_gt.json", R"({"apples": [{"id": 1, "center": [0, 0], "radius": 0.04}]})");
  expectError("scene_gt.json", "apples[0]");
  pomeseg::test::writeFile(dir / "scene_gt.json", R"({"apples": [{"id": 1, "center": [0, 0, 1], "radius": -1}]})");
  expectError("scene_gt.json", "radius positive");
  // An instance id beyond an int is refused, not wrapped onto another instance's.
  pomeseg::test::writeFile(dir / "scene_gt.json",
                           R"({"apples": [], "instances": [{"id": 4294967297, "class": "apple"}]})");
  expectError("scene_gt.json", "instances id");
}

TEST(SessionWriterErrors, ImageSizesMustMatchTheCamera) {
  pomeseg::test::TempDir dir;
  SessionWriter writer(dir.path(), core::sr300Intrinsics());
  Frame f;
  f.color = core::ImageRgb8(320, 240, 3);
  f.depth = core::ImageU16(640, 480, 1);
  try {
    writer.add(f);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("colour is 320 x 240"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pomeseg::session
