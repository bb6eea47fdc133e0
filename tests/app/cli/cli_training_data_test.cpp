// Training data from one labelled map: the labels propagated to every view against the simulator's own label images
// (visible masks) and its spheres seen by the true cameras (amodal masks), boxes and visible fractions; the four
// export formats read back by pomeseg's readers and by an independent COCO RLE decoder.
#include "engine/annotation/run_labels.h"
#include "engine/annotation/run_views.h"
#include "engine/annotation/view_masks.h"
#include "engine/io/box_annotations.h"
#include "engine/io/json_file.h"
#include "engine/session/session_reader.h"
#include "tests/app/cli/cli_test_helpers.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

namespace pomeseg::test {
namespace {

/// The scene seed: 1003, or POMESEG_TRAINING_SEED (the figures in docs/labels.md are over seeds 1000–1004, one run
/// of TrainingData.PropagatedMasks* each).
std::string trainingSeed() {
  const char* seed = std::getenv("POMESEG_TRAINING_SEED");
  return seed != nullptr && *seed != '\0' ? std::string(seed) : std::string("1003");
}

/// A simulated session and its scan (5 views, trellis-demo), made once for the suite.
struct SimulatedRunFixture {
  TempDir dir;
  std::filesystem::path session = dir / "session";
  std::filesystem::path run = dir / "run";
  bool ok = false;
  SimulatedRunFixture() {
    const ProcessResult s = runCli({"simulate", "--preset", "trellis-demo", "--views", "5", "--seed", trainingSeed(),
                                    "--out", session.string(), "--quiet"});
    const ProcessResult r = runCli({"scan", "--session", session.string(), "--out", run.string(), "--quiet"});
    ok = s.exitCode == 0 && r.exitCode == 0;
    EXPECT_TRUE(ok) << s.err << r.err;
  }
};

const SimulatedRunFixture& fixture() {
  static const SimulatedRunFixture f;
  return f;
}

double iou(const std::vector<char>& a, const std::vector<char>& b) {
  std::size_t both = 0;
  std::size_t either = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    both += a[i] != 0 && b[i] != 0 ? 1 : 0;
    either += a[i] != 0 || b[i] != 0 ? 1 : 0;
  }
  return either > 0 ? static_cast<double>(both) / static_cast<double>(either) : 1.0;
}

std::vector<char> decoded(const annotation::RleMask& rle) {
  const std::vector<std::uint8_t> pixels = annotation::decodeMask(rle);
  return {pixels.begin(), pixels.end()};
}

/// The bounding box [x0, y0, x1, y1] of a row-major mask.
std::array<int, 4> boxOf(const std::vector<char>& mask, int width) {
  std::array<int, 4> b{1 << 30, 1 << 30, -1, -1};
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (mask[i] != 0) {
      const int u = static_cast<int>(i % static_cast<std::size_t>(width));
      const int v = static_cast<int>(i / static_cast<std::size_t>(width));
      b = {std::min(b[0], u), std::min(b[1], v), std::max(b[2], u), std::max(b[3], v)};
    }
  }
  return b;
}

