/// @brief Synthetic supervoxel fields (apples seen from one side among leaf patches) for tests and benchmarks.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/perception/supervoxels.h"
#include "engine/segmentation/gpis_model.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pomeseg::segmentation {

struct SyntheticFieldOptions {
  int parts = 500;             ///< total parts (apples' and leaves')
  double leafShare = 0.3;      ///< share of parts that are leaf patches (background)
  double appleSpacing = 0.12;  ///< m between apple centres on a square grid (fixed density)
  double partSpacing = 0.022;  ///< m between part centres on an apple (≈ the VCCS seed)
  int voxelsPerPart = 12;
  double surfaceNoise = 0.0015;  ///< m, along the normal
  double viewDistance = 0.45;    ///< m: the viewpoint sits at +z this far above the apples
  std::uint64_t seed = 7;
};

/// A plane of apples (radius 35–45 mm) seen from +z: each apple's visible cap is cut into parts
/// about `partSpacing` apart; leaf patches (flat, randomly tilted, 2–3 cm) fill the gaps in
/// front of and between the apples. The density per m² is fixed, so more parts means a larger
/// field, as a longer scan of the same trellis would give.
struct SyntheticField {
  perception::PartSet parts;
  core::PointCloud map;                 ///< every part's points (colour: red apples, green leaves)
  std::vector<std::int32_t> partApple;  ///< per part: index into `apples`, or −1 for a leaf
  std::vector<Sphere> apples;
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();
};

[[nodiscard]] SyntheticField makeSyntheticField(const SyntheticFieldOptions& options);

/// Share of apple parts that sit in their apple's main component (the label holding most of that apple's parts), for
/// `assignment` (per part: a label or −1) against the truth `partApple`: whether a chain's state has its apples
/// neither fragmented nor lost to the background.
[[nodiscard]] double appleAccuracy(const std::vector<std::int32_t>& assignment,
                                   const std::vector<std::int32_t>& partApple);

}  // namespace pomeseg::segmentation
