// The learned colour model: it separates a real apple's colours from a real tabletop's on held-out points, survives
// a round trip through every file format, refuses every kind of bad file with its name, and drives the colour
// filter and the pipeline config (`color_filter.model`).
#include "engine/perception/learned_color_model.h"

#include "engine/core/error.h"
#include "engine/io/cloud_reader.h"
#include "engine/perception/color_filter.h"
#include "engine/perception/color_samples.h"
#include "engine/perception/pipeline_config.h"
#include "tests/support/test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

namespace pomeseg::perception {
namespace {

std::vector<core::Rgb8> colorsOf(const std::string& relative) {
  const auto cloud = io::readCloud(pomeseg::test::testData(relative)).cloud;
  EXPECT_TRUE(cloud.hasColors()) << relative;
  return cloud.colors;
}

/// Even-indexed colours to learn from, odd-indexed ones to test on.
std::pair<std::vector<core::Rgb8>, std::vector<core::Rgb8>> split(const std::vector<core::Rgb8>& all) {
  std::pair<std::vector<core::Rgb8>, std::vector<core::Rgb8>> out;
  for (std::size_t i = 0; i < all.size(); ++i) {
    (i % 2 == 0 ? out.first : out.second).push_back(all[i]);
  }
  return out;
}

double keptShare(const LearnedColorModel& m, const std::vector<core::Rgb8>& colors) {
  std::size_t kept = 0;
  for (const auto& c : colors) {
    kept += m.keeps(c) ? 1 : 0;
  }
  return static_cast<double>(kept) / static_cast<double>(colors.size());
}

struct RealSplit {
  std::vector<core::Rgb8> fruitTest;
  std::vector<core::Rgb8> backgroundTest;
  ColorSamples training;
};

const RealSplit& realSplit() {
  static const RealSplit s = [] {
    RealSplit r;
    auto [fruitTrain, fruitTest] = split(colorsOf("uw-apple/apple.pcd"));      // a real apple (Kinect)
    auto [backTrain, backTest] = split(colorsOf("pcl-data/mOSD/test55.pcd"));  // a real cluttered tabletop
    r.training.fruit = std::move(fruitTrain);
    r.training.background = std::move(backTrain);
    r.fruitTest = std::move(fruitTest);
    r.backgroundTest = std::move(backTest);
    return r;
  }();
  return s;
}

const LearnedColorModel& realModel() {
  static const LearnedColorModel m = LearnedColorModel::train(realSplit().training, {});
  return m;
}

TEST(LearnedColorModel, SeparatesARealAppleFromARealTabletopOnHeldOutPoints) {
  const auto& s = realSplit();
  const double fruit = keptShare(realModel(), s.fruitTest);
  const double background = keptShare(realModel(), s.backgroundTest);
  // Chroma only (the default): this apple is dark (V ≈ 0.2), where chroma is noisy.
  EXPECT_GT(fruit, 0.75) << "held-out apple colours kept";
  EXPECT_LT(background, 0.15) << "held-out tabletop colours kept";
  // With lightness (same light for training and test here), both get better.
  ColorModelTrainOptions lab;
  lab.space = ColorSpace::Lab;
  const auto withLightness = LearnedColorModel::train(s.training, lab);
  EXPECT_GT(keptShare(withLightness, s.fruitTest), 0.9);
  EXPECT_LT(keptShare(withLightness, s.backgroundTest), 0.1);
  // The HSV presets, tuned to the simulator, do worse on the same points (the reason for learning).
  const auto preset = *colorFilterPreset("apples");
  std::size_t presetKept = 0;
  for (const auto& c : s.fruitTest) {
    presetKept += colorFilterKeeps(c, preset) ? 1 : 0;
  }
  EXPECT_LT(static_cast<double>(presetKept) / static_cast<double>(s.fruitTest.size()), fruit);
}

TEST(LearnedColorModel, TheLookUpTableAgreesWithTheMixturesAtItsCellCentres) {
  for (int r = 2; r < 256; r += 36) {
    for (int g = 2; g < 256; g += 44) {
      for (int b = 2; b < 256; b += 52) {
        const core::Rgb8 c{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)};
        const double exact = realModel().exactLogRatio(c);
        EXPECT_NEAR(realModel().logRatio(c), exact, 1e-3 * (1.0 + std::abs(exact))) << r << "," << g << "," << b;
      }
    }
  }
}

TEST(LearnedColorModel, ThresholdTradesFruitKeptForBackgroundRejected) {
  const auto& s = realSplit();
  const auto strict = realModel().withThreshold(5.0);
  const auto loose = realModel().withThreshold(-5.0);
  EXPECT_LE(keptShare(strict, s.fruitTest), keptShare(realModel(), s.fruitTest));
  EXPECT_LE(keptShare(strict, s.backgroundTest), keptShare(realModel(), s.backgroundTest));
  EXPECT_GE(keptShare(loose, s.backgroundTest), keptShare(realModel(), s.backgroundTest));
  EXPECT_EQ(strict.threshold(), 5.0);
}

TEST(LearnedColorModel, RoundTripsThroughYamlXmlAndJson) {
  const pomeseg::test::TempDir dir;
  for (const char* name : {"m.yml", "m.xml", "m.json"}) {
    realModel().write(dir / name);
    const auto back = LearnedColorModel::read(dir / name);
    EXPECT_EQ(back.space(), realModel().space()) << name;
    EXPECT_EQ(back.fruitComponents(), realModel().fruitComponents()) << name;
    EXPECT_EQ(back.record().fruitSamples, realSplit().training.fruit.size()) << name;
    EXPECT_EQ(back.threshold(), realModel().threshold()) << name;
    for (int r = 0; r < 256; r += 5) {
      for (int g = 0; g < 256; g += 7) {
        for (int b = 0; b < 256; b += 11) {
          const core::Rgb8 c{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)};
          ASSERT_NEAR(back.logRatio(c), realModel().logRatio(c), 1e-3F * (1.F + std::abs(realModel().logRatio(c))))
              << name << " at " << r << "," << g << "," << b;
        }
      }
    }
  }
}

