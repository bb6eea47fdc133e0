/// @brief The evaluation report: Markdown with the label metrics and PNG plots (class IoU, reliability), written to a
/// folder.
#pragma once

#include "engine/eval/detection_metrics.h"
#include "engine/eval/label_metrics.h"
#include "engine/eval/part_metrics.h"

#include <filesystem>
#include <string>

namespace pomeseg::eval {

/// Writes DIR/report.md, DIR/class_iou.png and (with entropy) DIR/reliability.png; creates DIR.
/// `title` heads the report; `sources` says what was compared (one line each). Every file is
/// written atomically. Throws core::InputError when DIR cannot be written.
/// With `detection`, a section on the apples' sizes and how often the truth lies in their credible intervals; with
/// `parts` (association probabilities given), the parts' calibration: ECE, the reliability table and
/// DIR/association_reliability.png (stated probability against the share right, the diagonal being perfect).
void writeLabelReport(const std::filesystem::path& directory, const LabelMetrics& metrics, const std::string& title,
                      const std::vector<std::string>& sources, const DetectionMetrics* detection = nullptr,
                      const PartAssociationMetrics* parts = nullptr);

}  // namespace pomeseg::eval
