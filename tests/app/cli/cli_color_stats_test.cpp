// pomeseg-cli color-stats: boxed real images and simulated frames side by side; the simulator's colour overlap within
// the figures docs/simulator.md states; bad folders and box files refused in one line.
#include "engine/io/image_io.h"
#include "tests/app/cli/cli_test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <map>
#include <sstream>

namespace pomeseg::test {
namespace {

std::map<std::string, nlohmann::json> populations(const std::string& out) {
  std::map<std::string, nlohmann::json> result;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) {
      const auto j = nlohmann::json::parse(line);
      result[j["population"].get<std::string>()] = j;
    }
  }
  return result;
}

/// A 60 x 40 image: a red apple in a box, leaf green elsewhere, and its Supervisely file.
void writeBoxedImage(const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  core::ImageRgb8 image(60, 40, 3, 0);
  for (int v = 0; v < 40; ++v) {
    for (int u = 0; u < 60; ++u) {
      const bool apple = (u - 20) * (u - 20) + (v - 20) * (v - 20) <= 100;
      image.at(u, v, 0) = apple ? 190 : 50;
      image.at(u, v, 1) = apple ? 25 : 110;
      image.at(u, v, 2) = apple ? 30 : 35;
    }
  }
  io::writeColorPng(folder / "P1.png", image);
  writeFile(folder / "P1.json", R"({"size": {"height": 40, "width": 60}, "objects": [
    {"classTitle": "apple_manual_annot", "geometryType": "rectangle", "points": {"exterior": [[10, 10], [30, 30]]}}]})");
}

TEST(CliColorStats, RealImagesWithBoxes) {
  const TempDir dir;
  writeBoxedImage(dir / "survey" / "2022_09_21");
  const ProcessResult r = runCli({"color-stats", "--images", (dir / "survey").string(), "--stride", "1", "--json",
                                  "--plots", (dir / "plots").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  auto p = populations(r.out);
  ASSERT_EQ(p.size(), 2U) << r.out << "(no simulated frames unless asked for)";
  const auto& apples = p.at("real apples 2022_09_21");
  const auto& rest = p.at("real outside boxes 2022_09_21");
  EXPECT_GT(apples["pixels"].get<int>(), 150) << "pi 8^2 = 201";
  EXPECT_EQ(rest["pixels"].get<int>(), 60 * 40 - 21 * 21);
  EXPECT_NEAR(apples["kept_by_filter"]["red"].get<double>(), 1.0, 1e-9) << "the disc fills the shrunk ellipse";
  EXPECT_NEAR(rest["kept_by_filter"]["apples"].get<double>(), 0.0, 1e-9);
  EXPECT_GT(rest["hue_deg"]["median"].get<double>(), 90.0);
  for (const char* png : {"hue.png", "saturation.png", "value.png"}) {
    EXPECT_GT(std::filesystem::file_size(dir / "plots" / png), 1000U) << png;
  }
}

// The simulator's colour overlap (tuning seeds): what the fixed "apples" filter keeps of each kind of surface, within
// the bands docs/simulator.md states next to the real images' figures.
TEST(CliColorStats, SimulatedColoursOverlapAsStated) {
  const ProcessResult r =
      runCli({"color-stats", "--presets", "trellis-demo", "trellis-deep", "--seeds", "1..2", "--views", "2", "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  auto p = populations(r.out);
  const auto kept = [&](const std::string& name, const std::string& scene = "trellis-demo") {
    EXPECT_TRUE(p.contains(name + " " + scene)) << name << " " << scene << " missing from\n" << r.out;
    return p.contains(name + " " + scene) ? p.at(name + " " + scene)["kept_by_filter"]["apples"].get<double>() : -1.0;
  };
  EXPECT_GT(kept("sim red apples"), 0.85);
  EXPECT_GE(kept("sim green apples", "trellis-deep"), 0.0);
  EXPECT_LT(kept("sim red apples"), 0.995) << "shadows, highlights and russet lose some red skin";
  EXPECT_GT(kept("sim bicolour apples"), 0.05);
  EXPECT_LT(kept("sim bicolour apples"), 0.5) << "pale, blushed skin: real Fuji in September 0.17";
  EXPECT_LT(kept("sim green apples", "trellis-deep"), 0.1) << "real green fruit (July, August): 0.00";
  EXPECT_LT(kept("sim leaves"), 0.01) << "real pixels outside the boxes: 0.009-0.013";
  const auto& leaves = p.at("sim leaves trellis-demo");
  EXPECT_GT(leaves["saturation"]["median"].get<double>(), 0.15);
  EXPECT_LT(leaves["saturation"]["median"].get<double>(), 0.4) << "camera-rendered foliage is far from pure green";
  EXPECT_GT(leaves["hue_deg"]["median"].get<double>(), 80.0);
  EXPECT_LT(leaves["hue_deg"]["median"].get<double>(), 130.0);
}

TEST(CliColorStats, BadInputIsOneLine) {
  const TempDir dir;
  expectCliError({"color-stats", "--images", (dir / "nothing").string()}, {"nothing", "no such folder"});
  std::filesystem::create_directories(dir / "empty");
  expectCliError({"color-stats", "--images", (dir / "empty").string()}, {"empty", "Supervisely"});
  writeBoxedImage(dir / "broken");
  writeFile(dir / "broken" / "P1.json", R"({"size": {"height": 40, "width": 60}, "objects": [{"geometryType": )");
  expectCliError({"color-stats", "--quiet", "--images", (dir / "broken").string()}, {"P1.json", "JSON"});
  writeBoxedImage(dir / "resized");
  writeFile(dir / "resized" / "P1.json", R"({"size": {"height": 80, "width": 60}})");
  expectCliError({"color-stats", "--quiet", "--images", (dir / "resized").string()}, {"P1.json", "size"});
  writeBoxedImage(dir / "truncated");
  copyTruncated(dir / "truncated" / "P1.png", dir / "truncated" / "P2.png", 50);
  std::filesystem::copy_file(dir / "truncated" / "P1.json", dir / "truncated" / "P2.json");
  expectCliError({"color-stats", "--quiet", "--images", (dir / "truncated").string()}, {"P2.png"});
  expectCliError({"color-stats", "--presets", "trellis-demo", "--seeds", "5..1"}, {"--seeds"});
}

}  // namespace
}  // namespace pomeseg::test
