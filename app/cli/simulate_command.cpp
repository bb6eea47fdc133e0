// pomeseg-cli simulate: writes a simulated session (Sawyer + SR300 over a trellis scene).
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/realism_option.h"
#include "app/cli/stderr_progress.h"
#include "engine/core/camera_profile.h"
#include "engine/core/error.h"
#include "engine/io/data_paths.h"
#include "engine/robot/mount_file.h"
#include "engine/sim/camera_simulation.h"
#include "engine/sim/row_simulation.h"
#include "engine/sim/session_simulation.h"
#include "engine/simrig/first_snapshot.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>

namespace pomeseg::cli {
namespace {

struct SimulateOptions {
  std::string preset;
  std::string scene;
  int views = 5;
  std::uint64_t seed = 1;
  std::string out;
  double fkErrorMm = 3.0;
  double fkErrorDeg = 0.3;
  bool noNoise = false;
  std::string ideal;
  double rollDeg = 0.0;
  std::vector<double> mountError;  ///< mm, deg
  double jointOffsetDeg = -1.0;    ///< < 0: the simulator's default
  std::string mount;
  std::string cameraProfile;  ///< "" = the SR300 on the arm
  double rowStandoff = 0.0;   ///< m; > 0: a row rig at this distance from the canopy, no arm
  bool overwrite = false;
  bool json = false;
  bool quiet = false;
};

}  // namespace

void addSimulateCommand(CLI::App& app, CommandAction& action) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate",
                                     "Simulate a scan (Sawyer + SR300, or another camera, or a row rig) of a trellis "
                                     "scene and write a session folder");
  auto* preset = cmd->add_option("--preset", o->preset, "Scene preset: trellis-demo, trellis-dense, single-apple");
  auto* scene = cmd->add_option("--scene", o->scene, "Scene file (JSON, see datasets/scenes/README.md)");
  preset->excludes(scene);
  cmd->add_option("--views", o->views, "Number of views")->capture_default_str()->check(CLI::Range(1, 200));
  cmd->add_option("--seed", o->seed, "Seed for the scene layout, the sensor noise and the FK error")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Session folder to write")->required();
  cmd->add_option("--fk-error-mm", o->fkErrorMm, "Error of the arm's reported camera position per view (mm)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--fk-error-deg", o->fkErrorDeg, "Error of the arm's reported camera orientation per view (degrees)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 20.0));
  cmd->add_flag("--no-noise", o->noNoise, "Render ideal depth and colour (no sensor noise)");
  addIdealOption(*cmd, o->ideal);
  cmd->add_option("--roll-deg", o->rollDeg,
                  "Turn each view about its optical axis by up to this many degrees (calibration sessions)")
      ->check(CLI::Range(0.0, 90.0));
  cmd->add_option(
         "--mount-error", o->mountError,
         "MM,DEG: how far the simulated camera truly sits from the nominal mount (default 2,0.3; scene_gt.json "
         "records the true mount)")
      ->delimiter(',')
      ->expected(2);
  cmd->add_option("--joint-offset-deg", o->jointOffsetDeg,
                  "Sigma of the simulated encoders' zero offsets, degrees per joint (default 0.1)")
      ->check(CLI::Range(0.0, 5.0));
  cmd->add_option("--mount", o->mount, "Mount file the simulated arm reports poses with (default: the nominal mount)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--camera-profile", o->cameraProfile,
                  "Simulate this camera instead of the SR300 (its depth stream, range and noise; docs/hardware.md)")
      ->check(CLI::IsMember(core::cameraProfileNames()));
  cmd->add_option("--row-standoff", o->rowStandoff,
                  "A camera on a vehicle or tripod this many m from the canopy front, views spread along the row (no "
                  "arm: joints zero, --fk-error is the rig's pose error), instead of the arm's views")
      ->check(CLI::Range(0.2, 10.0));
  cmd->add_flag("--overwrite", o->overwrite, "Replace a session already in --out");
  cmd->add_flag("--json", o->json, "Print one JSON summary object on stdout");
  cmd->add_flag("--quiet", o->quiet, "No progress on stderr");
  cmd->callback([o, &action] {
    action = [o] {
      if (o->preset.empty() && o->scene.empty()) {
        o->preset = "trellis-demo";
      }
      sim::SceneSpec spec = o->scene.empty()
                                ? sim::loadPreset(o->preset, io::datasetsDirectory(POMESEG_SOURCE_DATASETS_DIR))
                                : sim::readSceneSpec(o->scene);
      sim::SimulationOptions options;
      options.views = o->views;
      options.seed = o->seed;
      options.fkError = {o->fkErrorMm / 1000.0, o->fkErrorDeg * std::numbers::pi / 180.0, o->seed};
      options.noise.enabled = !o->noNoise;
      options.pattern.rollDeg = o->rollDeg;
      if (spec.board) {  // a calibration session: every view looks at the board's centre from the standoff
        options.pattern.radius = options.pattern.standoff;
        options.pattern.centreZ = spec.board->centre.z();
      }
      if (!o->mountError.empty()) {
        if (o->mountError[0] < 0.0 || o->mountError[0] > 100.0 || o->mountError[1] < 0.0 || o->mountError[1] > 45.0) {
          throw core::InputError("--mount-error", "must be MM,DEG with 0 <= MM <= 100 and 0 <= DEG <= 45");
        }
        options.calibration.handEyeTranslation = o->mountError[0] / 1000.0;
        options.calibration.handEyeRotation = o->mountError[1] * std::numbers::pi / 180.0;
      }
      if (o->jointOffsetDeg >= 0.0) {
        options.calibration.jointOffsetSigma = o->jointOffsetDeg * std::numbers::pi / 180.0;
      }
      if (!o->mount.empty()) {
        options.mount = robot::readMountFile(o->mount).mount;
      }
      if (!o->cameraProfile.empty()) {
        const sim::SimulatedCamera camera =
            sim::simulatedCamera(core::cameraProfile(o->cameraProfile, "--camera-profile"));
        options.intrinsics = camera.intrinsics;
        const bool noiseOn = options.noise.enabled;
        options.noise = camera.noise;
        options.noise.enabled = noiseOn;
      }
      sim::turnOffEffects(idealEffects(o->ideal), options, spec);
      StderrProgress sink("simulate", !o->quiet && !o->json);
      const auto start = std::chrono::steady_clock::now();
      sim::RowRig rig;
      rig.standoff = o->rowStandoff;
      const sim::SimulatedSession session =
          o->rowStandoff > 0.0 ? sim::simulateRowSession(spec, options, rig, core::Progress(sink, "simulate"))
                               : simrig::simulateAimedSession(spec, options, core::Progress(sink, "simulate"));
      sim::writeSimulatedSession(session, o->out, o->overwrite);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      for (const auto& w : session.warnings) {
        printWarning(w);
      }
      int visible = 0;
      for (const double f : session.visibleFractions) {
        visible += f >= 0.25 ? 1 : 0;
      }
      if (o->json) {
        printJsonLine({{"out", o->out},
                       {"scene", spec.name},
                       {"seed", o->seed},
                       {"views", session.views.size()},
                       {"apples", session.scene->apples.size()},
                       {"apples_visible_25", visible},
                       {"objects", session.scene->objects.size()},
                       {"seconds", seconds}});
      } else {
        std::cout << "wrote " << o->out << ": " << session.views.size() << " views of '" << spec.name << "' (seed "
                  << o->seed << "), " << session.scene->apples.size() << " apples (" << visible
                  << " at least 25% visible), " << session.scene->objects.size() << " objects, in " << seconds
                  << " s\n";
      }
      return 0;
    };
  });
}

}  // namespace pomeseg::cli
