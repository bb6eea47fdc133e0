/// @brief Label transfer between two scans of the same trellis: align one map to the other (ICP from a rough
/// alignment) and propose each point the labels of its aligned neighbours, with the uncertainty to review them by.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"
#include "engine/core/pose.h"

#include <stop_token>
#include <string>

namespace pomeseg::annotation {

struct LabelTransferOptions {
  /// The labelled map's pose in the target's frame to start from: identity when both scans share the arm's base
  /// frame (the same robot, the same place), or a user's rough alignment.
  core::Pose initial = core::Pose::Identity();
  /// m: a target point takes the labels of the labelled points within this of it (after alignment); none: unlabelled.
  double radius = 0.008;
  /// How far the rough alignment may be off: the first ICP stage's correspondence distance (m) and the largest
  /// correction accepted (m, rad).
  double maxOffset = 0.06;
  double maxRotation = 0.26;  ///< 15°
};

struct LabelTransfer {
  core::Pose alignment = core::Pose::Identity();  ///< the labelled map's pose in the target's frame, refined
  bool aligned = false;                           ///< ICP's refinement was accepted (else: the initial alignment)
  std::string decision;                           ///< why it was or was not
  double rmsResidual = 0.0;                       ///< m, of ICP's inliers
  double inlierRatio = 0.0;
  /// Per target point: the majority (class, instance) of the labelled points within the radius, its entropy (bits)
  /// over the labels found there — 0 where they agree, high on boundaries — for review by entropy.
  core::PointLabels suggestions;
  std::size_t labelled = 0;  ///< target points given a label
};

/// Transfers `labels` of `source` to the points of `target` (docs/labels.md, "Label transfer between scans"). Throws
/// core::InputError when the labels do not match the source or a map is empty; core::Cancelled on a stop request.
[[nodiscard]] LabelTransfer transferLabels(const core::PointCloud& source, const core::PointLabels& labels,
                                           const core::PointCloud& target, const LabelTransferOptions& options = {},
                                           const std::stop_token& stop = {});

}  // namespace pomeseg::annotation
