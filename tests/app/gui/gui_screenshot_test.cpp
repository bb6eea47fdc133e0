// The pomeseg program's command line: --open FILE --screenshot OUT.png renders and exits.
#include "tests/support/image_compare.h"
#include "tests/support/run_process.h"
#include "tests/support/sparse_cloud.h"
#include "tests/support/test_paths.h"

#include <QImage>

#include <gtest/gtest.h>

namespace pomeseg::test {
namespace {

ProcessResult runGui(const std::vector<std::string>& args, const std::map<std::string, std::string>& env = {}) {
  return runProcess(program("pomeseg"), args, std::chrono::seconds(120), env);
}

/// One line on stderr naming `parts`, and the exit status: 1 for a failure, 2 for a bad command line (as the CLI's).
void expectGuiError(const ProcessResult& r, const std::vector<std::string>& parts, int status = 1) {
  EXPECT_FALSE(r.timedOut);
  EXPECT_EQ(r.exitCode, status) << r.err;
  const auto lines = r.errLines();
  ASSERT_EQ(lines.size(), 1U) << r.err;
  EXPECT_EQ(lines[0].rfind("pomeseg: ", 0), 0U) << lines[0];
  for (const auto& part : parts) {
    EXPECT_NE(lines[0].find(part), std::string::npos) << "'" << part << "' not in: " << lines[0];
  }
}

TEST(GuiScreenshot, RendersARealFileAndExits) {
  TempDir dir;
  const auto out = dir / "apple.png";
  const ProcessResult r =
      runGui({"--open", testData("uw-apple/apple.pcd").string(), "--screenshot", out.string(), "--size", "320x240"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const QImage image(QString::fromStdString(out.string()));
  ASSERT_FALSE(image.isNull());
  EXPECT_EQ(image.size(), QSize(320, 240));
  // The apple fills a good part of the view, and its colour is red-dominated.
  const QColor background = image.pixelColor(2, 2);
  const double covered = foregroundFraction(image, background, 20);
  EXPECT_GT(covered, 0.05) << saveForInspection(image, "gui_screenshot_apple");
  EXPECT_LT(covered, 0.9) << saveForInspection(image, "gui_screenshot_apple");
}

TEST(GuiScreenshot, ACloudAboveTheMemoryCeilingIsRefusedInOneLine) {
  // 20 M points declared, the body a hole: refused from the header, the view's own copies counted.
  TempDir dir;
  writeSparsePcd(dir / "huge.pcd", 20'000'000);
  expectGuiError(runGui({"--memory-limit", "1G", "--open", (dir / "huge.pcd").string(), "--screenshot",
                         (dir / "out.png").string()}),
                 {"huge.pcd", "20000000 points", "needs about 1.2 GiB", "memory ceiling of 1.0 GiB"});
  EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));
  expectGuiError(runGui({"--memory-limit", "lots"}), {"--memory-limit 'lots'"}, 2);
}

TEST(GuiScreenshot, DefaultsToTheSimulatedOrchard) {
  TempDir dir;
  const auto out = dir / "default.png";
  const ProcessResult r = runGui({"--screenshot", out.string(), "--size", "400x300"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const QImage image(QString::fromStdString(out.string()));
  ASSERT_EQ(image.size(), QSize(400, 300));
  // The canopy fills much of the view: mostly (muted, camera-rendered) green leaves, with some red apples.
  EXPECT_GT(foregroundFraction(image, image.pixelColor(2, 2), 20), 0.25)
      << saveForInspection(image, "gui_default_demo");
  int green = 0;
  int red = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      green += c.hsvHueF() > 60.0 / 360.0 && c.hsvHueF() < 170.0 / 360.0 && c.hsvSaturationF() > 0.12 ? 1 : 0;
      red += c.red() > c.green() + 60 && c.red() > c.blue() + 60 ? 1 : 0;
    }
  }
  EXPECT_GT(green, 15000) << saveForInspection(image, "gui_default_demo");
  EXPECT_GT(red, 300) << saveForInspection(image, "gui_default_demo");
}

TEST(GuiScreenshot, OtherPresetsAndSeeds) {
  TempDir dir;
  const auto out = dir / "single.png";
  const ProcessResult r = runGui({"--demo", "--preset", "single-apple", "--views", "2", "--seed", "3", "--screenshot",
                                  out.string(), "--size", "300x300"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const QImage image(QString::fromStdString(out.string()));
  EXPECT_GT(foregroundFraction(image, image.pixelColor(2, 2), 20), 0.1) << saveForInspection(image, "gui_single_apple");
  expectGuiError(runGui({"--preset", "mars", "--screenshot", (dir / "x.png").string()}), {"--preset 'mars'"}, 2);
  expectGuiError(runGui({"--views", "0", "--screenshot", (dir / "x.png").string()}), {"--views '0'"}, 2);
}

TEST(GuiScreenshot, BrokenFileFailsWithOneLine) {
  TempDir dir;
  copyTruncated(testData("pcl-data/tutorials/pairwise/capture0001.pcd"), dir / "cut.pcd", 3000);
  const ProcessResult r = runGui({"--open", (dir / "cut.pcd").string(), "--screenshot", (dir / "x.png").string()});
  expectGuiError(r, {"cut.pcd", "truncated"});
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(GuiScreenshot, MissingFileFailsWithOneLine) {
  TempDir dir;
  const ProcessResult r = runGui({"--open", "/nonexistent/a.ply", "--screenshot", (dir / "x.png").string()});
  expectGuiError(r, {"/nonexistent/a.ply", "no such file"});
}

TEST(GuiScreenshot, UnwritableOutputFails) {
  const ProcessResult r =
      runGui({"--open", testData("uw-apple/apple.pcd").string(), "--screenshot", "/nonexistent/dir/x.png"});
  expectGuiError(r, {"/nonexistent/dir/x.png", "cannot write screenshot"});
}

TEST(GuiCommandLine, BadOptionValues) {
  expectGuiError(runGui({"--size", "huge", "--screenshot", "/tmp/x.png"}), {"--size 'huge'"}, 2);
  expectGuiError(runGui({"--color-mode", "purple", "--screenshot", "/tmp/x.png"}), {"--color-mode 'purple'"}, 2);
  expectGuiError(runGui({"--point-size", "0", "--screenshot", "/tmp/x.png"}), {"--point-size '0'"}, 2);
  expectGuiError(runGui({"--frobnicate"}), {"frobnicate"}, 2);
}

TEST(GuiCommandLine, HelpExitsCleanly) {
  const ProcessResult r = runGui({"--help"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("--screenshot"), std::string::npos) << r.out;
}

TEST(GuiCommandLine, NoDisplayIsAClearError) {
  const ProcessResult r = runGui({"--screenshot", "/tmp/x.png"}, {{"DISPLAY", ""}, {"QT_QPA_PLATFORM", ""}});
  expectGuiError(r, {"no X display", "xvfb-run"});
}

}  // namespace
}  // namespace pomeseg::test
