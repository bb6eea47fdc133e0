// pomeseg-cli color-model: learns a fruit colour model from labels (images with boxes or masks, labelled clouds),
// shows what a model holds, and measures what models and presets keep of labelled fruit, leaves and the rest —
// including the held-out check "train on one date, test on the others" (docs/perception.md, "Colour models").
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/stderr_progress.h"
#include "engine/core/error.h"
#include "engine/core/point_labels.h"
#include "engine/eval/color_statistics.h"
#include "engine/io/box_annotations.h"
#include "engine/io/image_io.h"
#include "engine/io/label_files.h"
#include "engine/perception/color_samples.h"
#include "engine/perception/learned_color_model.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <set>

namespace pomeseg::cli {
namespace {

namespace fs = std::filesystem;

struct ImageSourceOptions {
  std::vector<std::string> images;      ///< folders or annotation files
  std::vector<std::string> extraBoxes;  ///< folders mirroring `images` with more boxes (e.g. leaf labels)
  std::vector<std::string> fruitClasses{"apple_manual_annot"};
  std::string leafClass = "leaf_manual_annot";
  double shrink = 0.8;
  int stride = 4;
};

struct TrainOptions {
  ImageSourceOptions source;
  std::vector<std::string> masks;   ///< IMAGE:MASK pairs
  std::vector<std::string> clouds;  ///< labelled PCD / PLY
  std::string classes;              ///< class table JSON for the clouds
  std::string fruitClassName = "apple";
  std::string space = "ab";
  perception::ColorModelTrainOptions train;
  std::string out;
  bool quiet = false;
};

struct EvaluateOptions {
  ImageSourceOptions source;
  std::vector<std::string> models;
  std::vector<std::string> presets;
  bool crossGroup = false;  ///< train a model per group (the image's folder, e.g. a date) and test on the others
  std::string space = "ab";
  perception::ColorModelTrainOptions train;
  bool json = false;
  bool quiet = false;
};

/// One labelled image: its group (the image's folder name), fruit boxes, leaf boxes and every box.
struct LabelledImage {
  io::AnnotatedImage source;  ///< the image, its annotation file and the size that file states
  std::string group;
  std::vector<perception::PixelBox> fruit;
  std::vector<perception::PixelBox> leaves;
  std::vector<perception::PixelBox> all;  ///< every box of the dataset's own annotation (not the extra ones)
};

perception::PixelBox pixelBox(const io::ImageBox& b) {
  return {b.x0, b.y0, b.x1, b.y1};
}

/// The Supervisely boxes in an `extraRoots` folder for `annotation`: the file at the same path relative to the extra
/// folder as `annotation` is to `root`; when `root` is a file (or nothing is there), the deepest tail of
/// `annotation`'s path that exists under an extra folder (so `--images .../2022_09_21/P2.json` finds
/// `leaves/1_0m/LOW/2022_09_21/P2.json`).
std::optional<io::BoxAnnotation> extraBoxesFor(const fs::path& root, const fs::path& annotation,
                                               const std::vector<std::string>& extraRoots) {
  std::vector<fs::path> tails;
  if (fs::is_directory(root)) {
    tails.push_back(annotation.lexically_relative(root));
  }
  std::vector<fs::path> parts(annotation.begin(), annotation.end());
  for (std::size_t first = 0; first < parts.size(); ++first) {  // longest tail first
    fs::path tail;
    for (std::size_t k = first; k < parts.size(); ++k) {
      tail /= parts[k];
    }
    if (tail.is_relative()) {
      tails.push_back(tail);
    }
  }
  for (const auto& tail : tails) {
    for (const auto& extra : extraRoots) {
      const fs::path candidate = fs::path(extra) / tail;
      if (fs::is_regular_file(candidate)) {
        return io::readSuperviselyBoxes(candidate);
      }
    }
  }
  return std::nullopt;
}

std::vector<LabelledImage> labelledImages(const ImageSourceOptions& o) {
  std::vector<LabelledImage> out;
  for (const auto& extra : o.extraBoxes) {
    if (!fs::is_directory(extra)) {
      throw core::InputError(extra, "no such folder (--extra-boxes takes folders laid out like --images)");
    }
  }
  const std::set<std::string> fruitClasses(o.fruitClasses.begin(), o.fruitClasses.end());
  for (const auto& root : o.images) {
    std::vector<std::string> skipped;
    const auto found = io::findAnnotatedImages(root, &skipped);
    for (const auto& s : skipped) {
      std::fprintf(stderr, "pomeseg-cli color-model: skipped %s\n", s.c_str());
    }
    if (found.empty()) {
      throw core::InputError(root, "no annotated image in it (Supervisely X.json beside X.png, VOC X.xml, COCO)");
    }
    for (const auto& a : found) {
      LabelledImage li;
      li.source = a;
      li.group = a.image.parent_path().filename().string();
      for (const auto& b : a.boxes.boxes) {
        li.all.push_back(pixelBox(b));
        if (fruitClasses.count(b.label) > 0) {
          li.fruit.push_back(pixelBox(b));
        } else if (b.label == o.leafClass) {
          li.leaves.push_back(pixelBox(b));
        }
      }
      if (const auto extra = extraBoxesFor(root, a.annotation, o.extraBoxes)) {
        if (extra->width != a.boxes.width || extra->height != a.boxes.height) {
          throw core::InputError(a.annotation.string(), "its extra boxes are for another image size");
        }
        for (const auto& b : extra->boxes) {
          (b.label == o.leafClass ? li.leaves : li.fruit).push_back(pixelBox(b));
        }
      }
      out.push_back(std::move(li));
    }
  }
  return out;
}

perception::ColorSpace parseSpace(const std::string& name) {
  if (name == "lab") {
    return perception::ColorSpace::Lab;
  }
  if (name == "ab") {
    return perception::ColorSpace::Ab;
  }
  throw core::InputError("--space", "'" + name + "' is not lab or ab");
}

/// Fruit inside the (shrunk ellipses of the) fruit boxes, background outside every box.
perception::ColorSamples samplesFromImages(const std::vector<LabelledImage>& images, const ImageSourceOptions& o,
                                           StderrProgress& progress) {
  perception::ColorSamples all;
  std::size_t done = 0;
  for (const auto& li : images) {
    progress.write(static_cast<double>(done++) / static_cast<double>(images.size()),
                   li.source.image.filename().string());
    const core::ImageRgb8 image = io::readAnnotatedImage(li.source);
    auto s = perception::samplesFromBoxes(image, li.fruit, li.all, o.shrink, o.stride);
    s.sources.push_back(li.source.image.string());
    all.merge(s);
  }
  return all;
}

perception::ColorSamples samplesFromMasks(const std::vector<std::string>& pairs, int stride) {
  perception::ColorSamples all;
  for (const auto& pair : pairs) {
    const auto colon = pair.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == pair.size()) {
      throw core::InputError(pair, "--mask takes IMAGE:MASK");
    }
    const std::string imagePath = pair.substr(0, colon);
    const std::string maskPath = pair.substr(colon + 1);
    const core::ImageRgb8 image = io::readColorImage(imagePath);
    const core::ImageRgb8 mask = io::readColorImage(maskPath);
    try {
      auto s = perception::samplesFromMask(image, mask, stride);
      s.sources.push_back(imagePath);
      all.merge(s);
    } catch (const core::InputError& e) {
      throw core::InputError(maskPath, e.reason());
    }
  }
  return all;
}

perception::ColorSamples samplesFromClouds(const TrainOptions& o) {
  const core::ClassTable table = o.classes.empty() ? core::ClassTable::standard() : io::readClassTable(o.classes);
  const auto fruit = std::find_if(table.entries.begin(), table.entries.end(),
                                  [&](const auto& e) { return e.name == o.fruitClassName; });
  if (fruit == table.entries.end()) {
    throw core::InputError(o.classes.empty() ? "the standard class table" : o.classes,
                           "has no class '" + o.fruitClassName + "' (--fruit-class)");
  }
  perception::ColorSamples all;
  for (const auto& path : o.clouds) {
    const io::LabelledCloud lc = io::readLabelledCloud(path, table);
    if (!lc.hadLabels) {
      throw core::InputError(path, "has no label field (label / class) to learn from");
    }
    try {
      auto s = perception::samplesFromLabelledCloud(lc.cloud, lc.labels, fruit->id);
      s.sources.push_back(path);
      all.merge(s);
    } catch (const core::InputError& e) {
      throw core::InputError(path, e.reason());
    }
  }
  return all;
}

int runTrain(const TrainOptions& o) {
  if (o.source.images.empty() && o.masks.empty() && o.clouds.empty()) {
    throw core::InputError("color-model train", "give labelled images (--images), masks (--mask) or clouds (--clouds)");
  }
  StderrProgress progress("color-model train", !o.quiet);
  perception::ColorSamples samples;
  if (!o.source.images.empty()) {
    samples.merge(samplesFromImages(labelledImages(o.source), o.source, progress));
  }
  samples.merge(samplesFromMasks(o.masks, o.source.stride));
  if (!o.clouds.empty()) {
    samples.merge(samplesFromClouds(o));
  }
  perception::ColorModelTrainOptions train = o.train;
  train.space = parseSpace(o.space);
  core::Progress handle(progress, "train");
  const auto model = perception::LearnedColorModel::train(samples, train, handle);
  model.write(o.out);
  if (!o.quiet) {
    std::printf("colour model %s: %zu fruit and %zu background colours from %zu source(s); %d + %d Gaussians in %s\n",
                o.out.c_str(), samples.fruit.size(), samples.background.size(), samples.sources.size(),
                model.fruitComponents(), model.backgroundComponents(), perception::colorSpaceName(model.space()));
  }
  return 0;
}

/// Pixels of one image: whole fruit boxes, leaf boxes, every `stride`-th pixel outside every box.
void addScoredPixels(const core::ImageRgb8& image, const LabelledImage& li, int stride, eval::ColorPopulation& fruit,
                     eval::ColorPopulation& leaves, eval::ColorPopulation& rest) {
  const auto addRect = [&](const perception::PixelBox& b, eval::ColorPopulation& into) {
    for (int v = std::max(0, b[1]); v <= std::min(image.height - 1, b[3]); ++v) {
      for (int u = std::max(0, b[0]); u <= std::min(image.width - 1, b[2]); ++u) {
        into.add(image.at(u, v, 0), image.at(u, v, 1), image.at(u, v, 2));
      }
    }
  };
  for (const auto& b : li.fruit) {
    addRect(b, fruit);
  }
  for (const auto& b : li.leaves) {
    addRect(b, leaves);
  }
  std::vector<perception::PixelBox> everything = li.all;
  everything.insert(everything.end(), li.leaves.begin(), li.leaves.end());
  perception::forEachBoxedPixel(
      image, {}, everything, 1.0, stride, [](int, int) {},
      [&](int u, int v) { rest.add(image.at(u, v, 0), image.at(u, v, 1), image.at(u, v, 2)); });
}

using NamedFilters = std::vector<std::pair<std::string, perception::ColorFilterOptions>>;

perception::ColorFilterOptions learnedFilter(const perception::LearnedColorModel& model) {
  perception::ColorFilterOptions f;
  f.learned = std::make_shared<const perception::LearnedColorModel>(model);
  return f;
}

struct GroupScore {
  std::string group;
  eval::ColorPopulation fruit;
  eval::ColorPopulation leaves;
  eval::ColorPopulation rest;
};

int runEvaluate(const EvaluateOptions& o) {
  StderrProgress progress("color-model evaluate", !o.quiet && !o.json);
  const std::vector<LabelledImage> images = labelledImages(o.source);
  NamedFilters filters;
  for (const auto& name : o.presets.empty() ? perception::colorFilterPresetNames() : o.presets) {
    const auto preset = perception::colorFilterPreset(name);
    if (!preset) {
      throw core::InputError("--presets", "'" + name + "' is not a preset");
    }
    filters.emplace_back("preset " + name, *preset);
  }
  for (const auto& path : o.models) {
    filters.emplace_back("model " + fs::path(path).filename().string(),
                         learnedFilter(perception::LearnedColorModel::read(path)));
  }
  std::vector<std::string> groups;
  for (const auto& li : images) {
    if (std::find(groups.begin(), groups.end(), li.group) == groups.end()) {
      groups.push_back(li.group);
    }
  }
  // Cross-group: a model per group, trained on that group's images only; it is scored on the other groups.
  std::map<std::string, std::string> trainedOn;  // filter name → the group it must not be scored on
  if (o.crossGroup) {
    if (groups.size() < 2) {
      throw core::InputError("--cross-group", "needs images in at least two folders (e.g. two dates)");
    }
    perception::ColorModelTrainOptions train = o.train;
    train.space = parseSpace(o.space);
    for (const auto& g : groups) {
      std::vector<LabelledImage> subset;
      std::copy_if(images.begin(), images.end(), std::back_inserter(subset),
                   [&](const auto& li) { return li.group == g; });
      const auto samples = samplesFromImages(subset, o.source, progress);
      const std::string name = "trained on " + g;
      filters.emplace_back(name, learnedFilter(perception::LearnedColorModel::train(samples, train)));
      trainedOn[name] = g;
    }
  }
  std::vector<GroupScore> scores;
  std::size_t done = 0;
  for (const auto& g : groups) {
    GroupScore score{g, {"fruit boxes " + g, filters}, {"leaf boxes " + g, filters}, {"outside boxes " + g, filters}};
    for (const auto& li : images) {
      if (li.group != g) {
        continue;
      }
      progress.write(static_cast<double>(done++) / static_cast<double>(images.size()),
                     "scoring " + li.source.image.string());
      addScoredPixels(io::readAnnotatedImage(li.source), li, o.source.stride, score.fruit, score.leaves, score.rest);
    }
    scores.push_back(std::move(score));
  }
  progress.write(1.0, "done");
  // Every filter on every group, except a model on the group it was trained on; then all such groups pooled.
  struct Row {
    std::string filter, tested;
    std::size_t fruitPx = 0, leafPx = 0, restPx = 0;
    double fruit = 0, leaf = 0, rest = 0;
  };
  std::vector<Row> rows;
  const auto share = [](double kept, std::size_t n) { return n > 0 ? kept / static_cast<double>(n) : std::nan(""); };
  for (std::size_t f = 0; f < filters.size(); ++f) {
    const std::string& name = filters[f].first;
    const auto held = trainedOn.find(name);
    Row pooled{name, "all other groups"};
    double fruitKept = 0, leafKept = 0, restKept = 0;
    int tested = 0;
    for (const auto& s : scores) {
      if (held != trainedOn.end() && held->second == s.group) {
        continue;
      }
      const auto kept = [&](const eval::ColorPopulation& p) {
        return p.count() > 0 ? p.keptShare(f) * static_cast<double>(p.count()) : 0.0;
      };
      rows.push_back({name, s.group, s.fruit.count(), s.leaves.count(), s.rest.count(), s.fruit.keptShare(f),
                      s.leaves.keptShare(f), s.rest.keptShare(f)});
      fruitKept += kept(s.fruit);
      leafKept += kept(s.leaves);
      restKept += kept(s.rest);
      pooled.fruitPx += s.fruit.count();
      pooled.leafPx += s.leaves.count();
      pooled.restPx += s.rest.count();
      ++tested;
    }
    if (tested > 1) {
      pooled.tested = held != trainedOn.end() ? "every other group" : "all groups";
      pooled.fruit = share(fruitKept, pooled.fruitPx);
      pooled.leaf = share(leafKept, pooled.leafPx);
      pooled.rest = share(restKept, pooled.restPx);
      rows.push_back(pooled);
    }
  }
  if (o.json) {
    for (const auto& r : rows) {
      const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
      printJsonLine({{"filter", r.filter},
                     {"tested_on", r.tested},
                     {"fruit_box_pixels", r.fruitPx},
                     {"fruit_box_kept", num(r.fruit)},
                     {"leaf_pixels", r.leafPx},
                     {"leaf_kept", num(r.leaf)},
                     {"outside_pixels", r.restPx},
                     {"outside_kept", num(r.rest)}});
    }
    return 0;
  }
  std::printf("%-28s %-20s %12s %9s %11s %9s %11s %9s\n", "filter", "tested on", "fruit-box px", "kept", "leaf px",
              "kept", "outside px", "kept");
  for (const auto& r : rows) {
    std::printf("%-28s %-20s %12zu %9.3f %11zu %9.3f %11zu %9.3f\n", r.filter.c_str(), r.tested.c_str(), r.fruitPx,
                r.fruit, r.leafPx, r.leaf, r.restPx, r.rest);
  }
  return 0;
}

int runInfo(const std::string& path, bool json) {
  const auto model = perception::LearnedColorModel::read(path);
  const auto& r = model.record();
  if (json) {
    printJsonLine({{"file", path},
                   {"color_space", perception::colorSpaceName(model.space())},
                   {"threshold", model.threshold()},
                   {"fruit_components", model.fruitComponents()},
                   {"background_components", model.backgroundComponents()},
                   {"fruit_samples", r.fruitSamples},
                   {"background_samples", r.backgroundSamples},
                   {"created", r.created},
                   {"sources", r.sources}});
    return 0;
  }
  std::printf("%s: colour model, %s, threshold %.3g (log-likelihood ratio)\n", path.c_str(),
              perception::colorSpaceName(model.space()), model.threshold());
  std::printf(
      "  %d fruit and %d background Gaussians, trained %s on %zu fruit / %zu background colours from %zu "
      "source(s)\n",
      model.fruitComponents(), model.backgroundComponents(), r.created.c_str(), r.fruitSamples, r.backgroundSamples,
      r.sources.size());
  for (const auto& s : r.sources) {
    std::printf("    %s\n", s.c_str());
  }
  return 0;
}

void addImageSourceOptions(CLI::App& cmd, ImageSourceOptions& o) {
  cmd.add_option("--images", o.images,
                 "Labelled images: folders (searched recursively) or annotation files — Supervisely X.json beside "
                 "X.png, Pascal VOC X.xml, COCO JSON; grouped by each image's folder");
  cmd.add_option("--extra-boxes", o.extraBoxes,
                 "Folders laid out like --images with more Supervisely boxes for the same images (e.g. leaves "
                 "labelled later); boxes of --leaf-class are leaves, others fruit");
  cmd.add_option("--fruit-box-class", o.fruitClasses, "Box classes that mark fruit")->capture_default_str();
  cmd.add_option("--leaf-class", o.leafClass, "The box class that marks leaves")->capture_default_str();
  cmd.add_option("--shrink", o.shrink, "Training fruit pixels: the ellipse inscribed in each box, axes scaled by this")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 1.0));
  cmd.add_option("--stride", o.stride, "Pixels outside every box (and of masks): every N-th in x and y")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
}

