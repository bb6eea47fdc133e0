// pomeseg-cli bench quality: segmentation quality over many scenes, DP-GPIS against the baseline on the same maps,
// every figure as a mean with its 95 % confidence interval. Seeds 1-999 are the tuning split (thresholds may be
// chosen on them); 1000 and above the test split, which is only ever reported (docs/segmentation.md).
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/detection_json.h"
#include "app/cli/quality_run.h"
#include "app/cli/realism_option.h"
#include "app/cli/scene_options.h"
#include "app/cli/seed_range.h"
#include "app/cli/stderr_progress.h"
#include "engine/core/camera_profile.h"
#include "engine/core/error.h"
#include "engine/eval/summary_statistics.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <memory>

namespace pomeseg::cli {
namespace {

struct QualityBenchOptions {
  std::vector<std::string> presets{"trellis-demo", "trellis-dense", "trellis-deep"};
  std::vector<std::string> scenes;
  std::string seeds = "1000..1019";
  int views = 5;
  std::string selection = "farthest";
  std::string cameraProfile;
  std::vector<double> standoff{1.2, 1.6};
  int sweeps = 0;
  int chains = 0;
  std::string ideal;
  std::string config;
  bool json = false;
};

/// Every per-scene figure of one method, gathered for the summary.
struct Figures {
  std::map<std::string, std::vector<double>> values;
  void add(const std::string& name, double v) { values[name].push_back(v); }
  /// Credible-interval coverage over every matched apple of every scene, per visibility bin ("all" for the lot).
  struct Coverage {
    int apples = 0;
    int radius90 = 0;
    int radius50 = 0;
    int centre90 = 0;  ///< coordinates (three per apple)
    int centre50 = 0;
  };
  std::map<std::string, Coverage> coverage;
  /// The reliability diagram pooled over every part of every scene.
  std::vector<eval::CalibrationBin> reliability;
};

/// A visibility bin's name in the summary ("0_10" … "50_100").
std::string binName(double low, double high) {
  return std::to_string(static_cast<int>(low * 100)) + "_" + std::to_string(static_cast<int>(high * 100));
}

/// The name of the visibility bin a matched apple falls in.
std::string binNameOf(double visible) {
  for (const auto& [low, high] : eval::visibilityBins()) {
    if (visible >= low && visible < high) {
      return binName(low, high);
    }
  }
  return binName(eval::visibilityBins().back().first, eval::visibilityBins().back().second);
}

nlohmann::json coverageJson(const std::map<std::string, Figures::Coverage>& coverage) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [bin, c] : coverage) {
    const double n = std::max(1, c.apples);
    out[bin] = {{"apples", c.apples},
                {"radius_in_90", c.radius90 / n},
                {"radius_in_50", c.radius50 / n},
                {"centre_in_90", c.centre90 / (3.0 * n)},
                {"centre_in_50", c.centre50 / (3.0 * n)}};
  }
  return out;
}

nlohmann::json runJson(const QualityRun& run, const MethodScore& s) {
  nlohmann::json j = detectionJson(s.detection);
  j.update({{"type", "run"},
            {"scene", run.scene},
            {"seed", run.seed},
            {"split", splitOf(run.seed)},
            {"method", s.method},
            {"apples", run.apples},
            {"camera_profile", run.cameraProfile},
            {"standoff_m", run.standoff > 0.0 ? nlohmann::json(run.standoff) : nlohmann::json(nullptr)},
            {"segmentation_s", s.seconds},
            {"scan_s", run.scanSeconds}});
  if (s.parts) {
    j["entropy_auroc"] = std::isfinite(s.parts->auroc) ? nlohmann::json(s.parts->auroc) : nlohmann::json(nullptr);
    j["wrong_parts"] = s.parts->wrong;
    j["parts"] = s.parts->parts;
  }
  return j;
}

