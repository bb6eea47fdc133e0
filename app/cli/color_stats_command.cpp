// pomeseg-cli color-stats: HSV statistics of apple skin and of the rest, on real images with boxes and on simulated
// frames with their labels, side by side, and the share of each that the colour filter presets keep. It is how the
// simulator's colours are calibrated against real orchards (docs/simulator.md, "Colours").
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/scene_options.h"
#include "app/cli/seed_range.h"
#include "app/cli/stderr_progress.h"
#include "engine/core/error.h"
#include "engine/eval/color_statistics.h"
#include "engine/eval/plot.h"
#include "engine/io/box_annotations.h"
#include "engine/io/data_paths.h"
#include "engine/simrig/first_snapshot.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>

namespace pomeseg::cli {
namespace {

struct ColorStatsOptions {
  std::vector<std::string> images;
  std::string boxClass = "apple_manual_annot";
  std::vector<std::string> presets;
  std::vector<std::string> scenes;
  std::string seeds = "1..3";
  int views = 3;
  double shrink = 0.8;
  int stride = 4;
  std::string plots;
  bool json = false;
  bool quiet = false;
};

using Populations = std::vector<eval::ColorPopulation>;

eval::ColorPopulation& population(Populations& all, const std::string& name) {
  const auto it = std::find_if(all.begin(), all.end(), [&](const auto& p) { return p.name() == name; });
  if (it != all.end()) {
    return *it;
  }
  return all.emplace_back(name, eval::presetColorFilters());
}

/// Real images: apple skin inside the boxes of `boxClass`, and the rest outside every box, grouped by the image's
/// folder (e.g. the date of an orchard survey).
void addRealImages(const ColorStatsOptions& o, Populations& out, StderrProgress& progress) {
  for (const auto& folder : o.images) {
    if (!std::filesystem::is_directory(folder)) {
      throw core::InputError(folder, "no such folder (--images takes folders of images with Supervisely boxes)");
    }
    const std::vector<io::AnnotatedImage> annotated = io::findAnnotatedImages(folder);
    if (annotated.empty()) {
      throw core::InputError(folder, "no image with a Supervisely annotation (X.json beside X.png) in it");
    }
    std::size_t done = 0;
    for (const auto& a : annotated) {
      progress.write(static_cast<double>(done++) / static_cast<double>(annotated.size()),
                     a.annotation.filename().string());
      const io::BoxAnnotation& boxes = a.boxes;
      const core::ImageRgb8 image = io::readAnnotatedImage(a);
      std::vector<std::array<int, 4>> apples;
      std::vector<std::array<int, 4>> all;
      for (const auto& b : boxes.boxes) {
        all.push_back({b.x0, b.y0, b.x1, b.y1});
        if (b.label == o.boxClass) {
          apples.push_back({b.x0, b.y0, b.x1, b.y1});
        }
      }
      const std::string group = a.image.parent_path().filename().string();
      eval::ColorPopulation inside("real apples " + group, eval::presetColorFilters());
      eval::ColorPopulation outside("real outside boxes " + group, eval::presetColorFilters());
      eval::addBoxedPixels(image, apples, all, o.shrink, o.stride, inside, outside);
      population(out, inside.name()).merge(inside);
      population(out, outside.name()).merge(outside);
    }
  }
}

const char* appleKind(sim::Pattern p) {
  switch (p) {
    case sim::Pattern::RedApple:
      return "red";
    case sim::Pattern::BicolourApple:
      return "bicolour";
    default:
      return "green";
  }
}

/// Simulated frames: every pixel by its ground-truth label (apples by colour kind, leaves, everything else).
void addSimulatedFrames(const ColorStatsOptions& o, const std::vector<std::string>& scenes, Populations& out,
                        StderrProgress& progress) {
  const std::vector<std::uint64_t> seeds = parseSeeds(o.seeds);
  const auto datasets = io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR);
  std::size_t done = 0;
  for (const auto& scene : scenes) {
    const sim::SceneSpec spec = sim::loadScene(scene, datasets);
    const std::string label = sim::sceneLabel(scene);
    for (const std::uint64_t seed : seeds) {
      progress.write(static_cast<double>(done++) / static_cast<double>(scenes.size() * seeds.size()),
                     label + " seed " + std::to_string(seed));
      sim::SimulationOptions options;
      options.views = o.views;
      options.seed = seed;
      const sim::SimulatedSession session = simrig::simulateAimedSession(spec, options);
      // The populations of this scene, found once (not per pixel): all apples, each kind, leaves, the rest.
      const auto filters = eval::presetColorFilters();
      eval::ColorPopulation apples("sim apples " + label, filters);
      std::map<sim::Pattern, eval::ColorPopulation> kinds;
      for (const sim::Pattern p : {sim::Pattern::RedApple, sim::Pattern::BicolourApple, sim::Pattern::GreenApple}) {
        kinds.emplace(p, eval::ColorPopulation(std::string("sim ") + appleKind(p) + " apples " + label, filters));
      }
      eval::ColorPopulation leaves("sim leaves " + label, filters);
      eval::ColorPopulation rest("sim everything else " + label, filters);
      for (const auto& view : session.views) {
        const auto& f = view.frame;
        for (int v = 0; v < f.labels.height; v += 2) {
          for (int u = 0; u < f.labels.width; u += 2) {
            const sim::SceneObject* object = session.scene->objectByInstance(f.labels.at(u, v));
            const std::uint8_t r = f.color.at(u, v, 0);
            const std::uint8_t g = f.color.at(u, v, 1);
            const std::uint8_t b = f.color.at(u, v, 2);
            if (object != nullptr && object->cls == sim::ObjectClass::Apple) {
              apples.add(r, g, b);
              const auto kind = kinds.find(object->material.pattern);
              (kind != kinds.end() ? kind->second : kinds.at(sim::Pattern::GreenApple)).add(r, g, b);
            } else if (object != nullptr && object->cls == sim::ObjectClass::Leaf) {
              leaves.add(r, g, b);
            } else {
              rest.add(r, g, b);
            }
          }
        }
      }
      for (const eval::ColorPopulation* p :
           {&leaves, &rest, &apples, &kinds.at(sim::Pattern::RedApple), &kinds.at(sim::Pattern::BicolourApple),
            &kinds.at(sim::Pattern::GreenApple)}) {
        if (p->count() > 0) {
          population(out, p->name()).merge(*p);
        }
      }
    }
  }
}

nlohmann::json populationJson(const eval::ColorPopulation& p) {
  nlohmann::json kept = nlohmann::json::object();
  for (std::size_t f = 0; f < p.filters().size(); ++f) {
    kept[p.filters()[f].first] = p.keptShare(f);
  }
  nlohmann::json j{{"population", p.name()}, {"pixels", p.count()}, {"kept_by_filter", kept}};
  const char* channels[] = {"hue_deg", "saturation", "value"};
  for (int c = 0; c < 3; ++c) {
    j[channels[c]] = {{"p10", p.quantile(c, 0.1)},
                      {"median", p.quantile(c, 0.5)},
                      {"p90", p.quantile(c, 0.9)},
                      {"histogram", p.histogram(c)}};
  }
  return j;
}

void printTable(const Populations& all) {
  std::printf("%-34s %9s  %-17s %-16s %-16s  kept by filter:", "population", "pixels", "hue deg p10/50/90",
              "sat p10/50/90", "val p10/50/90");
  for (const auto& [name, _] : eval::presetColorFilters()) {
    std::printf(" %8s", name.c_str());
  }
  std::printf("\n");
  for (const auto& p : all) {
    std::printf("%-34s %9zu  %5.0f %5.0f %5.0f  %4.2f %4.2f %4.2f   %4.2f %4.2f %4.2f  %15s", p.name().c_str(),
                p.count(), p.quantile(0, 0.1), p.quantile(0, 0.5), p.quantile(0, 0.9), p.quantile(1, 0.1),
                p.quantile(1, 0.5), p.quantile(1, 0.9), p.quantile(2, 0.1), p.quantile(2, 0.5), p.quantile(2, 0.9), "");
    for (std::size_t f = 0; f < p.filters().size(); ++f) {
      std::printf(" %8.3f", p.keptShare(f));
    }
    std::printf("\n");
  }
}

/// A population's name short enough for a plot legend: "outside boxes" / "everything else" become "rest", and the
/// "real " / "sim " prefix and a single scene's name (`dropSuffix`) go.
std::string legendName(std::string name, const std::string& dropSuffix) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"outside boxes", "rest"},
                                 {"everything else", "rest"},
                                 {"real ", ""},
                                 {"sim ", ""}}) {
    if (const auto at = name.find(from); at != std::string::npos) {
      name.replace(at, from.size(), to);
    }
  }
  if (!dropSuffix.empty() && name.size() > dropSuffix.size() &&
      name.compare(name.size() - dropSuffix.size(), dropSuffix.size(), dropSuffix) == 0) {
    name.erase(name.size() - dropSuffix.size() - 1);
  }
  return name;
}

