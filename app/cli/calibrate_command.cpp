// pomeseg-cli calibrate hand-eye: the camera's mount on the hand from a session of calibration-board views.
#include "app/cli/cli_output.h"
#include "app/cli/commands.h"
#include "app/cli/stderr_progress.h"
#include "engine/calibration/session_views.h"
#include "engine/core/error.h"
#include "engine/core/utc_time.h"
#include "engine/robot/mount_file.h"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>

namespace pomeseg::cli {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

struct CalibrateOptions {
  std::string session;
  std::string board;
  std::string out;
  std::string reportedWith;
  bool fixedIntrinsics = false;
  bool noRefine = false;
  bool json = false;
  bool quiet = false;
};

nlohmann::json difference(const core::Pose& a, const core::Pose& b) {
  const core::PoseDifference d = core::poseDifference(a, b);
  return {{"translation_mm", d.translation * 1000.0}, {"rotation_deg", d.rotation * kDeg}};
}

/// What the calibration found, as the mount file's "calibration" record.
nlohmann::json calibrationRecord(const CalibrateOptions& o, const calibration::CalibrationBoard& board,
                                 const calibration::SessionViews& collected, const calibration::HandEyeResult& r,
                                 const core::CameraIntrinsics& stated, std::size_t frames) {
  nlohmann::json methods = nlohmann::json::array();
  for (const auto& m : r.methods) {
    methods.push_back(
        {{"method", m.method},
         {"board_spread_mm", m.residual.spreadMm},
         {"board_spread_deg", m.residual.spreadDeg},
         {"reprojection_px", m.residual.reprojectionPx},
         {"mount", robot::mountToJson({robot::CameraMount{m.handToCamera}, m.method, nullptr}).at("translation_m")},
         {"rotation_xyzw",
          robot::mountToJson({robot::CameraMount{m.handToCamera}, m.method, nullptr}).at("rotation_xyzw")}});
  }
  const core::CameraIntrinsics& k = r.intrinsics;
  return {{"tool", "pomeseg-cli calibrate hand-eye"},
          {"date", core::utcTimestamp()},
          {"session", o.session},
          {"board", board.describe()},
          {"frames", frames},
          {"views_used", collected.views.size()},
          {"skipped", collected.skipped},
          {"hand_poses", collected.handFromJoints ? "forward kinematics of the recorded joints"
                                                  : "poses.txt and the recording's mount"},
          {"largest_rotation_deg", r.largestRotationDeg},
          {"intrinsics",
           {{"refined", !o.fixedIntrinsics},
            {"rms_px", r.intrinsicsRmsPx},
            {"fx", k.fx},
            {"fy", k.fy},
            {"cx", k.cx},
            {"cy", k.cy},
            {"distortion", k.distortionCoeffs},
            {"stated", {{"fx", stated.fx}, {"fy", stated.fy}, {"cx", stated.cx}, {"cy", stated.cy}}}}},
          {"methods", methods},
          {"chosen", r.best().method},
          {"view_reprojection_px", r.viewReprojectionPx},
          {"warnings", r.warnings}};
}

/// The simulated cell's true mount, when the session is simulated and records it.
std::optional<core::Pose> trueMount(const session::SessionReader& session) {
  if (!session.groundTruth()) {
    return std::nullopt;
  }
  const nlohmann::json& meta = session.groundTruth()->metadata;
  if (!meta.contains("calibration") || !meta["calibration"].contains("true_mount")) {
    return std::nullopt;
  }
  return robot::mountFromJson(meta["calibration"]["true_mount"], "scene_gt.json").mount.handToCamera;
}

int runCalibrate(const CalibrateOptions& o) {
  const calibration::CalibrationBoard board = calibration::parseCalibrationBoard(o.board);
  const session::SessionReader session(o.session);
  robot::MountRecord recordedWith;  // what the session's poses were reported with
  if (!o.reportedWith.empty()) {
    recordedWith = robot::readMountFile(o.reportedWith);
  } else if (session.manifest().contains("mount")) {
    recordedWith = robot::mountFromJson(session.manifest()["mount"], (session.directory() / "session.json").string());
  }
  StderrProgress sink("calibrate", !o.quiet && !o.json);
  const calibration::SessionViews collected =
      calibration::collectBoardViews(session, board, recordedWith.mount, core::Progress(sink, "detecting the board"));
  for (const auto& s : collected.skipped) {
    printWarning(s);
  }
  calibration::HandEyeOptions options;
  options.refineIntrinsics = !o.fixedIntrinsics;
  options.refine = !o.noRefine;
  const calibration::HandEyeResult r = calibration::calibrateHandEye(collected.views, session.camera(), options);
  for (const auto& w : r.warnings) {
    printWarning(w);
  }
  robot::MountRecord record;
  record.mount.handToCamera = r.best().handToCamera;
  record.source = "calibrate hand-eye";
  record.calibration = calibrationRecord(o, board, collected, r, session.camera(), session.size());
  record.calibration["change_from_recorded_mount"] =
      difference(record.mount.handToCamera, recordedWith.mount.handToCamera);
  const std::optional<core::Pose> truth = trueMount(session);
  if (truth) {
    record.calibration["error_against_simulated_truth"] = difference(record.mount.handToCamera, *truth);
    for (auto& m : record.calibration["methods"]) {
      const auto it = std::find_if(r.methods.begin(), r.methods.end(),
                                   [&](const calibration::MethodResult& x) { return x.method == m["method"]; });
      m["error_against_simulated_truth"] = difference(it->handToCamera, *truth);
    }
  }
  if (!o.out.empty()) {
    robot::writeMountFile(o.out, record);
  }
  if (o.json) {
    nlohmann::json summary = robot::mountToJson(record);
    summary["out"] = o.out;
    printJsonLine(summary);
    return 0;
  }
  std::cout << "board found in " << collected.views.size() << " of " << session.size()
            << " frames; the hand turns by up to " << std::fixed << std::setprecision(1) << r.largestRotationDeg
            << " deg\n";
  if (!o.fixedIntrinsics) {
    std::cout << "intrinsics refined on the views: fx " << session.camera().fx << " -> " << r.intrinsics.fx << ", fy "
              << session.camera().fy << " -> " << r.intrinsics.fy << ", cx " << session.camera().cx << " -> "
              << r.intrinsics.cx << ", cy " << session.camera().cy << " -> " << r.intrinsics.cy << " (RMS "
              << std::setprecision(3) << r.intrinsicsRmsPx << " px)\n";
  }
  std::cout << "method       board spread (mm, deg)   reprojection (px)";
  std::cout << (truth ? "   error vs simulated truth (mm, deg)\n" : "\n");
  for (std::size_t i = 0; i < r.methods.size(); ++i) {
    const auto& m = r.methods[i];
    std::cout << std::left << std::setw(12) << m.method << std::right << std::setprecision(2) << std::setw(8)
              << m.residual.spreadMm << std::setw(8) << std::setprecision(3) << m.residual.spreadDeg << std::setw(20)
              << m.residual.reprojectionPx;
    if (truth) {
      const core::PoseDifference d = core::poseDifference(m.handToCamera, *truth);
      std::cout << std::setw(14) << std::setprecision(2) << d.translation * 1000.0 << std::setw(8)
                << std::setprecision(3) << d.rotation * kDeg;
    }
    std::cout << (i == r.chosen ? "   <- chosen\n" : "\n");
  }
  const auto t = record.mount.handToCamera.translation() * 1000.0;
  const core::PoseDifference change = core::poseDifference(record.mount.handToCamera, recordedWith.mount.handToCamera);
  std::cout << "mount: camera at (" << std::setprecision(2) << t.x() << ", " << t.y() << ", " << t.z()
            << ") mm on right_hand; " << change.translation * 1000.0 << " mm and " << std::setprecision(3)
            << change.rotation * kDeg << " deg from the mount the session was recorded with\n";
  if (!o.out.empty()) {
    std::cout << "wrote " << o.out << " (use it with scan --mount, pomeseg-armd --mount, or the Scan dock)\n";
  }
  return 0;
}

}  // namespace

