/// @brief The JSON and text of detection and calibration metrics, as `evaluate` and `bench quality` print them (one
/// writer for both).
#pragma once

#include "engine/eval/detection_metrics.h"
#include "engine/eval/part_metrics.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace pomeseg::cli {

/// The per-visibility detection figures as JSON rows (errors in mm; NaN becomes null).
[[nodiscard]] inline nlohmann::json detectionBinsJson(const eval::DetectionMetrics& m) {
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& bin : m.bins) {
    bins.push_back({{"visible", {bin.low, bin.high}},
                    {"truths", bin.truths},
                    {"matched", bin.matched},
                    {"recall", bin.recall},
                    {"f1", bin.f1},
                    {"median_center_error_mm", bin.medianCentreError * 1000},
                    {"median_radius_error_mm", bin.medianRadiusError * 1000},
                    {"diameter_mae_mm", bin.diameterMae * 1000},
                    {"diameter_bias_mm", bin.diameterBias * 1000}});
  }
  return bins;
}

/// " 0.95->0.88 (1805)" per non-empty bin of a reliability diagram: stated probability, share right, parts.
[[nodiscard]] inline std::string calibrationBinsText(const std::vector<eval::CalibrationBin>& bins) {
  std::string out;
  char cell[64];
  for (const auto& b : bins) {
    if (b.parts > 0) {
      std::snprintf(cell, sizeof cell, " %.2f->%.2f (%zu)", b.meanConfidence, b.accuracy, b.parts);
      out += cell;
    }
  }
  return out;
}

/// The figures every detection report carries: counts of predictions, precision / recall / F1 (≥ the visibility
/// threshold and over every apple), the bins, and the centre, radius and diameter errors (mm).
[[nodiscard]] inline nlohmann::json detectionJson(const eval::DetectionMetrics& m) {
  return {{"predictions", m.predictions},
          {"precision", m.precision},
          {"recall", m.recall},
          {"f1", m.f1},
          {"recall_all", m.recallAll},
          {"f1_all", m.f1All},
          {"bins", detectionBinsJson(m)},
          {"median_center_error_mm", m.medianCentreError * 1000},
          {"median_radius_error_mm", m.medianRadiusError * 1000},
          {"diameter_mae_mm", m.diameterMae * 1000},
          {"diameter_bias_mm", m.diameterBias * 1000},
          {"interval_coverage", m.intervalMatches == 0 ? nlohmann::json(nullptr)
                                                       : nlohmann::json{{"apples", m.intervalMatches},
                                                                        {"radius_in_90", m.radiusCoverage90},
                                                                        {"radius_in_50", m.radiusCoverage50},
                                                                        {"centre_in_90", m.centreCoverage90},
                                                                        {"centre_in_50", m.centreCoverage50}}}};
}

}  // namespace pomeseg::cli
