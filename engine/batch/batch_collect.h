/// @brief `batch collect`: one table of every item's figures (detection, size, entropy, timings, configuration hash)
/// and a report over one or several batches, overall figures with 95 % confidence intervals.
#pragma once

#include "engine/batch/batch_folder.h"

#include <filesystem>
#include <string>
#include <vector>

namespace pomeseg::batch {

/// One item's row. Figures an item does not have (no evaluate step, a failed item) are NaN. Threading: a plain value.
struct ItemFigures {
  std::string id;
  std::string status;
  std::string kind;
  std::string configSha256;
  std::string host;
  double seconds = 0.0;                 ///< the item's wall time
  double overheadSeconds = 0.0;         ///< outside its steps' processes
  double scanSeconds = 0.0;             ///< the scan step (import included)
  double apples = 0.0;                  ///< predicted apples (apples.json)
  double meanPartEntropy = 0.0;         ///< bits, over the run's parts
  double meanDiameterIntervalMm = 0.0;  ///< mean width of the apples' 90 % diameter intervals
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
  double diameterMaeMm = 0.0;
  double diameterBiasMm = 0.0;
  double centreErrorMm = 0.0;  ///< median over matched apples
  double radiusIn90 = 0.0;     ///< fraction of matched apples whose radius is inside their 90 % interval
  double entropyAuroc = 0.0;
  double ece = 0.0;  ///< expected calibration error of the parts' association probabilities
  double labelAccuracy = 0.0;
  std::string error;
};

/// The rows of every item in `states` (in manifest order) read from OUT's item folders.
[[nodiscard]] std::vector<ItemFigures> collectFigures(const std::filesystem::path& out,
                                                      const std::vector<ItemState>& states);

/// The CSV: a header and one row per item (NaN as an empty cell).
void writeFiguresCsv(const std::filesystem::path& file, const std::vector<ItemFigures>& rows);

/// One batch in a report.
struct CollectedBatch {
  std::string name;  ///< its folder's name
  std::vector<ItemFigures> rows;
};

/// FOLDER/report.md with PNG plots: per batch, the counts by status, overall figures as mean [95 % CI] (min–max)
/// over its items, the configurations used (hash → items), and the items' table; with several batches, a comparison
/// table and plots side by side.
void writeCollectReport(const std::filesystem::path& folder, const std::vector<CollectedBatch>& batches);

}  // namespace pomeseg::batch
