/// @brief The evaluation report: Markdown with the label metrics and PNG plots (class IoU, reliability), written to a
/// folder.
#pragma once

#include "engine/eval/label_metrics.h"

#include <filesystem>
#include <string>

namespace pomeseg::eval {

/// Writes DIR/report.md, DIR/class_iou.png and (with entropy) DIR/reliability.png; creates DIR.
/// `title` heads the report; `sources` says what was compared (one line each). Every file is
/// written atomically. Throws core::InputError when DIR cannot be written.
void writeLabelReport(const std::filesystem::path& directory, const LabelMetrics& metrics, const std::string& title,
                      const std::vector<std::string>& sources);

}  // namespace pomeseg::eval
