/// @brief Label-based metrics: per-class IoU, panoptic quality, matched-instance IoU, adjusted Rand index, entropy
/// calibration.
#pragma once

#include "engine/core/point_labels.h"

#include <string>
#include <vector>

namespace pomeseg::eval {

struct ClassIoU {
  std::uint16_t id = 0;
  std::string name;
  std::size_t truePositive = 0, falsePositive = 0, falseNegative = 0;
  double iou = 0.0;  ///< NaN when the class is in neither labelling
};

/// One bin of the reliability table: points whose entropy falls in [low, high).
struct ReliabilityBin {
  double low = 0.0, high = 0.0;
  std::size_t points = 0;
  double errorRate = 0.0;    ///< share of these points labelled wrongly
  double meanEntropy = 0.0;  ///< bits
};

struct LabelMetrics {
  std::size_t points = 0;  ///< compared (ground truth not "unlabelled")
  std::size_t ignored = 0;
  std::vector<ClassIoU> classes;  ///< every class of the table except 0, in table order
  double meanIoU = 0.0;           ///< over the classes present in either labelling
  double accuracy = 0.0;          ///< share of points with the right class
  // Instances of "things" classes (apples): a match is a same-class pair with IoU > 0.5.
  std::size_t instancesTrue = 0, instancesPredicted = 0, instancesMatched = 0;
  double panopticQuality = 0.0;      ///< PQ = SQ × RQ over things
  double segmentationQuality = 0.0;  ///< SQ: mean IoU of the matches
  double recognitionQuality = 0.0;   ///< RQ: TP / (TP + FP/2 + FN/2)
  double matchedInstanceIoU = 0.0;   ///< = SQ (named as in the instance literature)
  double adjustedRandIndex = 0.0;    ///< of the (class, instance) partitions of the compared points
  // Entropy calibration (when the prediction has entropy): is a point wrong (wrong class, or
  // an instance point not in the instance matched to its true one)?
  bool hasEntropy = false;
  double entropyAuroc = 0.0;  ///< NaN when all points are right or all wrong
  std::vector<ReliabilityBin> reliability;
  std::size_t wrongPoints = 0;
};

/// Compares `predicted` with `truth` point by point (same order, same size: throws
/// core::InputError otherwise). Ground-truth class 0 ("unlabelled") points are ignored.
[[nodiscard]] LabelMetrics evaluateLabels(const core::PointLabels& predicted, const core::PointLabels& truth,
                                          const core::ClassTable& table, int reliabilityBins = 10);

}  // namespace pomeseg::eval