void writePlots(const std::filesystem::path& dir, const Populations& all, const std::string& dropSuffix) {
  std::filesystem::create_directories(dir);
  const char* files[] = {"hue.png", "saturation.png", "value.png"};
  const char* axes[] = {"hue (degrees, reds either side of 0)", "saturation", "value"};
  for (int c = 0; c < 3; ++c) {
    std::vector<eval::PlotSeries> series;
    for (const auto& p : all) {
      eval::PlotSeries s{legendName(p.name(), dropSuffix), {}, p.histogram(c)};
      const double half = c == 0 ? 5.0 : 0.5 / eval::ColorPopulation::kBins;
      for (std::size_t i = 0; i < s.y.size(); ++i) {
        s.x.push_back(eval::ColorPopulation::binLow(c, static_cast<int>(i)) + half);
      }
      series.push_back(std::move(s));
    }
    eval::writeLineChart(dir / files[c], series, std::string("HSV ") + axes[c] + " of each population", axes[c],
                         "share of pixels");
  }
}

}  // namespace

void addColorStatsCommand(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<ColorStatsOptions>();
  auto* cmd = app.add_subcommand(
      "color-stats",
      "HSV statistics of apple skin and of the rest: real images with boxes beside simulated frames, and what each "
      "colour filter preset keeps");
  cmd->add_option("--images", o->images,
                  "Folders of colour images with Supervisely box files (X.json beside X.png), searched recursively; "
                  "grouped by the image's folder");
  cmd->add_option("--box-class", o->boxClass, "The box class that marks apples")->capture_default_str();
  auto* presets = cmd->add_option("--presets", o->presets, "Simulated scene presets to render beside the images");
  addScenesOption(*cmd, o->scenes);
  cmd->add_option("--seeds", o->seeds, "Simulated scene seeds A..B (keep to the tuning split, 1-999, to calibrate)")
      ->capture_default_str();
  cmd->add_option("--views", o->views, "Views per simulated scan")->capture_default_str()->check(CLI::Range(1, 20));
  cmd->add_option("--shrink", o->shrink, "Apple pixels: the ellipse inscribed in each box, its axes scaled by this")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 1.0));
  cmd->add_option("--stride", o->stride, "Pixels outside the boxes: every N-th in x and y")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->add_option("--plots", o->plots, "Folder for hue / saturation / value histogram plots (PNG)");
  cmd->add_flag("--json", o->json, "One JSON line per population (with its histograms)");
  cmd->add_flag("--quiet", o->quiet, "No progress on stderr");
  cmd->callback([o, presets, &action] {
    action = [o, presets] {
      const std::vector<std::string> scenes =
          o->images.empty() || presets->count() > 0 || !o->scenes.empty()
              ? scenesToRun(o->presets.empty() ? std::vector<std::string>{"trellis-demo"} : o->presets, *presets,
                            o->scenes)
              : std::vector<std::string>{};
      Populations all;
      {
        StderrProgress progress("color-stats", !o->quiet && !o->json);
        addRealImages(*o, all, progress);
        addSimulatedFrames(*o, scenes, all, progress);
      }
      if (o->json) {
        for (const auto& p : all) {
          printJsonLine(populationJson(p));
        }
      } else {
        printTable(all);
      }
      if (!o->plots.empty()) {
        writePlots(o->plots, all, scenes.size() == 1 ? sim::sceneLabel(scenes.front()) : std::string());
      }
      return 0;
    };
  });
}

}  // namespace pomeseg::cli
