// Mount files: a calibrated mount round-trips exactly, and every kind of bad file is refused with a clear line.
#include "engine/robot/mount_file.h"

#include "engine/core/error.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>

namespace pomeseg::robot {
namespace {

CameraMount offNominal() {
  CameraMount m;
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  delta.linear() = Eigen::AngleAxisd(0.03, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  delta.translation() = Eigen::Vector3d(0.004, -0.002, 0.011);
  m.handToCamera = m.handToCamera * delta;
  return m;
}

TEST(MountFile, RoundTripsAMountAndItsCalibrationRecord) {
  const test::TempDir dir;
  MountRecord record{offNominal(), "calibrate hand-eye", {{"views_used", 12}, {"chosen", "refined"}}};
  writeMountFile(dir / "mount.json", record);
  const MountRecord back = readMountFile(dir / "mount.json");
  EXPECT_TRUE(back.mount.handToCamera.isApprox(record.mount.handToCamera, 1e-12));
  EXPECT_EQ(back.source, "calibrate hand-eye");
  EXPECT_EQ(back.calibration["views_used"], 12);
  const nlohmann::json doc = mountToJson(record);
  EXPECT_EQ(doc["format"], "pomeseg-mount");
  EXPECT_EQ(doc["parent"], "right_hand");
  EXPECT_GE(doc["rotation_xyzw"][3].get<double>(), 0.0) << "qw >= 0, one form per rotation";
}

void expectRefused(const std::string& text, const std::string& part) {
  const test::TempDir dir;
  test::writeFile(dir / "mount.json", text);
  try {
    (void)readMountFile(dir / "mount.json");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("mount.json"), std::string::npos) << what;
    EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
  }
}

TEST(MountFile, BadFilesAreRefusedWithTheFieldAtFault) {
  const std::string good = mountToJson({offNominal(), "nominal", nullptr}).dump();
  expectRefused("", "not valid JSON");
  expectRefused(good.substr(0, good.size() / 2), "not valid JSON");
  expectRefused("[1, 2, 3]", "JSON object");
  expectRefused(R"({"format": "pomeseg-workcell", "version": 1})", "not a mount file");
  expectRefused(R"({"format": "pomeseg-mount", "version": 9, "translation_m": [0,0,0], "rotation_xyzw": [0,0,0,1]})",
                "newer");
  expectRefused(R"({"format": "pomeseg-mount", "version": 1, "rotation_xyzw": [0,0,0,1]})", "translation_m");
  expectRefused(R"({"format": "pomeseg-mount", "version": 1, "translation_m": [0,0], "rotation_xyzw": [0,0,0,1]})",
                "3 numbers");
  expectRefused(R"({"format": "pomeseg-mount", "version": 1, "translation_m": [0,"x",0], "rotation_xyzw": [0,0,0,1]})",
                "finite");
  expectRefused(R"({"format": "pomeseg-mount", "version": 1, "translation_m": [0,0,0], "rotation_xyzw": [0,0,0,2]})",
                "unit quaternion");
  expectRefused(R"({"format": "pomeseg-mount", "version": 1, "translation_m": [0,0,60], "rotation_xyzw": [0,0,0,1]})",
                "metres");
  expectRefused(R"({"format": "pomeseg-mount", "version": 1, "parent": "base", "translation_m": [0,0,0],
                    "rotation_xyzw": [0,0,0,1]})",
                "right_hand");
  expectRefused(
      R"({"format": "pomeseg-mount", "version": 1, "translation_m": [0,0,1e999], "rotation_xyzw": [0,0,0,1]})",
      "not valid JSON");
  try {
    (void)readMountFile("/nonexistent/mount.json");
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
  const test::TempDir dir;
  test::writeFile(dir / "mount.json", std::string(2U << 20U, ' '));
  EXPECT_THROW((void)readMountFile(dir / "mount.json"), core::InputError) << "a huge file is refused before reading";
}

}  // namespace
}  // namespace pomeseg::robot