void expectReadError(const std::filesystem::path& path, const std::string& part) {
  try {
    (void)LearnedColorModel::read(path);
    ADD_FAILURE() << "read a bad model: " << path;
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.filename().string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(LearnedColorModel, BadFilesAreRefusedNamingTheFileAndTheFault) {
  const pomeseg::test::TempDir dir;
  realModel().write(dir / "good.yml");
  const std::string good = pomeseg::test::readFile(dir / "good.yml");
  const auto write = [&](const std::string& name, const std::string& text) {
    pomeseg::test::writeFile(dir / name, text);
    return dir / name;
  };
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  expectReadError(dir / "missing.yml", "missing.yml");
  expectReadError(write("empty.yml", ""), "empty");
  expectReadError(write("truncated.yml", good.substr(0, good.size() / 2)), "");
  expectReadError(write("garbage.yml", "%YAML:1.0\n---\n{{{: ]["), "");
  expectReadError(write("binary.yml", std::string("\x89PNG\r\n\x1a\n\0\0", 10)), "");
  expectReadError(write("other.yml", "%YAML:1.0\n---\nformat: something-else\n"), "not a colour model");
  expectReadError(write("newer.yml", replaced("version: 1", "version: 9")), "version 9");
  expectReadError(write("space.yml", replaced("color_space: ab", "color_space: hsv")), "color_space");
  expectReadError(write("nan.yml", replaced("threshold: 0.", "threshold: .Nan")), "threshold");
  expectReadError(write("nomix.yml", replaced("fruit:", "fruit_gone:")), "'fruit'");
  // A truncated file must never read as a model (with whatever mixtures happen to survive).
  for (std::size_t cut : {good.size() - 40, good.size() * 3 / 4}) {
    try {
      (void)LearnedColorModel::read(write("cut.yml", good.substr(0, cut)));
      ADD_FAILURE() << "a model cut at " << cut << " of " << good.size() << " bytes was read";
    } catch (const core::InputError&) {
    }
  }
  {
    std::ofstream huge(dir / "huge.yml", std::ios::binary);
    huge << good;
    huge << std::string(17U << 20U, ' ');
  }
  expectReadError(dir / "huge.yml", "huge.yml");
}

TEST(LearnedColorModel, TrainingRefusesTooFewSamplesAndStopsOnRequest) {
  ColorSamples few;
  few.fruit.assign(10, {200, 30, 30});
  few.background.assign(1000, {30, 200, 30});
  EXPECT_THROW((void)LearnedColorModel::train(few, {}), core::InputError);
  std::stop_source stop;
  stop.request_stop();
  EXPECT_THROW((void)LearnedColorModel::train(realSplit().training, {}, {}, stop.get_token()), core::Cancelled);
}

TEST(LearnedColorModel, SamplesFromBoxesMasksAndLabelledClouds) {
  core::ImageRgb8 image(20, 10, 3, 0);
  for (int v = 0; v < 10; ++v) {
    for (int u = 0; u < 20; ++u) {
      image.at(u, v, 0) = u < 10 ? 200 : 20;  // left half "fruit" red, right half green
      image.at(u, v, 1) = u < 10 ? 20 : 200;
    }
  }
  const auto boxes = samplesFromBoxes(image, {{0, 0, 9, 9}}, {{0, 0, 9, 9}}, 1.0, 1);
  ASSERT_FALSE(boxes.fruit.empty());
  EXPECT_TRUE(std::all_of(boxes.fruit.begin(), boxes.fruit.end(), [](const auto& c) { return c.r == 200; }));
  EXPECT_EQ(boxes.background.size(), 100U) << "every pixel outside the box";
  core::ImageRgb8 mask(20, 10, 3, 0);
  mask.at(3, 4, 1) = 255;
  const auto masked = samplesFromMask(image, mask, 1);
  EXPECT_EQ(masked.fruit.size(), 1U);
  EXPECT_EQ(masked.background.size(), 199U);
  EXPECT_THROW((void)samplesFromMask(image, core::ImageRgb8(5, 5, 3, 0), 1), core::InputError);

  core::PointCloud cloud;
  cloud.points.assign(3, Eigen::Vector3f::Zero());
  cloud.colors = {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  core::PointLabels labels = core::PointLabels::unlabelled(3);
  labels.classes = {1, 2, 0};
  const auto fromCloud = samplesFromLabelledCloud(cloud, labels, 1);
  EXPECT_EQ(fromCloud.fruit, (std::vector<core::Rgb8>{{1, 1, 1}}));
  EXPECT_EQ(fromCloud.background, (std::vector<core::Rgb8>{{2, 2, 2}})) << "unlabelled points count as neither";
  labels.classes.pop_back();
  EXPECT_THROW((void)samplesFromLabelledCloud(cloud, labels, 1), core::InputError);
}

TEST(LearnedColorModel, DrivesTheFilterAndIsNamedByThePipelineConfig) {
  const pomeseg::test::TempDir dir;
  realModel().write(dir / "fuji.yml");
  pomeseg::test::writeFile(dir / "config.json", R"({"color_filter": {"model": "fuji.yml", "model_threshold": -1.0}})");
  const PipelineConfig c = readPipelineConfig((dir / "config.json").string());
  ASSERT_TRUE(c.color.learned) << "a relative model path is found beside the config";
  EXPECT_EQ(c.color.learned->threshold(), -1.0);
  EXPECT_EQ(std::filesystem::path(c.color.learnedPath), std::filesystem::absolute(dir / "fuji.yml"));

  core::PointCloud cloud;
  const auto& s = realSplit();
  for (std::size_t i = 0; i < 200; ++i) {
    cloud.points.emplace_back(0.F, 0.F, static_cast<float>(i));
    cloud.colors.push_back(i < 100 ? s.fruitTest[i * 7] : s.backgroundTest[i * 131]);
  }
  const auto kept = colorFilterIndices(cloud, c.color);
  const auto fruitKept = std::count_if(kept.begin(), kept.end(), [](std::size_t i) { return i < 100; });
  EXPECT_GT(fruitKept, 70);
  EXPECT_LT(static_cast<long>(kept.size()) - fruitKept, 30);

  // Written back, the config names the model by its absolute path and reads again the same.
  const nlohmann::json j = pipelineConfigToJson(c);
  EXPECT_EQ(j["color_filter"]["model"], c.color.learnedPath);
  const PipelineConfig again = pipelineConfigFromJson(j, "written");
  ASSERT_TRUE(again.color.learned);
  EXPECT_EQ(again.color.learned->threshold(), -1.0);

  // A bad model is an error naming the field and the file; a threshold without a model is refused.
  pomeseg::test::writeFile(dir / "bad.yml", "%YAML:1.0\n---\nformat: x\n");
  const auto expectConfigError = [&](const std::string& text, const std::string& part) {
    pomeseg::test::writeFile(dir / "c2.json", text);
    try {
      (void)readPipelineConfig((dir / "c2.json").string());
      ADD_FAILURE() << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expectConfigError(R"({"color_filter": {"model": "bad.yml"}})", "bad.yml");
  expectConfigError(R"({"color_filter": {"model": "nowhere.yml"}})", "color_filter.model");
  expectConfigError(R"({"color_filter": {"model_threshold": 2}})", "needs a model");
  // "model": "" turns a model off again.
  EXPECT_FALSE(pipelineConfigFromJson(nlohmann::json::parse(R"({"color_filter": {"model": ""}})"), "x").color.learned);
}

}  // namespace
}  // namespace pomeseg::perception