void collect(Figures& f, const MethodScore& s) {
  const auto& d = s.detection;
  f.add("f1", d.f1);
  f.add("f1_all", d.f1All);
  f.add("precision", d.precision);
  f.add("recall", d.recall);
  for (const auto& b : d.bins) {
    f.add("f1_" + binName(b.low, b.high), b.truths > 0 ? b.f1 : std::nan(""));
  }
  f.add("median_center_error_mm", d.matches.empty() ? std::nan("") : d.medianCentreError * 1000);
  f.add("median_radius_error_mm", d.matches.empty() ? std::nan("") : d.medianRadiusError * 1000);
  f.add("diameter_mae_mm", d.diameterMae * 1000);
  f.add("diameter_bias_mm", d.diameterBias * 1000);
  f.add("segmentation_s", s.seconds);
  for (const auto& m : d.matches) {
    if (!m.hasIntervals) {
      continue;
    }
    for (const std::string& bin : {binNameOf(m.visibleFraction), std::string("all")}) {
      Figures::Coverage& c = f.coverage[bin];
      ++c.apples;
      c.radius90 += m.radiusIn90 ? 1 : 0;
      c.radius50 += m.radiusIn50 ? 1 : 0;
      c.centre90 += m.centreAxesIn90;
      c.centre50 += m.centreAxesIn50;
    }
  }
  if (s.parts) {
    f.add("entropy_auroc", s.parts->auroc);
    if (std::isfinite(s.parts->ece)) {
      f.add("ece", s.parts->ece);
      eval::poolCalibrationBins(f.reliability, s.parts->reliability);
    }
  }
}

nlohmann::json intervalJson(const eval::Interval& i) {
  return {{"n", i.n}, {"mean", i.mean}, {"ci95", {i.low, i.high}}, {"min", i.min}, {"max", i.max}};
}

int runQualityBench(const QualityBenchOptions& o) {
  const std::vector<std::uint64_t> seeds = parseSeeds(o.seeds);
  const std::vector<std::string> ideal = idealEffects(o.ideal);
  StderrProgress sink("bench quality", !o.json);
  const std::size_t jobs = o.presets.size() * seeds.size();
  std::size_t job = 0;
  for (const auto& scene : o.presets) {
    std::map<std::string, Figures> figures;  // per method
    std::string label;
    for (const std::uint64_t seed : seeds) {
      sink.write(static_cast<double>(job++) / static_cast<double>(jobs), scene + " seed " + std::to_string(seed));
      QualityRunOptions options;
      options.scene = scene;
      options.seed = seed;
      options.views = o.views;
      options.selection = o.selection;
      options.cameraProfile = o.cameraProfile;
      options.standoffMin = o.standoff.front();
      options.standoffMax = o.standoff.back();
      options.sweeps = o.sweeps;
      options.chains = o.chains;
      options.idealEffects = ideal;
      options.configFile = o.config;
      const QualityRun run = runQualityScene(options);
      label = run.scene;
      for (const auto& s : run.methods) {
        collect(figures[s.method], s);
        if (o.json) {
          printJsonLine(runJson(run, s));
        }
      }
    }
    const bool test = seeds.front() >= kFirstTestSeed;
    const bool mixed = seeds.front() < kFirstTestSeed && seeds.back() >= kFirstTestSeed;
    const std::string split = mixed ? "mixed" : test ? "test" : "tuning";
    for (const auto& [method, f] : figures) {
      nlohmann::json summary = {{"type", "summary"},
                                {"scene", label},
                                {"method", method},
                                {"split", split},
                                {"views", o.views},
                                {"selection", o.selection},
                                {"seeds", o.seeds},
                                {"scenes", seeds.size()},
                                {"camera_profile", o.cameraProfile.empty() ? "sr300" : o.cameraProfile}};
      if (o.selection == "row") {
        summary["standoff_m"] = {o.standoff.front(), o.standoff.back()};
      }
      for (const auto& [name, values] : f.values) {
        summary[name] = intervalJson(eval::meanInterval(values));
      }
      if (!f.coverage.empty()) {
        summary["coverage"] = coverageJson(f.coverage);
      }
      if (!f.reliability.empty()) {
        nlohmann::json bins = nlohmann::json::array();
        for (const auto& b : f.reliability) {
          bins.push_back({{"low", b.low},
                          {"high", b.high},
                          {"parts", b.parts},
                          {"confidence", b.meanConfidence},
                          {"accuracy", b.accuracy}});
        }
        summary["ece_pooled"] = eval::expectedCalibrationError(f.reliability);
        summary["reliability"] = bins;
      }
      if (o.json) {
        printJsonLine(summary);
      } else {
        const auto line = [&](const char* name, const char* unit) {
          const eval::Interval i = eval::meanInterval(f.values.at(name));
          if (i.n == 0) {
            std::printf("  %-24s        -  (no scene has it)%s\n", name, unit);
            return;
          }
          std::printf("  %-24s %8.3f  [%7.3f, %7.3f]  min %7.3f  max %7.3f  (n %zu)%s\n", name, i.mean, i.low, i.high,
                      i.min, i.max, i.n, unit);
        };
        std::printf("%s, %s, %zu scenes (%s seeds %s), %d views, %s, camera %s%s:\n", label.c_str(), method.c_str(),
                    seeds.size(), split.c_str(), o.seeds.c_str(), o.views, o.selection.c_str(),
                    o.cameraProfile.empty() ? "sr300" : o.cameraProfile.c_str(),
                    o.selection == "row" ? (" at " + std::to_string(o.standoff.front()).substr(0, 4) + "–" +
                                            std::to_string(o.standoff.back()).substr(0, 4) + " m")
                                               .c_str()
                                         : "");
        for (const char* name : {"f1", "f1_all", "f1_0_10", "f1_10_25", "f1_25_50", "f1_50_100", "precision", "recall",
                                 "median_center_error_mm", "median_radius_error_mm", "diameter_mae_mm",
                                 "diameter_bias_mm", "segmentation_s"}) {
          line(name, "");
        }
        if (f.values.count("entropy_auroc") != 0) {
          line("entropy_auroc", "");
        }
        if (f.values.count("ece") != 0) {
          line("ece", "");
          std::printf("  ece over every part     %.3f; reliability (stated -> right, parts):%s\n",
                      eval::expectedCalibrationError(f.reliability), calibrationBinsText(f.reliability).c_str());
        }
        for (const auto& [bin, c] : f.coverage) {
          const double n = std::max(1, c.apples);
          std::printf(
              "  coverage %-8s %4d apples: radius in 90 %% / 50 %% intervals %5.1f / %5.1f %%, centre "
              "coordinates %5.1f / %5.1f %%\n",
              bin.c_str(), c.apples, 100.0 * c.radius90 / n, 100.0 * c.radius50 / n, 100.0 * c.centre90 / (3 * n),
              100.0 * c.centre50 / (3 * n));
        }
      }
    }
  }
  sink.write(1.0, "done");
  return 0;
}

}  // namespace