void addCalibrateCommand(CLI::App& app, CommandAction& action) {
  CLI::App* calibrate = app.add_subcommand("calibrate", "Calibrate the camera on the arm");
  calibrate->require_subcommand(1);
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = calibrate->add_subcommand(
      "hand-eye", "The camera's mount on the hand from a session of calibration-board views (writes a mount file)");
  cmd->add_option("--session", o->session, "Session folder: 10-15 views of a fixed board from varied wrist poses")
      ->required();
  cmd->add_option("--board", o->board,
                  "chessboard:COLSxROWS:SQUARE (inner corners, metres) or charuco:COLSxROWS:SQUARE:MARKER[:DICT] "
                  "(squares, metres)")
      ->required();
  cmd->add_option("--out", o->out, "Mount file to write (JSON, docs/interfaces.md \"Mount file\")");
  cmd->add_option("--recorded-with", o->reportedWith,
                  "Mount file the session's poses were reported with (default: the one session.json records, else "
                  "the nominal mount); only used when the session has no joints");
  cmd->add_flag("--fixed-intrinsics", o->fixedIntrinsics,
                "Use the session's intrinsics as stated (default: refine them on the board views)");
  cmd->add_flag("--no-refine", o->noRefine, "Keep the best closed-form solution (no joint reprojection refinement)");
  cmd->add_flag("--json", o->json, "Print the mount file's document as one JSON line");
  cmd->add_flag("--quiet", o->quiet, "No progress on stderr");
  cmd->callback([o, &action] { action = [o] { return runCalibrate(*o); }; });
}

}  // namespace pomeseg::cli
