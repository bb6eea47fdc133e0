/// @brief ScanSettings: everything the Scan dock sets, and the run configuration it makes (one parser and one override
/// rule with pomeseg-cli: scan::RunConfig).
#pragma once

#include "engine/planning/viewpoint_planner.h"
#include "engine/scan/run_config.h"
#include "engine/segmentation/segmentation.h"

#include <QString>

#include <cstdint>
#include <optional>

namespace pomeseg::widgets {

/// Where an active scan's frames come from.
enum class CameraChoice { Simulated, Ros };
/// "sim" / "ros" (as `pomeseg-cli scan --camera` and the saved settings spell them), and back.
[[nodiscard]] const char* cameraChoiceName(CameraChoice camera);
[[nodiscard]] std::optional<CameraChoice> cameraChoiceFromName(const QString& name);

/// Everything the Scan panel sets. Names (preset, planner) are the engine's own (sim::presetNames(),
/// planning::plannerNames()); the sampler's defaults are segmentation::SegmentationConfig's.
struct ScanSettings {
  QString preset = QStringLiteral("trellis-demo");
  std::uint64_t seed = 1;
  int views = 5;
  planning::ViewSelection selection = planning::ViewSelection::Farthest;
  QString planner = QStringLiteral("ranked+rrt");
  QString armd;  ///< HOST:PORT; empty: the simulated arm in process
  QString token;
  int sweeps = segmentation::SegmentationConfig{}.sampler.sweeps;
  int chains = segmentation::SegmentationConfig{}.sampler.chains;
  double alpha = segmentation::SegmentationConfig{}.sampler.concentration;
  int minPartsPerObject = segmentation::SegmentationConfig{}.minPartsPerObject;
  QString pipelineJson;       ///< every pipeline parameter (see PipelineSettings); empty: the defaults
  QString cameraProfile;      ///< the camera's profile for the processing defaults ("" = the document's / SR300)
  bool previewMoves = true;   ///< show each planned move (the arm animated along it) before executing it
  bool confirmMoves = false;  ///< with previews: wait for Execute / Skip instead of executing after one playthrough
  bool realTimeArm = true;    ///< the simulated arm moves in real time (false: as fast as it can)
  CameraChoice camera = CameraChoice::Simulated;  ///< the simulated SR300 at the arm's pose, or ROS topics
  QString rosColor = QStringLiteral("/camera/color/image_raw");
  QString rosDepth = QStringLiteral("/camera/aligned_depth_to_color/image_raw");
  QString rosInfo = QStringLiteral("/camera/color/camera_info");
  double rosDepthUnits = 0.001;  ///< m per 16UC1 unit (32FC1 is metres)
  QString mountFile;             ///< a mount file (pomeseg-cli calibrate hand-eye); empty: the nominal bracket
};

/// The run configuration of a scan: the pipeline document (defaults when empty), then the dock's sweeps, chains, α,
/// minimum parts and seed over it — the same rule as pomeseg-cli's --sweeps / --chains (scan::applyOverrides).
/// Throws core::InputError naming the field when the document or a value is bad.
[[nodiscard]] scan::RunConfig runConfigOf(const ScanSettings& settings);

}  // namespace pomeseg::widgets
