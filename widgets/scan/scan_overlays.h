/// @brief What the 3D view draws over a scan: the arm's links, past camera frustums and the camera's path, the map
/// coloured per part.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/pose.h"
#include "engine/robot/sawyer.h"
#include "widgets/view/scene_overlay.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace pomeseg::widgets {

/// The arm at `joints`: its links as thick centre lines and its collision capsules as solid volumes (the live arm grey,
/// a preview's ghost in its colour).
/// `volumes` false: the centre lines only.
[[nodiscard]] SceneOverlay armLinks(const robot::JointVector& joints, core::Rgb8 color = {120, 130, 145},
                                    bool volumes = true);

/// Camera frustums of the past views (white) and the camera's path along the joint path `path` (cyan).
[[nodiscard]] SceneOverlay viewsOverlay(const std::vector<core::Pose>& cameras,
                                        const std::vector<robot::JointVector>& path);

/// A copy of `map` coloured per point by its part's colour (`partColors[pointPart[i]]`); points in no part, or in a
/// part without a colour, are dark grey.
[[nodiscard]] std::shared_ptr<const core::PointCloud> colouredByPart(const core::PointCloud& map,
                                                                     const std::vector<std::int32_t>& pointPart,
                                                                     const std::vector<core::Rgb8>& partColors);

}  // namespace pomeseg::widgets
