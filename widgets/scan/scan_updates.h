/// @brief What a running scan reports to the GUI thread: a planned move, a captured view, a Gibbs sweep, the outcome.
#pragma once

#include "engine/core/point_cloud.h"
#include "engine/core/point_labels.h"
#include "engine/devices/arm_controller.h"
#include "engine/robot/sawyer.h"
#include "engine/segmentation/segmentation.h"
#include "widgets/view/scene_overlay.h"

#include <QImage>
#include <QString>
#include <QStringList>

#include <Eigen/Geometry>

#include <memory>
#include <vector>

namespace pomeseg::widgets {

/// A planned move, before it is executed: the path timed as the arm will follow it.
struct MovePreviewUpdate {
  int view = 0;  ///< index of the view it moves to
  std::vector<robot::JointVector> path;
  std::vector<double> times;                  ///< s from the start, per joint sample
  std::vector<robot::JointVector> positions;  ///< the timed trajectory's samples
  QString planner;
  double planMs = 0.0;
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();  ///< the view's camera pose
  [[nodiscard]] double duration() const { return times.empty() ? 0.0 : times.back(); }
  /// Joints at `t` s (clamped to the trajectory), linearly between samples.
  [[nodiscard]] robot::JointVector jointsAt(double t) const;
};

/// One captured view, ready to show.
struct ViewUpdate {
  int index = 0;
  QImage color;
  QImage depth;                                 ///< false colour, near = warm
  double depthFar = 1.5;                        ///< m at the depth's far (purple) end
  std::shared_ptr<const core::PointCloud> map;  ///< the registered map so far (colour)
  devices::MoveResult move;                     ///< empty stage for the first view
  int candidates = 0;
  int reachable = 0;
  double posteriorMs = 0.0;
  bool posteriorContinued = false;  ///< the update continued the last view's chains  ///< information mode: the interim
                                    ///< posterior's update (continued from the last view's)
  SceneOverlay overlay;             ///< past frustums, this view's candidates and chosen pose, the arm, the trajectory
};

/// One Gibbs sweep of one chain (chain 0's also carry the parts coloured by the sample, every few sweeps).
struct SweepUpdate {
  int chain = 0;
  int sweep = 0;
  double logJoint = 0.0;
  int components = 0;
  std::shared_ptr<const core::PointCloud> sampleCloud;
  int burnIn = 0;  ///< the run's burn-in sweeps (0: unknown)
};

/// A finished scan, ready to show: the map in each colouring, the apples, the pre-labels for annotating.
struct ScanOutcome {
  std::shared_ptr<const core::PointCloud> map;      ///< filtered map, colour
  std::shared_ptr<const core::PointCloud> context;  ///< the points the colour filter removed (null: not known)
  std::shared_ptr<const core::PointCloud> objects;  ///< coloured by point-estimate object
  std::shared_ptr<const core::PointCloud> entropy;  ///< coloured by part entropy (see entropyMax)
  double entropyMax = 1.0;                          ///< bits at the top of the entropy colour scale
  std::vector<segmentation::AppleEstimate> apples;
  core::PointLabels preLabels;  ///< the point estimate per map point (apple instances = apples' ids + 1, entropy)
  std::vector<std::int32_t> pointPart;  ///< each map point's supervoxel, −1 none
  SceneOverlay overlay;         ///< frustums, each apple's surface coloured by its uncertainty, and its id as a label
  double surfaceStdMax = 0.02;  ///< m at the top of the surfaces' colour scale
  double seconds = 0.0;
  double segmentationSeconds = 0.0;
  bool segmentationContinued = false;  ///< the final sampler continued the scan's streamed posterior
  QStringList warnings;
};

}  // namespace pomeseg::widgets
