// pomeseg-cli bench pipeline: registration accuracy, per-view timing, supervoxels, and the paper's Fig. 5(a).
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/scene_options.h"
#include "app/cli/stderr_progress.h"
#include "engine/core/error.h"
#include "engine/io/cloud_reader.h"
#include "engine/io/data_paths.h"
#include "engine/perception/registration.h"
#include "engine/perception/scan_pipeline.h"
#include "engine/perception/supervoxels.h"
#include "engine/sim/session_simulation.h"
#include "engine/simrig/first_snapshot.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>

namespace pomeseg::cli {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct BenchOptions {
  std::string preset = "trellis-demo";
  int sessions = 5;
  int views = 5;
  double fkErrorMm = 5.0;
  double fkErrorDeg = 0.5;
  std::string realdata = POMESEG_SOURCE_TEST_DATA_DIR;  ///< the repository's tests/data (absent when installed)
  bool grid = true;
  bool json = false;
};

double median(std::vector<double> v) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

void emit(bool json, const nlohmann::json& line, const std::string& human) {
  if (json) {
    printJsonLine(line);
  } else {
    std::cout << human << '\n';
  }
}

std::string fmt(const char* format, double a, double b = 0, double c = 0, double d = 0, double e = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, format, a, b, c, d, e);
  return buffer;
}