TEST(TrainingData, PropagatedMasksMatchTheSimulatorsLabelImagesAndSpheres) {
  const auto& f = fixture();
  ASSERT_TRUE(f.ok);
  const core::ClassTable table = core::ClassTable::standard();
  // The labelled map: the map before the colour filter with the simulated truth on every point (a labeller's
  // labels of map_full.pcd; map.pcd lacks the apples the colour filter dropped, green ones mostly).
  const core::PointCloud map = annotation::runMap(f.run, "map_full.pcd");
  const auto truthLabels = annotation::simulatedGroundTruth(f.run, f.session / "scene_gt.json", table, "map_full.pcd");
  ASSERT_TRUE(truthLabels.has_value());
  const session::SessionReader session(f.session);
  ASSERT_TRUE(session.groundTruth().has_value());
  const auto& truth = *session.groundTruth();
  const auto start = std::chrono::steady_clock::now();
  const std::vector<annotation::CapturedView> views = annotation::runViews(f.run, f.session);
  const std::vector<annotation::InstanceShape> shapes = annotation::instanceShapes(map, *truthLabels, table);
  const annotation::LabelledSurface surface(map, *truthLabels, annotation::ViewMaskOptions{}.surfaceTolerance);
  std::vector<annotation::ViewMasks> masks;
  for (const auto& v : views) {
    masks.push_back(annotation::propagateToView(surface, shapes, v));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(masks.size(), 5U);
  std::vector<double> visibleIou;
  std::vector<double> amodalIou;
  std::vector<double> fractionError;
  int boxesWithin3 = 0;
  int notInTheMap = 0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const session::Frame frame = session.readFrame(static_cast<std::size_t>(views[i].index));
    ASSERT_TRUE(frame.labels.has_value());
    const int w = frame.labels->width;
    const int h = frame.labels->height;
    const core::Pose& camera = truth.truePoses.at(static_cast<std::size_t>(views[i].index));
    for (const auto& apple : truth.apples) {
      // The truth: the simulator's label image, and its sphere seen by the true camera (the simulated intrinsics are
      // the stated ones when the intrinsics error is off; here within its 0.8 % focal error).
      std::vector<char> visible(static_cast<std::size_t>(w) * h, 0);
      std::size_t visibleCount = 0;
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          if (frame.labels->at(u, v) == apple.id) {
            visible[static_cast<std::size_t>(v) * w + u] = 1;
            ++visibleCount;
          }
        }
      }
      const Eigen::Vector3d c = camera.rotation().transpose() * (apple.centre - camera.translation());
      if (c.z() <= apple.radius) {
        continue;
      }
      const double cosLimit = std::sqrt(1.0 - apple.radius * apple.radius / c.squaredNorm());
      std::vector<char> amodal(static_cast<std::size_t>(w) * h, 0);
      std::size_t amodalCount = 0;
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          if (views[i].intrinsics.ray(u, v).normalized().dot(c.normalized()) >= cosLimit) {
            amodal[static_cast<std::size_t>(v) * w + u] = 1;
            ++amodalCount;
          }
        }
      }
      if (amodalCount == 0 || visibleCount < 50 ||
          static_cast<double>(visibleCount) / static_cast<double>(amodalCount) < 0.25) {
        continue;  // the population: apples at least 25 % visible in this view
      }
      const auto found = std::find_if(masks[i].objects.begin(), masks[i].objects.end(),
                                      [&](const auto& o) { return o.instance == apple.id; });
      if (found == masks[i].objects.end()) {
        ++notInTheMap;  // nothing labelled of it (the colour filter dropped it from the map): IoU 0
        visibleIou.push_back(0.0);
        amodalIou.push_back(0.0);
        fractionError.push_back(1.0);
        continue;
      }
      const std::vector<char> predicted = decoded(found->visible);
      visibleIou.push_back(iou(predicted, visible));
      amodalIou.push_back(found->amodalPixels > 0 ? iou(decoded(found->amodal), amodal) : 0.0);
      fractionError.push_back(
          std::abs(found->visibleFraction() - static_cast<double>(visibleCount) / static_cast<double>(amodalCount)));
      const auto a = boxOf(predicted, w);
      const auto b = boxOf(visible, w);
      int worst = 0;
      for (int k = 0; k < 4; ++k) {
        worst = std::max(worst, std::abs(a[k] - b[k]));
      }
      boxesWithin3 += worst <= 3 ? 1 : 0;
    }
  }
  ASSERT_FALSE(visibleIou.empty()) << "no apple ≥ 25 % visible in any view";
  const auto mean = [](const std::vector<double>& x) {
    double s = 0.0;
    for (const double v : x) {
      s += v;
    }
    return s / static_cast<double>(x.size());
  };
  const auto minimum = [](const std::vector<double>& x) { return *std::min_element(x.begin(), x.end()); };
  std::vector<double> sortedError = fractionError;
  std::sort(sortedError.begin(), sortedError.end());
  std::cout << "[ measured ] seed " << trainingSeed() << ", " << visibleIou.size()
            << " apple views ≥ 25 % visible: visible IoU mean " << mean(visibleIou) << " (min " << minimum(visibleIou)
            << "), amodal IoU mean " << mean(amodalIou) << " (min " << minimum(amodalIou) << "), " << notInTheMap
            << " without a mask, boxes within 3 px " << boxesWithin3 << "/" << visibleIou.size()
            << ", visible fraction error median " << sortedError[sortedError.size() / 2] << " max "
            << sortedError.back() << "; propagation of 5 views " << seconds << " s\n";
  ASSERT_GE(visibleIou.size(), 10U) << "too few apples ≥ 25 % visible in the views to judge";
  EXPECT_GE(mean(visibleIou), 0.85);
  EXPECT_GE(mean(amodalIou), 0.85);
  EXPECT_LE(sortedError[sortedError.size() / 2], 0.05);
}

