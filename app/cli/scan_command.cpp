// pomeseg-cli scan / segment: the perception pipeline over a session (or a simulated scan), or one cloud.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/stderr_progress.h"
#include "engine/core/error.h"
#include "engine/devices/session_camera.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/data_paths.h"
#include "engine/perception/run_output.h"
#include "engine/perception/scan_pipeline.h"
#include "engine/sim/session_simulation.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>

namespace pomeseg::cli {
namespace {

struct ScanOptions {
  std::string preset;
  std::string session;
  std::string cloud;
  int views = 5;
  std::uint64_t seed = 1;
  std::string out;
  std::string config;
  std::string saveSession;
  double fkErrorMm = 3.0;
  double fkErrorDeg = 0.3;
  bool json = false;
  bool quiet = false;
  bool printConfig = false;
};

perception::PipelineConfig loadConfig(const ScanOptions& o) {
  return o.config.empty() ? perception::defaultPipelineConfig() : perception::readPipelineConfig(o.config);
}

void printSummary(const ScanOptions& o, const perception::PipelineResult& r) {
  const auto& s = r.summary;
  if (o.json) {
    nlohmann::json report = r.report();
    printJsonLine({{"out", o.out},
                   {"views_used", s.views},
                   {"registration_accepted", s.accepted},
                   {"map_points", r.mapFull.size()},
                   {"filtered_points", r.map.size()},
                   {"parts", r.parts.parts.size()},
                   {"median_error_final_mm", report["registration_summary"]["median_error_final"]["translation_mm"]},
                   {"median_error_aligned_mm", report["registration_summary"]["median_error_aligned"]["translation_mm"]},
                   {"per_view_ms", report["timings_ms"]["per_view_median"]},
                   {"supervoxels_ms", r.supervoxelMs},
                   {"warnings", r.warnings}});
    return;
  }
  std::cout << "wrote " << o.out << ": " << r.mapFull.size() << " map points (" << r.map.size() << " after the colour filter), "
            << r.parts.parts.size() << " parts; " << s.views << " views, " << s.accepted << " refined by ICP";
  if (s.evaluated > 0) {
    std::cout << "; median pose error " << s.medianPrior.translation * 1000 << " mm -> " << s.medianFinal.translation * 1000
              << " mm (aligned " << s.medianAligned.translation * 1000 << " mm, "
              << s.medianAligned.rotation * 180 / std::numbers::pi << " deg)";
  }
  std::cout << '\n';
  for (const auto& w : r.warnings) {
    printWarning(w);
  }
}

}  // namespace

void addScanCommands(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<ScanOptions>();
  CLI::App* scan = app.add_subcommand("scan", "Register, filter and over-segment a recorded or simulated scan into a run folder");
  auto* preset = scan->add_option("--preset", o->preset, "Simulate a scan of a scene preset (trellis-demo, trellis-dense, single-apple)");
  auto* session = scan->add_option("--session", o->session, "A session folder (recorded or simulated)");
  preset->excludes(session);
  scan->add_option("--views", o->views, "Views to simulate (with --preset)")->capture_default_str()->check(CLI::Range(1, 200));
  scan->add_option("--seed", o->seed, "Seed of the simulated scan")->capture_default_str();
  scan->add_option("--fk-error-mm", o->fkErrorMm, "Simulated FK position error per view (mm)")->capture_default_str()->check(CLI::Range(0.0, 100.0));
  scan->add_option("--fk-error-deg", o->fkErrorDeg, "Simulated FK orientation error per view (deg)")->capture_default_str()->check(CLI::Range(0.0, 20.0));
  scan->add_option("--save-session", o->saveSession, "Also write the simulated session to this folder");
  scan->add_option("--out", o->out, "Run folder to write")->required();
  scan->add_option("--config", o->config, "Pipeline configuration (JSON; see docs/perception.md)");
  scan->add_flag("--json", o->json, "Print one JSON summary object");
  scan->add_flag("--quiet", o->quiet, "No progress on stderr");
  scan->callback([o, &action] {
    action = [o] {
      const perception::PipelineConfig config = loadConfig(*o);
      StderrProgress sink("scan", !o->quiet && !o->json);
      const core::Progress progress(sink, "scan");
      perception::ScanPipeline pipeline(config);
      nlohmann::json input;
      if (!o->session.empty()) {
        devices::SessionCamera camera(o->session);
        input = {{"session", o->session}, {"frames", camera.reader().size()}};
        std::size_t i = 0;
        while (auto frame = camera.grab({})) {
          ++i;
          progress.report(0.9 * static_cast<double>(i - 1) / camera.reader().size(), "view " + std::to_string(i));
          (void)pipeline.addView(*frame);
        }
      } else {
        const std::string name = o->preset.empty() ? "trellis-demo" : o->preset;
        const sim::SceneSpec spec = sim::loadPreset(name, io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
        sim::SimulationOptions options;
        options.views = o->views;
        options.seed = o->seed;
        options.fkError = {o->fkErrorMm / 1000.0, o->fkErrorDeg * std::numbers::pi / 180.0, o->seed};
        const sim::SimulatedSession simulated = sim::simulateSession(spec, options, progress.subStage("simulate", 0.0, 0.4));
        if (!o->saveSession.empty()) {
          sim::writeSimulatedSession(simulated, o->saveSession);
        }
        input = {{"preset", name}, {"views", o->views}, {"seed", o->seed}, {"fk_error_mm", o->fkErrorMm}, {"fk_error_deg", o->fkErrorDeg}};
        for (const auto& view : simulated.views) {
          progress.report(0.4 + 0.5 * view.index / static_cast<double>(simulated.views.size()), "view " + std::to_string(view.index + 1));
          core::RgbdFrame frame;
          frame.index = view.index;
          frame.stamp = view.stamp;
          frame.color = view.frame.color;
          frame.depth = view.frame.depth;
          frame.labels = view.frame.labels;
          frame.intrinsics = options.intrinsics;
          frame.reportedPose = view.reportedPose;
          frame.truePose = view.truePose;
          (void)pipeline.addView(frame);
        }
      }
      const perception::PipelineResult result = pipeline.finish(progress.subStage("map", 0.9, 1.0));
      perception::writeRunFolder(o->out, result, input);
      printSummary(*o, result);
      return 0;
    };
  });

  CLI::App* segment = app.add_subcommand("segment", "Filter and over-segment one point cloud (PCD/PLY) into a run folder");
  segment->add_option("--cloud", o->cloud, "Point cloud file (.pcd or .ply), with or without colour")->required();
  segment->add_option("--out", o->out, "Run folder to write")->required();
  segment->add_option("--config", o->config, "Pipeline configuration (JSON)");
  segment->add_option("--seed", o->seed, "Seed (for the stages that sample)")->capture_default_str();
  segment->add_flag("--json", o->json, "Print one JSON summary object");
  segment->add_flag("--quiet", o->quiet, "No progress on stderr");
  segment->callback([o, &action] {
    action = [o] {
      const perception::PipelineConfig config = loadConfig(*o);
      const io::LoadedCloud loaded = io::readCloud(o->cloud);
      StderrProgress sink("segment", !o->quiet && !o->json);
      perception::PipelineResult result = perception::processCloud(loaded.cloud, config, core::Progress(sink, "segment"));
      for (const auto& w : loaded.warnings) {
        result.warnings.push_back(o->cloud + ": " + w);
      }
      perception::writeRunFolder(o->out, result, {{"cloud", o->cloud}, {"points", loaded.info.points}});
      printSummary(*o, result);
      return 0;
    };
  });

  CLI::App* config = app.add_subcommand("config", "Print the default pipeline configuration (JSON) to start a --config file from");
  config->callback([&action] {
    action = [] {
      std::cout << perception::pipelineConfigToJson(perception::defaultPipelineConfig()).dump(2) << '\n';
      return 0;
    };
  });
}

}  // namespace pomeseg::cli