void addTrainingOptions(CLI::App& cmd, std::string& space, perception::ColorModelTrainOptions& t) {
  cmd.add_option("--space", space,
                 "Colour space of the mixtures: ab (CIE a*b* chroma; lightness, which follows exposure and shade, left "
                 "out) or lab")
      ->capture_default_str()
      ->check(CLI::IsMember({"lab", "ab"}));
  cmd.add_option("--components", t.fruitComponents, "Gaussians of the fruit mixture")
      ->capture_default_str()
      ->check(CLI::Range(1, 32));
  cmd.add_option("--background-components", t.backgroundComponents, "Gaussians of the background mixture")
      ->capture_default_str()
      ->check(CLI::Range(1, 32));
  cmd.add_option("--max-samples", t.maxSamplesPerClass, "Colours per class fitted (a random subset)")
      ->capture_default_str()
      ->check(CLI::Range(100, 10000000));
  cmd.add_option("--threshold", t.threshold,
                 "Keep a colour when log p(fruit) − log p(background) exceeds this (0: equal priors; higher keeps "
                 "fewer)")
      ->capture_default_str()
      ->check(CLI::Range(-50.0, 50.0));
  cmd.add_option("--seed", t.seed, "Subsampling and EM initialisation")->capture_default_str();
}

}  // namespace

