// RealSense .bag recordings as sessions: a bag written by the official rosbag library (Python)
// in RealSense Viewer's layout, from simulated SR300 frames, replays as a session with the same
// images and the arm's poses; `scan --session X.bag` runs on it; bad bags fail with one clear line.
#include "engine/rosbridge/realsense_bag.h"

#include "engine/core/error.h"
#include "engine/robot/kinematics.h"
#include "engine/rosbridge/image_messages.h"
#include "engine/session/session_reader.h"
#include "engine/sim/scene_spec.h"
#include "engine/sim/session_simulation.h"
#include "engine/simrig/first_snapshot.h"
#include "tests/support/eigen_matchers.h"
#include "tests/support/run_process.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <numbers>

namespace pomeseg::test {
namespace {

/// Three simulated views as raw files and a manifest for write_realsense_bag.py.
class BagTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    const sim::SceneSpec spec = sim::loadPreset("trellis-demo", datasets());
    sim::SimulationOptions options;
    options.views = 3;
    options.seed = 4;
    options.fkError = {};
    options.calibration = sim::Miscalibration::none();
    session_ = std::make_unique<sim::SimulatedSession>(simrig::simulateAimedSession(spec, options));
  }
  static void TearDownTestSuite() { session_.reset(); }

  void SetUp() override {
    const auto& k = session_->options.intrinsics;
    nlohmann::json frames = nlohmann::json::array();
    for (const auto& v : session_->views) {
      const std::string n = std::to_string(v.index);
      std::ofstream(dir / ("depth" + n + ".raw"), std::ios::binary)
          .write(reinterpret_cast<const char*>(v.frame.depth.data.data()),
                 static_cast<std::streamsize>(v.frame.depth.data.size() * 2));
      std::ofstream(dir / ("color" + n + ".raw"), std::ios::binary)
          .write(reinterpret_cast<const char*>(v.frame.color.data.data()),
                 static_cast<std::streamsize>(v.frame.color.data.size()));
      frames.push_back({{"stamp", 1000.0 + v.stamp},
                        {"depth", "depth" + n + ".raw"},
                        {"color", "color" + n + ".raw"},
                        {"joints", std::vector<double>(v.joints.data(), v.joints.data() + 7)}});
    }
    std::ofstream(dir / "manifest.json") << nlohmann::json{
        {"camera", {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}}},
        {"depth_units", k.depthScale},
        {"frames", frames}}.dump();
  }
  /// Writes dir/NAME with the script's extra options; fails the test when the script does.
  std::filesystem::path writeBag(const std::string& name, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{(testsSource() / "rosbridge" / "write_realsense_bag.py").string(),
                                  (dir / "manifest.json").string(), (dir / name).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const ProcessResult r = runProcess("/usr/bin/python3", args, std::chrono::seconds(120));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return dir / name;
  }
  std::string importError(const std::filesystem::path& bag, const rosbridge::BagImportOptions& options = {}) {
    try {
      (void)rosbridge::importRealSenseBag(bag, dir / ("session-" + bag.filename().string()), options);
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "no error";
  }
  static std::unique_ptr<sim::SimulatedSession> session_;
  TempDir dir;
};

std::unique_ptr<sim::SimulatedSession> BagTest::session_;

TEST_F(BagTest, ARealSenseRecordingReplaysAsASessionWithItsImagesAndPoses) {
  const auto bag = writeBag("scan.bag");
  const rosbridge::BagImportSummary s = rosbridge::importRealSenseBag(bag, dir / "session");
  EXPECT_EQ(s.frames, 3U);
  EXPECT_EQ(s.withPose, 3U);
  EXPECT_EQ(s.unmatched, 0U);
  EXPECT_TRUE(s.aligned);
  EXPECT_EQ(s.depthTopic, "/device_0/sensor_0/Depth_0");
  EXPECT_EQ(s.colorTopic, "/device_0/sensor_1/Color_0");
  EXPECT_NEAR(s.depthUnits, 0.000124986647, 1e-12);
  const session::SessionReader reader(dir / "session");
  ASSERT_EQ(reader.size(), 3U);
  EXPECT_NEAR(reader.camera().fx, session_->options.intrinsics.fx, 1e-9);
  for (std::size_t i = 0; i < 3; ++i) {
    const session::Frame f = reader.readFrame(i);
    const auto& v = session_->views[i];
    EXPECT_EQ(f.color, v.frame.color) << i;
    EXPECT_EQ(f.depth, v.frame.depth) << i << ": raw depth survives (same units)";
    ASSERT_TRUE(f.reportedPose.has_value());
    EXPECT_APPROX_WITHIN(*f.reportedPose, robot::cameraPose(robot::SawyerModel{}, v.joints, robot::CameraMount{}),
                         1e-6);
    EXPECT_APPROX_WITHIN(*f.reportedPose, v.truePose, 1e-6) << "no FK error in this simulation";
    EXPECT_NEAR(f.info.stamp, v.stamp - session_->views[0].stamp, 1e-6);
  }
  // bgr8 colour, BZ2 chunks: the same images.
  const auto bgr = writeBag("bgr.bag", {"--color-encoding", "bgr8", "--compression", "bz2"});
  (void)rosbridge::importRealSenseBag(bgr, dir / "session-bgr");
  EXPECT_EQ(session::SessionReader(dir / "session-bgr").readFrame(1).color, session_->views[1].frame.color);
  // Without joint states: a single-view sequence (no poses), still every frame.
  const auto still = writeBag("still.bag", {"--no-joints"});
  const auto noPoses = rosbridge::importRealSenseBag(still, dir / "session-still");
  EXPECT_EQ(noPoses.frames, 3U);
  EXPECT_EQ(noPoses.withPose, 0U);
}

class UnalignedBagTest : public BagTest {
 protected:
  void checkWallStripe(const std::vector<std::string>& layout, const std::string& extrinsicsFrom);
};

TEST_F(UnalignedBagTest, UnalignedDepthIsReprojectedIntoTheColourCamera) {
  checkWallStripe({}, "stream extrinsics");
}

// A realsense2_camera record: no per-stream extrinsics, the optical frames linked by /tf_static (tf2_msgs/TFMessage).
TEST_F(UnalignedBagTest, ARealsense2CameraRecordIsReprojectedWithItsTfStatic) {
  checkWallStripe({"--layout", "ros"}, "tf: camera_depth_optical_frame");
}

TEST_F(UnalignedBagTest, ATfTreeThatDoesNotLinkTheOpticalFramesIsWarnedAbout) {
  writeFile(dir / "wall_depth.raw", std::string(static_cast<std::size_t>(640 * 480 * 2), '\x10'));
  writeFile(dir / "wall_color.raw", std::string(static_cast<std::size_t>(640 * 480 * 3), '\x80'));
  std::ofstream(dir / "wall.json") << nlohmann::json{
      {"camera", {{"width", 640}, {"height", 480}, {"fx", 617.65}, {"fy", 617.65}, {"cx", 312.0}, {"cy", 242.0}}},
      {"depth_units", 0.001},
      {"frames",
       {{{"stamp", 5.0},
         {"depth", "wall_depth.raw"},
         {"color", "wall_color.raw"}}}}}.dump();
  const ProcessResult r = runProcess("/usr/bin/python3",
                                     {(testsSource() / "rosbridge" / "write_realsense_bag.py").string(),
                                      (dir / "wall.json").string(), (dir / "broken.bag").string(), "--no-joints",
                                      "--depth-intrinsics", "475,475,310,245", "--layout", "ros", "--tf-unlinked"},
                                     std::chrono::seconds(60));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto s = rosbridge::importRealSenseBag(dir / "broken.bag", dir / "session-broken");
  EXPECT_TRUE(s.extrinsicsFrom.empty());
  ASSERT_EQ(s.warnings.size(), 1U);
  EXPECT_NE(s.warnings[0].find("does not link camera_depth_optical_frame to camera_color_optical_frame"),
            std::string::npos)
      << s.warnings[0];
}

void UnalignedBagTest::checkWallStripe(const std::vector<std::string>& layout, const std::string& extrinsicsFrom) {
  // A wall 1 m away with a vertical stripe 0.9 m away at the depth camera's centre column, seen by
  // the SR300's wide depth camera (fx 475) while the colour camera (fx 617.65, narrower) sits
  // 25.7 mm to its right: after alignment the colour image is covered without holes, depths are
  // kept, and the stripe appears where the extrinsic puts it.
  const auto& k = session_->options.intrinsics;
  const double unit = k.depthScale;
  const auto wallRaw = static_cast<std::uint16_t>(std::lround(1.0 / unit));
  const auto stripeRaw = static_cast<std::uint16_t>(std::lround(0.9 / unit));
  std::vector<std::uint16_t> depth(static_cast<std::size_t>(k.width) * k.height, wallRaw);
  for (int v = 0; v < k.height; ++v) {
    depth[static_cast<std::size_t>(v) * k.width + 310] = stripeRaw;
  }
  std::vector<std::uint8_t> color(static_cast<std::size_t>(k.width) * k.height * 3, 128);
  std::ofstream(dir / "wall_depth.raw", std::ios::binary)
      .write(reinterpret_cast<const char*>(depth.data()), static_cast<std::streamsize>(depth.size() * 2));
  std::ofstream(dir / "wall_color.raw", std::ios::binary)
      .write(reinterpret_cast<const char*>(color.data()), static_cast<std::streamsize>(color.size()));
  const double fxc = 617.65;
  const double cxc = 312.0;
  std::ofstream(dir / "wall.json") << nlohmann::json{
      {"camera", {{"width", k.width}, {"height", k.height}, {"fx", fxc}, {"fy", fxc}, {"cx", cxc}, {"cy", 242.0}}},
      {"depth_units", unit},
      {"frames",
       {{{"stamp", 5.0},
         {"depth", "wall_depth.raw"},
         {"color", "wall_color.raw"}}}}}.dump();
  // The colour stream's extrinsics in librealsense's convention (from the depth stream into the colour stream's
  // coordinates: p_c = R p_d + t): the colour camera 25.7 mm to the right (t = -25.7 mm along x) and turned 1 degree
  // about its optical axis — a rotation, so that its direction is tested too (the stripe leans one way).
  const double tx = -0.0257;
  const double theta = 1.0 * std::numbers::pi / 180.0;
  const std::string rotation = "0,0," + std::to_string(std::sin(theta / 2)) + "," + std::to_string(std::cos(theta / 2));
  std::vector<std::string> args = {(testsSource() / "rosbridge" / "write_realsense_bag.py").string(),
                                   (dir / "wall.json").string(),
                                   (dir / "wall.bag").string(),
                                   "--no-joints",
                                   "--depth-intrinsics",
                                   "475,475,310,245",
                                   "--color-translation=" + std::to_string(tx) + ",0,0",
                                   "--color-rotation",
                                   rotation};
  args.insert(args.end(), layout.begin(), layout.end());
  const ProcessResult r = runProcess("/usr/bin/python3", args, std::chrono::seconds(60));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto s = rosbridge::importRealSenseBag(dir / "wall.bag", dir / "session-wall");
  EXPECT_FALSE(s.aligned);
  EXPECT_EQ(s.extrinsicsFrom.rfind(extrinsicsFrom, 0), 0U) << s.extrinsicsFrom;
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  const session::Frame f = session::SessionReader(dir / "session-wall").readFrame(0);
  // The stripe (x = 0 in the depth frame at 0.9 m) is at p_c = R_z (0, y, 0.9) + t = (-y sin + tx, y cos, 0.9): in
  // colour row v, y_c = (v - c_y) 0.9 / fx_c, so u = fx_c (-y_c tan + tx) / 0.9 + c_x.
  const auto stripeAt = [&](int v) {
    const double yc = (v - 242.0) * 0.9 / fxc;
    return fxc * (-yc * std::tan(theta) + tx) / 0.9 + cxc;
  };
  std::size_t wrong = 0;
  std::size_t holesAwayFromTheStripe = 0;
  std::size_t shadow = 0;
  for (int v = 0; v < f.depth.height; ++v) {
    for (int u = 0; u < f.depth.width; ++u) {
      const std::uint16_t d = f.depth.at(u, v);
      if (d == 0) {
        // The wall behind the stripe that only the colour camera sees (parallax: fx·b·(1/0.9 − 1/1) ≈ 1.8 px).
        (std::abs(u - stripeAt(v)) <= 4.0 ? shadow : holesAwayFromTheStripe) += 1;
      } else if (std::abs(static_cast<int>(d) - wallRaw) > 1 && std::abs(static_cast<int>(d) - stripeRaw) > 1) {
        ++wrong;
      }
    }
  }
  EXPECT_EQ(holesAwayFromTheStripe, 0U) << "the wider depth camera covers the colour image without holes";
  EXPECT_LE(shadow, static_cast<std::size_t>(2 * f.depth.height)) << "at most the stripe's parallax shadow";
  EXPECT_EQ(wrong, 0U);
  for (const int row : {40, 242, 440}) {
    double sum = 0.0;
    int n = 0;
    for (int u = 0; u < f.depth.width; ++u) {
      if (std::abs(static_cast<int>(f.depth.at(u, row)) - stripeRaw) <= 1) {
        sum += u;
        ++n;
      }
    }
    ASSERT_GT(n, 0) << row;
    EXPECT_LE(n, 3) << "one depth column covers 1.3 colour columns";
    EXPECT_NEAR(sum / n, stripeAt(row), 1.0)
        << "row " << row
        << " (the inverse convention: " << fxc * ((row - 242.0) * 0.9 / fxc * std::tan(theta) - tx) / 0.9 + cxc << ")";
  }
}

TEST_F(BagTest, ScanRunsOnABagLikeOnASession) {
  const auto bag = writeBag("scan.bag");
  const ProcessResult r = runProcess(
      program("pomeseg-cli"),
      {"scan", "--session", bag.string(), "--out", (dir / "run").string(), "--sweeps", "30", "--quiet", "--json"},
      std::chrono::seconds(240));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "session" / "session.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "apples.json"));
  const nlohmann::json report = nlohmann::json::parse(readFile(dir / "run" / "report.json"));
  EXPECT_EQ(report["input"]["bag"]["frames"], 3);
  const ProcessResult imported = runProcess(program("pomeseg-cli"), {"import-bag", "--bag", bag.string(), "--out",
                                                                     (dir / "s2").string(), "--every", "2", "--json"});
  ASSERT_EQ(imported.exitCode, 0) << imported.err;
  EXPECT_EQ(nlohmann::json::parse(imported.out)["frames"], 2);
}

TEST_F(BagTest, BadRecordingsFailWithOneClearLine) {
  const auto good = writeBag("good.bag");
  // Truncated (a recording cut off mid-write).
  const std::string bytes = readFile(good);
  writeFile(dir / "cut.bag", bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(importError(dir / "cut.bag").find("truncated"), std::string::npos) << importError(dir / "cut.bag");
  // Not a bag, missing, empty.
  writeFile(dir / "text.bag", "hello");
  EXPECT_NE(importError(dir / "text.bag").find("not a ROS 1 bag"), std::string::npos);
  EXPECT_NE(importError(dir / "missing.bag").find("no such file"), std::string::npos);
  writeFile(dir / "empty.bag", "");
  EXPECT_NE(importError(dir / "empty.bag").find("not a ROS 1 bag"), std::string::npos);
  // A colour encoding pomeseg does not read, no CameraInfo for depth, colour 0.5 s off.
  EXPECT_NE(importError(writeBag("bgr16.bag", {"--color-encoding", "bgr16"})).find("colour encoding 'bgr16'"),
            std::string::npos);
  EXPECT_NE(importError(writeBag("noinfo.bag", {"--no-depth-info"})).find("no CameraInfo"), std::string::npos);
  rosbridge::BagImportOptions strict;  // --sync-ms 20 (the automatic default would pair some of these frames)
  strict.syncTolerance = 0.02;
  const std::string skew = importError(writeBag("skew.bag", {"--color-skew", "0.5"}), strict);
  EXPECT_NE(skew.find("out of sync"), std::string::npos) << skew;
  EXPECT_NE(skew.find("500"), std::string::npos) << skew;
  EXPECT_NE(skew.find("--sync-ms 501"), std::string::npos) << "the error says how to pair them: " << skew;
  // Every error names the file.
  EXPECT_NE(importError(dir / "cut.bag").find("cut.bag"), std::string::npos);
  // A depth image whose row step says more bytes than it holds (uncompressed chunks, so the
  // message itself is damaged): found, not read out of bounds.
  std::string corrupt = readFile(writeBag("plain.bag", {"--compression", "none"}));
  const auto at = corrupt.find("16UC1");
  ASSERT_NE(at, std::string::npos);
  corrupt[at + 5 + 1 + 3] = '\x7f';  // the high byte of `step`, after the encoding and is_bigendian
  writeFile(dir / "corrupt.bag", corrupt);
  const std::string e = importError(dir / "corrupt.bag");
  EXPECT_NE(e.find("too few"), std::string::npos) << e;
  EXPECT_NE(e.find("corrupt.bag"), std::string::npos) << e;
  std::cout << "[ corrupt bag ] " << e << "\n";
  // Array lengths of gigabytes in a few bytes (roscpp resizes before it checks): refused before allocating them.
  // The image's data (4 GB of bytes) and the joint names (4 G strings: 128 GB).
  std::string hugeImage = readFile(dir / "plain.bag");
  hugeImage.replace(at + 5 + 1 + 4, 4, "\xf0\xff\xff\xff");  // data's length, after encoding, is_bigendian, step
  writeFile(dir / "huge-image.bag", hugeImage);
  std::string hugeNames = readFile(dir / "plain.bag");
  const auto name = hugeNames.find("head_pan");
  ASSERT_NE(name, std::string::npos);
  hugeNames.replace(name - 8, 4, "\xf0\xff\xff\xff");  // the name array's length, before the first name's
  writeFile(dir / "huge-names.bag", hugeNames);
  // An LZ4 chunk claiming 1 GiB for its few kilobytes: refused before the buffer is allocated.
  std::string hugeChunk = readFile(good);
  const auto size = hugeChunk.find("size=", hugeChunk.find("compression=lz4"));
  ASSERT_NE(size, std::string::npos);
  hugeChunk.replace(size + 5, 4, "\xff\xff\xff\x3f");
  writeFile(dir / "huge-chunk.bag", hugeChunk);
  const std::string chunk = importError(dir / "huge-chunk.bag");
  EXPECT_NE(chunk.find("more than LZ4 can expand to"), std::string::npos) << chunk;
  for (const char* file : {"huge-image.bag", "huge-names.bag"}) {
    const std::string huge = importError(dir / file);
    EXPECT_NE(huge.find("more than the message holds"), std::string::npos) << huge;
    EXPECT_NE(huge.find(file), std::string::npos) << huge;
  }
}

}  // namespace
}  // namespace pomeseg::test

