/// @brief Batch manifests: one row per recording to process (CSV or JSON), read into items and per-row problems.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pomeseg::batch {

/// What an item's input is (docs/batch.md, "Manifest").
enum class InputKind {
  Session,    ///< a session folder (recorded or simulated; session.json inside)
  Bag,        ///< a RealSense .bag recording (imported to a session first; needs the ROS build)
  RgbdFrame,  ///< one colour + depth image pair with intrinsics.json (back-projected to a cloud first)
  Cloud,      ///< one point cloud (.pcd / .ply)
  Simulated,  ///< an active scan of the built-in simulated orchard: a preset, a view count and a seed
};

[[nodiscard]] std::string kindName(InputKind kind);

/// One step of an item: the run (scan / segment, by input kind), its evaluation, or an export.
struct BatchStep {
  enum class Kind { Scan, Evaluate, Export };
  Kind kind = Kind::Scan;
  std::string format;  ///< Export only: pcd, ply, semantickitti, json, coco, voc, yolo, masks
  /// "scan", "evaluate", "export:coco" — the manifest's spelling.
  [[nodiscard]] std::string name() const;
};

/// One row of the manifest, validated. Paths are absolute (relative ones are taken from the manifest's folder).
/// Threading: a plain value.
struct BatchItem {
  std::size_t index = 0;  ///< position among the manifest's rows (0-based; shards take every N-th)
  std::size_t row = 0;    ///< CSV line number or JSON array index + 1, for messages
  std::string id;
  InputKind kind = InputKind::Session;
  /// Session folder, .bag or cloud: one path; RGB-D frame: colour, depth, intrinsics.json.
  std::vector<std::filesystem::path> inputs;
  std::string rgbdPose;  ///< RGB-D frame: "tx ty tz qx qy qz qw" in the base frame, or empty
  std::string preset;    ///< Simulated only
  int views = 5;         ///< Simulated only
  std::uint64_t seed = 1;
  std::vector<BatchStep> steps;
  std::optional<std::filesystem::path> groundTruth;  ///< scene_gt.json for the evaluate step
  /// Merged (RFC 7386 merge patch) over the batch's base configuration for this item only.
  nlohmann::json configOverrides = nlohmann::json::object();
};

/// A row that cannot run, with the reason; `line()` is the one line a user sees.
struct ManifestProblem {
  std::size_t index = 0;
  std::size_t row = 0;
  std::string id;  ///< empty when the row has none (or it could not be read)
  std::string message;
  std::filesystem::path file;
  /// e.g. "seasons.csv:4 (item b07): unknown step 'segmnt' (known: scan, evaluate, export:FORMAT)".
  [[nodiscard]] std::string line() const;
};

/// The manifest read: the runnable items and the rows that are not (both in row order).
struct Manifest {
  std::filesystem::path file;
  std::size_t rows = 0;  ///< items + problems
  std::vector<BatchItem> items;
  std::vector<ManifestProblem> problems;
};

/// Reads a CSV (header row; columns id, kind, input, steps, gt, seed, views, config) or JSON manifest (docs/batch.md).
/// A bad row becomes a ManifestProblem and the other rows are still read; a file that is missing, unreadable, huge,
/// not CSV or JSON, or whose header has an unknown column throws core::InputError.
[[nodiscard]] Manifest readManifest(const std::filesystem::path& file);

/// Parses manifest text (`file` names it in messages and resolves relative paths from its folder).
[[nodiscard]] Manifest parseManifest(const std::string& text, const std::filesystem::path& file);

/// The CSV `config` cell: "a.b=value;c=value" to a merge-patch object (a value that is valid JSON is taken as JSON,
/// otherwise as a string). Throws core::InputError on a malformed pair.
[[nodiscard]] nlohmann::json parseConfigCell(const std::string& cell);

}  // namespace pomeseg::batch
