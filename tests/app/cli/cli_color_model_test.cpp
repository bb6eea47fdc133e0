// pomeseg-cli color-model: train from Supervisely and VOC boxes, masks and labelled clouds; evaluate presets and
// models per folder, and train-on-one-folder / test-on-the-others; info; bad inputs refused in one line.
#include "engine/core/point_labels.h"
#include "engine/core/random.h"
#include "engine/io/image_io.h"
#include "engine/io/label_files.h"
#include "tests/app/cli/cli_test_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>

namespace pomeseg::test {
namespace {

/// A 60 x 40 image: a noisy red apple disc in a box at (10..30, 10..30), noisy leaf green elsewhere.
core::ImageRgb8 orchardImage(std::uint64_t seed, int red) {
  core::Rng rng(seed);
  core::ImageRgb8 image(60, 40, 3, 0);
  for (int v = 0; v < 40; ++v) {
    for (int u = 0; u < 60; ++u) {
      const bool apple = (u - 20) * (u - 20) + (v - 20) * (v - 20) <= 100;
      const auto noisy = [&](int c) {
        return static_cast<std::uint8_t>(std::clamp(c + static_cast<int>(rng.normal(0, 8)), 0, 255));
      };
      image.at(u, v, 0) = noisy(apple ? red : 50);
      image.at(u, v, 1) = noisy(apple ? 30 : 120);
      image.at(u, v, 2) = noisy(apple ? 35 : 40);
    }
  }
  return image;
}

constexpr const char* kSupervisely = R"({"size": {"height": 40, "width": 60}, "objects": [
  {"classTitle": "apple_manual_annot", "geometryType": "rectangle", "points": {"exterior": [[10, 10], [30, 30]]}}]})";

void writeDate(const std::filesystem::path& folder, std::uint64_t seed, int red) {
  std::filesystem::create_directories(folder);
  io::writeColorPng(folder / "P1.png", orchardImage(seed, red));
  writeFile(folder / "P1.json", kSupervisely);
}

std::vector<nlohmann::json> jsonLines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) {
      lines.push_back(nlohmann::json::parse(line));
    }
  }
  return lines;
}