namespace pomeseg::test {
namespace {

/// The median distance (px) from depth edges (a jump of more than 3 cm to a 4-neighbour, both with depth) to the
/// nearest colour edge (Canny on the blurred grey image): how well depth lands on the colour it belongs to.
double depthToColourEdgeDistance(const session::Frame& f, double depthScale) {
  cv::Mat rgb(f.color.height, f.color.width, CV_8UC3, const_cast<std::uint8_t*>(f.color.data.data()));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  cv::GaussianBlur(grey, grey, cv::Size(5, 5), 1.2);
  cv::Mat edges;
  cv::Canny(grey, edges, 40, 120);
  cv::Mat notEdge = edges == 0;
  cv::Mat distance;
  cv::distanceTransform(notEdge, distance, cv::DIST_L2, 3);
  std::vector<float> at;
  for (int v = 1; v + 1 < f.depth.height; ++v) {
    for (int u = 1; u + 1 < f.depth.width; ++u) {
      const double z = f.depth.at(u, v) * depthScale;
      if (z <= 0.0) {
        continue;
      }
      bool edge = false;
      for (const auto& [du, dv] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
        const double n = f.depth.at(u + du, v + dv) * depthScale;
        edge = edge || (n > 0.0 && n - z > 0.03);  // the nearer side of a jump: the object's outline
      }
      if (edge) {
        at.push_back(distance.at<float>(v, u));
      }
    }
  }
  if (at.empty()) {
    return std::numeric_limits<double>::infinity();
  }
  std::nth_element(at.begin(), at.begin() + static_cast<std::ptrdiff_t>(at.size() / 2), at.end());
  return at[at.size() / 2];
}

TEST(DepthImages, RawDepth65535IsNoDataAndZeroIsNoData) {
  rosbridge::RosImage image;
  image.topic = "/depth";
  image.width = 3;
  image.height = 1;
  image.encoding = "16UC1";
  image.step = 6;
  image.data = {0xFF, 0xFF, 0xE8, 0x03, 0x00, 0x00};  // 65535, 1000, 0 (little-endian)
  const std::vector<double> metres = rosbridge::depthMetres(image, 0.001, "test");
  ASSERT_EQ(metres.size(), 3U);
  EXPECT_TRUE(std::isnan(metres[0])) << "some firmware writes 65535 for no data: not a surface 65.5 m away";
  EXPECT_DOUBLE_EQ(metres[1], 1.0);
  EXPECT_TRUE(std::isnan(metres[2]));
}

TEST(ColourImages, AWidthWhoseRowBytesPassAnIntIsRefusedNotOverflowed) {
  // Found by bag_fuzzer: 989 855 748 pixels x 3 bytes overflowed an int, and a small row step then passed the check.
  rosbridge::RosImage image;
  image.topic = "/color";
  image.width = 989'855'748;
  image.height = 1;
  image.encoding = "rgb8";
  image.step = 12;
  image.data.assign(12, 0);
  try {
    (void)rosbridge::colorImage(image, "test");
    ADD_FAILURE() << "a colour image wider than its bytes was read";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too few bytes"), std::string::npos) << e.what();
  }
}

TEST(RealRealSenseBag, ADepthColourRecordingOfTheViewerImportsAlignedToItsColour) {
  // A real D435 recording (librealsense's unit-test resource, Apache-2.0): Viewer layout, depth and colour ~100 ms
  // apart at 6 fps, the colour stream's extrinsics ~15 mm from depth with a small rotation.
  const TempDir dir;
  const auto bag = testData("librealsense/single_depth_color_640x480.bag");
  const rosbridge::BagImportSummary s = rosbridge::importRealSenseBag(bag, dir / "session");
  EXPECT_EQ(s.depthImages, 2U);
  EXPECT_EQ(s.colorImages, 1U);
  EXPECT_GE(s.frames, 1U) << "the automatic pairing pairs the Viewer's unsynchronised streams";
  EXPECT_GT(s.syncTolerance, 0.02);
  EXPECT_LE(s.syncTolerance, 0.2);
  EXPECT_FALSE(s.aligned);
  EXPECT_NEAR(s.depthUnits, 0.001, 1e-9) << "the recorded Depth Units (a float32 option)";
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  const session::SessionReader reader(dir / "session");
  const session::Frame f = reader.readFrame(0);
  const double median = depthToColourEdgeDistance(f, reader.camera().depthScale);
  std::cout << "[ measured ] median depth-edge to colour-edge distance: " << median << " px\n";
  // Measured with this edge metric: 3.7 px; with identity extrinsics 13.7 px, with the extrinsics inverted (the old
  // import) 25.2 px. The median is bounded by colour texture: shifting the depth by +1..+12 px only brings it to 1.9.
  EXPECT_LE(median, 4.0) << "depth lands on its own colour";
  // No raw depth reads 65535 (no data on some firmware) as a far surface.
  std::size_t far = 0;
  for (const std::uint16_t d : f.depth.data) {
    far += d * reader.camera().depthScale > 20.0 ? 1 : 0;
  }
  EXPECT_EQ(far, 0U);
}

}  // namespace
}  // namespace pomeseg::test