int runPipelineBench(const BenchOptions& o) {
  const sim::SceneSpec spec = sim::loadScene(o.preset, io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR));
  StderrProgress sink("bench pipeline", !o.json);
  std::vector<double> priorT, finalT, alignedT, finalR, alignedR, priorR;
  std::vector<double> backProjection, filters, registration, map, perView, supervoxels;
  std::size_t views = 0;
  std::size_t accepted = 0;
  core::PointCloud gridMap;
  for (int s = 1; s <= o.sessions; ++s) {
    sink.write(static_cast<double>(s - 1) / o.sessions, "session " + std::to_string(s));
    sim::SimulationOptions options;
    options.views = o.views;
    options.seed = static_cast<std::uint64_t>(s);
    options.fkError = {o.fkErrorMm / 1000.0, o.fkErrorDeg * kDeg, static_cast<std::uint64_t>(s)};
    const sim::SimulatedSession session = simrig::simulateAimedSession(spec, options);
    perception::ScanPipeline pipeline;
    for (const auto& v : session.views) {
      (void)pipeline.addView(sim::frameOf(v, options.intrinsics));
    }
    const perception::PipelineResult r = pipeline.finish();
    views += r.summary.views - 1;  // the first view has nothing to register to
    accepted += r.summary.accepted;
    for (const auto& v : r.views) {
      if (v.used && v.priorError && v.index > 0) {
        priorT.push_back(v.priorError->translation);
        priorR.push_back(v.priorError->rotation);
        finalT.push_back(v.finalError->translation);
        finalR.push_back(v.finalError->rotation);
        backProjection.push_back(v.backProjectionMs);
        filters.push_back(v.filterMs);
        registration.push_back(v.registrationMs);
        map.push_back(v.mapMs);
        perView.push_back(v.totalMs());
      }
    }
    alignedT.push_back(r.summary.medianAligned.translation);
    alignedR.push_back(r.summary.medianAligned.rotation);
    supervoxels.push_back(r.supervoxelMs);
    emit(o.json,
         {{"type", "session"},
          {"seed", s},
          {"views", r.summary.views},
          {"accepted", r.summary.accepted},
          {"median_error_final_mm", r.summary.medianFinal.translation * 1000},
          {"median_error_final_deg", r.summary.medianFinal.rotation / kDeg},
          {"median_error_aligned_mm", r.summary.medianAligned.translation * 1000},
          {"median_error_aligned_deg", r.summary.medianAligned.rotation / kDeg},
          {"map_points", r.mapFull.size()},
          {"filtered_points", r.map.size()},
          {"parts", r.parts.parts.size()},
          {"supervoxels_ms", r.supervoxelMs}},
         fmt("session %.0f: error %.2f mm %.3f deg, aligned %.2f mm %.3f deg", s,
             r.summary.medianFinal.translation * 1000, r.summary.medianFinal.rotation / kDeg,
             r.summary.medianAligned.translation * 1000, r.summary.medianAligned.rotation / kDeg));
    if (s == 1) {
      gridMap = r.map;
    }
  }
  emit(o.json,
       {{"type", "registration"},
        {"preset", o.preset},
        {"sessions", o.sessions},
        {"views_per_session", o.views},
        {"fk_error_mm", o.fkErrorMm},
        {"fk_error_deg", o.fkErrorDeg},
        {"views_registered", views},
        {"views_accepted", accepted},
        {"median_prior_mm", median(priorT) * 1000},
        {"median_prior_deg", median(priorR) / kDeg},
        {"median_final_mm", median(finalT) * 1000},
        {"median_final_deg", median(finalR) / kDeg},
        {"median_aligned_mm", median(alignedT) * 1000},
        {"median_aligned_deg", median(alignedR) / kDeg}},
       fmt("registration: %.0f of %.0f views refined; median error %.2f mm / %.3f deg absolute, ",
           static_cast<double>(accepted), static_cast<double>(views), median(finalT) * 1000, median(finalR) / kDeg) +
           fmt("%.2f mm / %.3f deg after aligning the trajectory (arm: %.1f mm / %.2f deg)", median(alignedT) * 1000,
               median(alignedR) / kDeg, median(priorT) * 1000, median(priorR) / kDeg));
  emit(o.json,
       {{"type", "timing"},
        {"image", "640x480"},
        {"per_view_ms_median", median(perView)},
        {"per_view_ms_max", perView.empty() ? 0.0 : *std::max_element(perView.begin(), perView.end())},
        {"back_projection_ms", median(backProjection)},
        {"filters_ms", median(filters)},
        {"registration_ms", median(registration)},
        {"map_ms", median(map)},
        {"supervoxels_ms_median", median(supervoxels)},
        {"supervoxels_ms_max", supervoxels.empty() ? 0.0 : *std::max_element(supervoxels.begin(), supervoxels.end())}},
       fmt("time per view: %.0f ms median (back-projection %.1f, filters %.0f, registration %.0f, map %.0f); ",
           median(perView), median(backProjection), median(filters), median(registration), median(map)) +
           fmt("supervoxels on a %.0f-view map: %.0f ms median", o.views, median(supervoxels)));

  // Real captures: no arm prior.
  const std::filesystem::path real = o.realdata;
  if (std::filesystem::is_directory(real)) {
    perception::RegistrationOptions ro;
    ro.voxel = 0.02;
    ro.distances = {0.2, 0.1, 0.05, 0.025, 0.0125};
    ro.iterationsPerStage = 30;
    ro.maxCorrectionTranslation = 1.0;
    ro.maxCorrectionRotation = 1.0;
    ro.maxRmsResidual = 0.02;
    const auto pair = [&](const std::filesystem::path& a, const std::filesystem::path& b, const std::string& name) {
      const perception::RegistrationTarget target(io::readCloud(a).cloud, ro);
      const auto r = perception::registerView(io::readCloud(b).cloud, core::Pose::Identity(), target, ro);
      emit(o.json,
           {{"type", "real_registration"},
            {"pair", name},
            {"converged", r.converged},
            {"accepted", r.accepted},
            {"rms_residual_mm", r.rmsResidual * 1000},
            {"inlier_ratio", r.inlierRatio},
            {"motion_mm", r.correctionTranslation * 1000},
            {"motion_deg", r.correctionRotation / kDeg}},
           name + fmt(": converged %.0f, residual %.2f mm, %.0f%% inliers, motion %.1f mm / %.2f deg",
                      r.converged ? 1 : 0, r.rmsResidual * 1000, r.inlierRatio * 100, r.correctionTranslation * 1000,
                      r.correctionRotation / kDeg));
    };
    pair(real / "pcl-data/tutorials/pairwise/capture0001.pcd", real / "pcl-data/tutorials/pairwise/capture0002.pcd",
         "pairwise 1-2");
    std::vector<std::filesystem::path> frames;
    for (const auto& e : std::filesystem::directory_iterator(real / "pcl-test/grabber_sequences")) {
      frames.push_back(e.path());
    }
    std::sort(frames.begin(), frames.end());
    ro.voxel = 0.01;
    ro.distances = {0.1, 0.05, 0.025, 0.0125};
    for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
      pair(frames[i], frames[i + 1], "grabber " + std::to_string(i) + "-" + std::to_string(i + 1));
    }
  }

  // Fig. 5(a): parts for a grid of voxel resolution x seed size on the same (filtered) map.
  if (o.grid && !gridMap.empty()) {
    if (!o.json) {
      std::cout << "parts (Fig. 5a), rows: voxel resolution (mm), columns: seed size (mm)\n   voxel";
    }
    const std::vector<double> voxels = {0.002, 0.003, 0.004, 0.006, 0.008};
    const std::vector<double> seeds = {0.01, 0.015, 0.02, 0.025, 0.03, 0.04, 0.06};
    if (!o.json) {
      for (const double seed : seeds) {
        std::printf(" %6.0f", seed * 1000);
      }
      std::printf("\n");
    }
    for (const double voxel : voxels) {
      if (!o.json) {
        std::printf("%8.0f", voxel * 1000);
      }
      for (const double seed : seeds) {
        if (seed < voxel) {
          continue;
        }
        perception::SupervoxelOptions svo;
        svo.voxelResolution = voxel;
        svo.seedResolution = seed;
        const auto start = std::chrono::steady_clock::now();
        const perception::PartSet parts = perception::extractSupervoxels(gridMap, svo);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        if (o.json) {
          printJsonLine({{"type", "parts_grid"},
                         {"voxel_resolution_m", voxel},
                         {"seed_resolution_m", seed},
                         {"parts", parts.parts.size()},
                         {"ms", ms},
                         {"points", gridMap.size()}});
        } else {
          std::printf(" %6zu", parts.parts.size());
        }
      }
      if (!o.json) {
        std::printf("\n");
      }
    }
  }
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks that reproduce the documented figures");
  bench->require_subcommand(1);
  CLI::App* pipeline =
      bench->add_subcommand("pipeline", "Registration accuracy and timing of the perception pipeline, and Fig. 5(a)");
  addSceneOption(*pipeline, pipeline->add_option("--preset", o->preset, "Scene preset")->capture_default_str(),
                 o->preset);
  pipeline->add_option("--sessions", o->sessions, "Simulated sessions (seeds 1..N)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  pipeline->add_option("--views", o->views, "Views per session")->capture_default_str()->check(CLI::Range(2, 50));
  pipeline->add_option("--fk-error-mm", o->fkErrorMm, "Simulated FK position error per view (mm)")
      ->capture_default_str();
  pipeline->add_option("--fk-error-deg", o->fkErrorDeg, "Simulated FK orientation error per view (deg)")
      ->capture_default_str();
  pipeline
      ->add_option("--realdata", o->realdata,
                   "Folder of the real captures, laid out as tests/data (skipped when missing)")
      ->capture_default_str();
  pipeline->add_flag("!--no-grid", o->grid, "Skip the voxel x seed grid");
  pipeline->add_flag("--json", o->json, "One JSON object per result line");
  pipeline->callback([o, &action] { action = [o] { return runPipelineBench(*o); }; });
  addBenchGibbsCommand(*bench, action);
  addBenchPlannersCommand(*bench, action);
  addBenchViewsCommand(*bench, action);
  addBenchQualityCommand(*bench, action);
}

}  // namespace pomeseg::cli