TEST(CliColorModel, TrainsFromBoxesAndScoresPerFolderAndAcrossFolders) {
  const TempDir dir;
  writeDate(dir / "survey" / "2022_07_07", 1, 170);
  writeDate(dir / "survey" / "2022_09_21", 2, 200);
  // Leaves labelled later, in a folder laid out like the survey.
  std::filesystem::create_directories(dir / "leaves" / "2022_09_21");
  writeFile(dir / "leaves" / "2022_09_21" / "P1.json", R"({"size": {"height": 40, "width": 60}, "objects": [
    {"classTitle": "leaf_manual_annot", "geometryType": "rectangle", "points": {"exterior": [[40, 5], [55, 35]]}}]})");

  const auto model = dir / "july.yml";
  ProcessResult r = runCli({"color-model", "train", "--images", (dir / "survey" / "2022_07_07").string(), "--out",
                            model.string(), "--stride", "1"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("colour model"), std::string::npos) << r.out;
  r = runCli({"color-model", "info", model.string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["color_space"], "ab");
  EXPECT_GT(info["fruit_samples"].get<int>(), 150);
  EXPECT_EQ(info["sources"].size(), 1U);

  r = runCli({"color-model", "evaluate", "--images", (dir / "survey").string(), "--extra-boxes",
              (dir / "leaves").string(), "--models", model.string(), "--presets", "red", "--cross-group", "--json",
              "--stride", "1"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto rows = jsonLines(r.out);
  const auto row = [&](const std::string& filter, const std::string& tested) {
    for (const auto& j : rows) {
      if (j["filter"] == filter && j["tested_on"] == tested) {
        return j;
      }
    }
    ADD_FAILURE() << "no row " << filter << " / " << tested << " in\n" << r.out;
    return nlohmann::json();
  };
  // The disc is π·10² of the 21 x 21 box: 0.71 of its pixels are apple.
  const auto september = row("model july.yml", "2022_09_21");
  EXPECT_NEAR(september["fruit_box_kept"].get<double>(), 0.71, 0.08);
  EXPECT_EQ(september["leaf_pixels"].get<int>(), 16 * 31);
  EXPECT_LT(september["leaf_kept"].get<double>(), 0.02);
  EXPECT_LT(september["outside_kept"].get<double>(), 0.02);
  EXPECT_TRUE(row("model july.yml", "2022_07_07")["leaf_kept"].is_null()) << "no leaves labelled in July";
  // Trained on one folder, scored on the other only.
  const auto held = row("trained on 2022_07_07", "2022_09_21");
  EXPECT_NEAR(held["fruit_box_kept"].get<double>(), 0.71, 0.08);
  for (const auto& j : rows) {
    EXPECT_FALSE(j["filter"] == "trained on 2022_07_07" && j["tested_on"] == "2022_07_07")
        << "a model is never scored on the folder it was trained on";
  }
  EXPECT_GT(row("preset red", "all groups")["fruit_box_kept"].get<double>(), 0.3) << "presets are scored too";
}

TEST(CliColorModel, TrainsFromVocBoxesMasksAndLabelledClouds) {
  const TempDir dir;
  std::filesystem::create_directories(dir / "voc" / "JPEGImages");
  std::filesystem::create_directories(dir / "voc" / "Annotations");
  io::writeColorPng(dir / "voc" / "JPEGImages" / "t.png", orchardImage(3, 190));
  writeFile(dir / "voc" / "Annotations" / "t.xml",
            "<annotation><filename>t.png</filename><size><width>60</width><height>40</height></size><object><name>"
            "apple</name><bndbox><xmin>11</xmin><ymin>11</ymin><xmax>31</xmax><ymax>31</ymax></bndbox></object>"
            "</annotation>");
  ProcessResult r = runCli({"color-model", "train", "--images", (dir / "voc").string(), "--fruit-box-class", "apple",
                            "--out", (dir / "voc.json").string(), "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "voc.json"));

  core::ImageRgb8 mask(60, 40, 3, 0);
  for (int v = 12; v < 28; ++v) {
    for (int u = 12; u < 28; ++u) {
      mask.at(u, v, 0) = 255;
    }
  }
  io::writeColorPng(dir / "mask.png", mask);
  io::writeColorPng(dir / "image.png", orchardImage(4, 190));
  r = runCli({"color-model", "train", "--mask", (dir / "image.png").string() + ":" + (dir / "mask.png").string(),
              "--stride", "1", "--out", (dir / "mask.yml").string(), "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;

  core::PointCloud cloud;
  core::PointLabels labels = core::PointLabels::unlabelled(400);
  core::Rng rng(5);
  for (int i = 0; i < 400; ++i) {
    cloud.points.emplace_back(static_cast<float>(i) * 0.001F, 0.F, 0.5F);
    const bool apple = i < 200;
    const auto n = [&](int c) {
      return static_cast<std::uint8_t>(std::clamp(c + static_cast<int>(rng.normal(0, 8)), 0, 255));
    };
    cloud.colors.push_back({n(apple ? 190 : 50), n(apple ? 30 : 120), n(apple ? 35 : 40)});
    labels.classes[i] = apple ? 1 : 2;  // apple, leaf
    labels.instances[i] = apple ? 1 : 0;
  }
  cloud.width = 400;
  io::writeLabelledCloud(dir / "labelled.pcd", cloud, labels);
  r = runCli({"color-model", "train", "--clouds", (dir / "labelled.pcd").string(), "--out",
              (dir / "cloud.yml").string(), "--quiet"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = runCli({"color-model", "info", (dir / "cloud.yml").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["fruit_samples"], 200);
}

TEST(CliColorModel, BadInputsAreRefusedInOneLine) {
  const TempDir dir;
  std::filesystem::create_directories(dir / "empty");
  expectCliError({"color-model", "train", "--images", (dir / "nowhere").string(), "--out", (dir / "m.yml").string()},
                 {"nowhere", "no such"});
  expectCliError({"color-model", "train", "--images", (dir / "empty").string(), "--out", (dir / "m.yml").string()},
                 {"empty", "no annotated image"});
  expectCliError({"color-model", "train", "--out", (dir / "m.yml").string()}, {"--images"});
  expectCliError({"color-model", "train", "--mask", "only-one-part", "--out", (dir / "m.yml").string()},
                 {"IMAGE:MASK"});
  writeDate(dir / "one", 1, 190);
  writeFile(dir / "one" / "P1.json", R"({"size": {"height": 80, "width": 60}, "objects": []})");
  expectCliError({"color-model", "train", "--images", (dir / "one").string(), "--out", (dir / "m.yml").string()},
                 {"P1.json", "size"});
  writeFile(dir / "bad.yml", "%YAML:1.0\n---\nformat: nope\n");
  expectCliError({"color-model", "info", (dir / "bad.yml").string()}, {"bad.yml", "not a colour model"});
  expectCliError(
      {"color-model", "evaluate", "--images", (dir / "one").string(), "--models", (dir / "missing.yml").string()},
      {"missing.yml"});
  writeDate(dir / "single", 1, 190);
  expectCliError({"color-model", "evaluate", "--images", (dir / "single").string(), "--cross-group"},
                 {"--cross-group", "two folders"});
}

}  // namespace
}  // namespace pomeseg::test