void addColorModelCommand(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("color-model", "Colour models learned from labels: train, evaluate, info");
  cmd->require_subcommand(1);

  auto t = std::make_shared<TrainOptions>();
  auto* train = cmd->add_subcommand("train", "Learn a fruit colour model from labelled images, masks or clouds");
  addImageSourceOptions(*train, t->source);
  train->add_option("--mask", t->masks, "IMAGE:MASK pairs: fruit where the mask is non-zero, background elsewhere");
  train->add_option("--clouds", t->clouds, "Labelled PCD / PLY clouds (the annotation tool's exports)");
  train->add_option("--classes", t->classes, "Class table JSON of the clouds (default: the standard table)");
  train->add_option("--fruit-class", t->fruitClassName, "The clouds' fruit class name")->capture_default_str();
  addTrainingOptions(*train, t->space, t->train);
  train->add_option("--out", t->out, "Model file to write (.yml, .xml or .json)")->required();
  train->add_flag("--quiet", t->quiet, "No progress or summary");
  train->callback([t, &action] { action = [t] { return runTrain(*t); }; });

  auto e = std::make_shared<EvaluateOptions>();
  auto* evaluate = cmd->add_subcommand(
      "evaluate",
      "Share of fruit-box, leaf-box and other pixels kept by presets and models, per image folder (e.g. date)");
  addImageSourceOptions(*evaluate, e->source);
  evaluate->get_option("--images")->required();
  evaluate->add_option("--models", e->models, "Model files to score");
  evaluate->add_option("--presets", e->presets, "Presets to score (default: all)");
  evaluate->add_flag("--cross-group", e->crossGroup,
                     "Also train a model on each folder's images and score it on the other folders only");
  addTrainingOptions(*evaluate, e->space, e->train);
  evaluate->add_flag("--json", e->json, "One JSON line per row");
  evaluate->add_flag("--quiet", e->quiet, "No progress on stderr");
  evaluate->callback([e, &action] { action = [e] { return runEvaluate(*e); }; });

  auto infoPath = std::make_shared<std::string>();
  auto infoJson = std::make_shared<bool>(false);
  auto* info = cmd->add_subcommand("info", "What a colour model file holds");
  info->add_option("model", *infoPath, "Model file")->required();
  info->add_flag("--json", *infoJson, "As one JSON line");
  info->callback(
      [infoPath, infoJson, &action] { action = [infoPath, infoJson] { return runInfo(*infoPath, *infoJson); }; });
}

}  // namespace pomeseg::cli
