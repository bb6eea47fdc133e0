/// @brief SceneSpec: the JSON description of a simulated trellis scene (presets in datasets/scenes/).
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::sim {

/// An apple placed by hand (e.g. the single-apple preset).
struct AppleSpec {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.04;
  std::string color = "red";  ///< red, bicolour, green
};

/// A printed chessboard on a stand, for hand-eye calibration (`calibration_board` in a scene file): `squaresX` ×
/// `squaresY` squares of `square` metres ((squaresX − 1) × (squaresY − 1) inner corners, OpenCV's pattern size) with a
/// white `margin`, centred at `centre`, its printed side facing `facing`, turned by `rollDeg` about that normal.
struct BoardSpec {
  int squaresX = 10;
  int squaresY = 7;
  double square = 0.03;
  double margin = 0.02;
  Eigen::Vector3d centre{0.75, 0.0, 0.35};
  Eigen::Vector3d facing{-1.0, 0.0, 0.0};
  double rollDeg = 0.0;
};

/// Parameters of the procedural trellis. Units: metres, base frame (x forward from the robot, z up).
/// Every field has a default; a scene file overrides what it names. See datasets/scenes/README.md.
struct SceneSpec {
  std::string name = "custom";
  std::string description;
  // The trellis section: the wire plane at x = planeX, spanning y in centreY ± width/2 and
  // z in bottomZ .. bottomZ + height.
  bool trellis = true;
  double planeX = 0.9;
  double centreY = 0.0;
  double width = 1.5;
  double height = 1.5;
  double bottomZ = -0.4;
  int wires = 4;
  bool posts = true;
  int trees = 3;
  // Apples on the canopy's camera side.
  int appleCount = 25;
  double clusterProbability = 0.35;  ///< chance that a fruiting spur carries a touching cluster
  int clusterMin = 2;
  int clusterMax = 5;
  double radiusMin = 0.035;
  double radiusMax = 0.045;
  double ellipticity = 0.08;  ///< relative difference between the apple's axes
  /// How far in front of the wire plane fruiting spurs hang (m; negative: behind the wires, deeper in the canopy).
  double depthMin = 0.045;
  double depthMax = 0.08;
  double redShare = 0.45;
  double bicolourShare = 0.35;
  double greenShare = 0.20;
  // Leaves: thin oriented ellipses around branches.
  int leafCount = 1200;
  double leafLengthMin = 0.05;
  double leafLengthMax = 0.09;
  double leafAspectMin = 0.38;
  double leafAspectMax = 0.55;
  double leafSpread = 0.12;
  /// Chance that a leaf lies on an apple (touching its camera side, a few mm off the skin): the occluder a colour
  /// filter cannot remove and that bends a fitted surface.
  double leavesOnApples = 0.3;
  // Background.
  double groundZ = -0.92;
  double wallX = 2.8;
  std::vector<AppleSpec> extraApples;
  std::optional<BoardSpec> board;
};

/// Parses a scene file's JSON text. Throws core::InputError naming `source` and the bad field.
[[nodiscard]] SceneSpec parseSceneSpec(const std::string& json, const std::string& source);
/// Reads a scene file.
[[nodiscard]] SceneSpec readSceneSpec(const std::filesystem::path& path);
/// The JSON of a spec (round-trips through parseSceneSpec).
[[nodiscard]] std::string sceneSpecToJson(const SceneSpec& spec);

/// Names of the shipped presets: trellis-demo, trellis-dense, single-apple.
[[nodiscard]] const std::vector<std::string>& presetNames();
/// The preset file `name`.json in `datasetsDir`/scenes. Throws InputError for unknown names.
[[nodiscard]] SceneSpec loadPreset(const std::string& name, const std::filesystem::path& datasetsDir);

/// A scene by preset name or by file: a preset's name loads the preset; anything else is read as a scene file
/// (`--scene FILE` of every command that takes `--preset`). Throws InputError naming the file or the unknown name.
[[nodiscard]] SceneSpec loadScene(const std::string& presetOrFile, const std::filesystem::path& datasetsDir);
/// What reports call the scene: the preset's name, or the scene file's name without folder and extension.
[[nodiscard]] std::string sceneLabel(const std::string& presetOrFile);

}  // namespace pomeseg::sim