void addBenchQualityCommand(CLI::App& bench, CommandAction& action) {
  auto o = std::make_shared<QualityBenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "quality", "Segmentation quality over many scenes: DP-GPIS and the baseline, means with 95 % intervals");
  CLI::Option* presets = cmd->add_option("--presets", o->presets, "Scene presets")->capture_default_str();
  addScenesOption(*cmd, o->scenes);
  cmd->add_option("--seeds", o->seeds, "Scene seeds A..B (1-999: tuning split; 1000+: test split, report only)")
      ->capture_default_str();
  cmd->add_option("--views", o->views, "Views per scan")->capture_default_str()->check(CLI::Range(1, 20));
  cmd->add_option("--selection", o->selection,
                  "farthest | information (active scans by the arm) | pattern (fixed poses by the arm) | row (a camera "
                  "on a vehicle or tripod at --standoff from the row, no arm)")
      ->capture_default_str()
      ->check(CLI::IsMember({"farthest", "information", "pattern", "row"}));
  cmd->add_option(
         "--camera-profile", o->cameraProfile,
         "Simulated camera (pattern and row scans): " +
             [] {
               std::string names;
               for (const auto& n : core::cameraProfileNames()) {
                 names += (names.empty() ? "" : ", ") + n;
               }
               return names;
             }() +
             "; default sr300. The processing defaults follow it (docs/hardware.md, 'Camera profiles')")
      ->check(CLI::IsMember(core::cameraProfileNames()));
  cmd->add_option("--standoff", o->standoff,
                  "Row scans: the camera's distance to the canopy, MIN [MAX] m (uniform per seed)")
      ->expected(1, 2)
      ->capture_default_str()
      ->check(CLI::Range(0.1, 10.0));
  cmd->add_option("--sweeps", o->sweeps, "Gibbs sweeps per chain (default: the run configuration's)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--chains", o->chains, "Gibbs chains (default: the run configuration's)")->check(CLI::Range(1, 64));
  addIdealOption(*cmd, o->ideal);
  cmd->add_option("--config", o->config,
                  "Run configuration (JSON) over the camera's defaults; its \"camera\" object, if any, replaces "
                  "--camera-profile's");
  cmd->add_flag("--json", o->json, "One JSON object per scene and method, then one summary per scene and method");
  cmd->callback([o, presets, &action] {
    o->presets = scenesToRun(o->presets, *presets, o->scenes);
    action = [o] { return runQualityBench(*o); };
  });
}

}  // namespace pomeseg::cli