TEST(TrainingData, EveryFormatIsWrittenAndReadsBack) {
  const auto& f = fixture();
  ASSERT_TRUE(f.ok);
  const std::filesystem::path out = f.dir / "export";
  for (const std::string format : {"coco", "voc", "yolo", "masks"}) {
    const ProcessResult r =
        runCli({"export", "--run", f.run.string(), "--format", format, "--out", (out / format).string(), "--json"});
    ASSERT_EQ(r.exitCode, 0) << format << ": " << r.err;
  }
  // COCO: pomeseg's box reader, then an independent decoder of every RLE (the format's definition, in Python).
  const auto images = io::readCocoBoxes(out / "coco" / "annotations.json");
  ASSERT_EQ(images.size(), 5U);
  const nlohmann::json coco = io::readJsonFile(out / "coco" / "annotations.json");
  ASSERT_FALSE(coco["annotations"].empty());
  std::map<int, std::set<int>> viewsOfApple;
  std::map<int, std::string> intervalsOfApple;  // apples.json: what each apple's interval is
  int intervalsChecked = 0;
  // Kept in a variable: a range-for over a member of a temporary would dangle.
  const nlohmann::json runApples = io::readJsonFile(f.run / "apples.json");
  for (const auto& apple : runApples["apples"]) {
    intervalsOfApple[apple["id"].get<int>()] = apple.value("intervals", std::string("posterior"));
  }
  for (const auto& a : coco["annotations"]) {
    const auto counts = annotation::decompressCounts(a["segmentation"]["counts"].get<std::string>());
    ASSERT_TRUE(counts.has_value());
    annotation::RleMask rle{a["segmentation"]["size"][0].get<int>(), a["segmentation"]["size"][1].get<int>(), *counts};
    EXPECT_EQ(rle.area(), a["area"].get<std::uint64_t>());
    const auto box = rle.box();
    EXPECT_EQ(nlohmann::json(box), a["bbox"]);
    EXPECT_TRUE(a["attributes"].contains("visible_fraction"));
    EXPECT_TRUE(a["attributes"].contains("diameter_mm")) << "the run's apples carry their diameter";
    if (const auto it = intervalsOfApple.find(a["attributes"]["apple_id"].get<int>() - 1);
        it != intervalsOfApple.end()) {
      EXPECT_EQ(a["attributes"].value("intervals", std::string()), it->second) << "the interval says what it is";
      ++intervalsChecked;
    }
    viewsOfApple[a["attributes"]["apple_id"].get<int>()].insert(a["image_id"].get<int>());
  }
  EXPECT_TRUE(std::any_of(viewsOfApple.begin(), viewsOfApple.end(), [](const auto& e) { return e.second.size() > 1; }))
      << "the same apple id labels it in several views";
  EXPECT_GT(intervalsChecked, 0) << "no annotation matched an apple of apples.json";
  const ProcessResult check = runProcess(
      "/usr/bin/python3",
      {(testsSource() / "app" / "cli" / "coco_rle_check.py").string(), (out / "coco" / "annotations.json").string()});
  ASSERT_EQ(check.exitCode, 0) << check.out << check.err;
  std::cout << "[ measured ] independent COCO decoder: " << check.out;
  // VOC and YOLO: one file per view, parsed; boxes agree with COCO's.
  int vocBoxes = 0;
  int yoloLines = 0;
  for (const auto& image : images) {
    const std::string stem = std::filesystem::path(image.fileName).stem().string();
    const io::BoxAnnotation voc = io::readVocBoxes(out / "voc" / (stem + ".xml"));
    EXPECT_EQ(voc.boxes.size(), image.boxes.boxes.size()) << stem;
    vocBoxes += static_cast<int>(voc.boxes.size());
    std::ifstream yolo(out / "yolo" / (stem + ".txt"));
    int cls = -1;
    double cx = 0;
    double cy = 0;
    double bw = 0;
    double bh = 0;
    while (yolo >> cls >> cx >> cy >> bw >> bh) {
      EXPECT_EQ(cls, 0);
      EXPECT_GT(bw, 0.0);
      EXPECT_LE(cx + 0.5 * bw, 1.0 + 1e-6);
      ++yoloLines;
    }
    EXPECT_TRUE(std::filesystem::exists(out / "masks" / (stem + "_instance.png")));
    EXPECT_TRUE(std::filesystem::exists(out / "masks" / (stem + "_overlay.png"))) << "the review picture";
  }
  EXPECT_EQ(vocBoxes, static_cast<int>(coco["annotations"].size()));
  EXPECT_EQ(yoloLines, vocBoxes);
  EXPECT_EQ(io::readTextFile(out / "yolo" / "classes.txt"), "apple\n");
}

TEST(TrainingData, BadInputIsAClearError) {
  const auto& f = fixture();
  ASSERT_TRUE(f.ok);
  const TempDir dir;
  expectCliError({"export", "--run", f.run.string(), "--format", "coco", "--session", (dir / "nowhere").string(),
                  "--out", (dir / "x").string()},
                 {"nowhere"});
  // A run whose report names no session (an active scan that kept no frames).
  const ProcessResult active = runCli({"scan", "--preset", "trellis-demo", "--views", "2", "--sweeps", "20", "--out",
                                       (dir / "active").string(), "--quiet"});
  ASSERT_EQ(active.exitCode, 0) << active.err;
  expectCliError({"export", "--run", (dir / "active").string(), "--format", "yolo", "--out", (dir / "y").string()},
                 {"--session"});
  // Labels that do not fit the run's map.
  std::ofstream(dir / "short.label", std::ios::binary).write("\1\0\0\0", 4);
  expectCliError({"export", "--run", f.run.string(), "--format", "masks", "--labels", (dir / "short.label").string(),
                  "--out", (dir / "m").string()},
                 {"short.label"});
}

}  // namespace
}  // namespace pomeseg::test
