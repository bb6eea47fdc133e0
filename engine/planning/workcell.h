/// @brief Workcell files: a real cell's fixed obstacles (floor, walls, boxes, cylinders, spheres) as JSON, the only
/// source of obstacles a real arm backend plans around.
#pragma once

#include "engine/planning/planning_scene.h"

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string>

namespace pomeseg::planning {

/// The file's format name and version.
inline constexpr const char* kWorkcellFormat = "pomeseg-workcell";
inline constexpr int kWorkcellVersion = 1;

/// Reads a workcell (docs/interfaces.md, "Workcell file"): {"format": "pomeseg-workcell", "version": 1,
/// "floor_z": m, "obstacles": [{"type": "box", "centre": [x,y,z], "size": [x,y,z], "rpy_deg": [r,p,y]?,
/// "name": "..."?}, {"type": "cylinder", "a": [..], "b": [..], "radius": r} (a capsule), {"type": "sphere",
/// "centre": [..], "radius": r}]}, metres in the robot's base frame. Throws core::InputError naming the file and
/// the entry at fault (missing, not JSON, another format or a newer version, an unknown key or type, a coordinate
/// that is not finite, a size or radius that is not positive).
[[nodiscard]] PlanningScene readWorkcell(const std::filesystem::path& path);
[[nodiscard]] PlanningScene workcellFromJson(const nlohmann::json& json, const std::string& source);
/// The fixed obstacles of `scene` (its canopy is not part of a workcell) as a workcell document.
[[nodiscard]] nlohmann::json workcellToJson(const PlanningScene& scene);

}  // namespace pomeseg::planning
