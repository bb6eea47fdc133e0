#include "engine/batch/batch_collect.h"

#include "engine/batch/item_plan.h"
#include "engine/core/error.h"
#include "engine/eval/plot.h"
#include "engine/eval/summary_statistics.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_file.h"
#include "engine/segmentation/segmentation_reader.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace pomeseg::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double number(const json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : kNaN;
}

std::optional<json> readIfThere(const fs::path& file) {
  std::error_code error;
  if (!fs::exists(file, error)) {
    return std::nullopt;
  }
  try {
    return io::readJsonFile(file, 1U << 30U);
  } catch (const core::InputError&) {
    return std::nullopt;
  }
}

/// The run's apples (their count and mean 90 % diameter interval) and its parts' mean entropy, read by the run
/// folder's own reader; a run it refuses leaves the figures NaN.
void readRun(const fs::path& run, ItemFigures& row) {
  segmentation::SegmentationResult result;
  try {
    result = segmentation::readSegmentation(run);
  } catch (const core::InputError&) {
    return;
  }
  row.apples = static_cast<double>(result.apples.size());
  double widths = 0.0;
  for (const segmentation::AppleEstimate& apple : result.apples) {
    widths += 2000.0 * (apple.radiusHigh - apple.radiusLow);
  }
  row.meanDiameterIntervalMm = result.apples.empty() ? kNaN : widths / static_cast<double>(result.apples.size());
  if (result.method != "dp-gpis") {
    return;  // the baseline writes no entropy: the figure stays NaN
  }
  const std::vector<double>& entropy = result.posterior.entropy;
  double sum = 0.0;
  std::size_t n = 0;
  for (const double e : entropy) {
    if (std::isfinite(e)) {
      sum += e;
      ++n;
    }
  }
  row.meanPartEntropy = n > 0 ? sum / static_cast<double>(n) : kNaN;
}

void readEvaluation(const fs::path& file, ItemFigures& row) {
  const auto evaluation = readIfThere(file);
  if (!evaluation || !evaluation->is_object()) {
    return;
  }
  const json& e = *evaluation;
  row.precision = number(e, "precision");
  row.recall = number(e, "recall");
  row.f1 = number(e, "f1");
  row.diameterMaeMm = number(e, "diameter_mae_mm");
  row.diameterBiasMm = number(e, "diameter_bias_mm");
  row.centreErrorMm = number(e, "median_center_error_mm");
  row.entropyAuroc = number(e, "entropy_auroc");
  row.ece = number(e, "ece");
  if (const auto coverage = e.find("interval_coverage"); coverage != e.end() && coverage->is_object()) {
    row.radiusIn90 = number(*coverage, "radius_in_90");
  }
  if (const auto labels = e.find("labels"); labels != e.end() && labels->is_object()) {
    row.labelAccuracy = number(*labels, "accuracy");
  }
}

/// The figures a report summarises: a column name, a title, its unit and its reader.
struct Column {
  const char* name;
  const char* title;
  double ItemFigures::*field;
  int digits;
};

const std::vector<Column>& numericColumns() {
  static const std::vector<Column> columns = {
      {"seconds", "item time (s)", &ItemFigures::seconds, 2},
      {"overhead_seconds", "batch overhead (s)", &ItemFigures::overheadSeconds, 3},
      {"scan_seconds", "scan step (s)", &ItemFigures::scanSeconds, 2},
      {"apples", "apples found", &ItemFigures::apples, 1},
      {"precision", "precision", &ItemFigures::precision, 3},
      {"recall", "recall (>= min visible)", &ItemFigures::recall, 3},
      {"f1", "F1", &ItemFigures::f1, 3},
      {"diameter_mae_mm", "diameter MAE (mm)", &ItemFigures::diameterMaeMm, 2},
      {"diameter_bias_mm", "diameter bias (mm)", &ItemFigures::diameterBiasMm, 2},
      {"centre_error_mm", "median centre error (mm)", &ItemFigures::centreErrorMm, 2},
      {"diameter_interval_mm", "mean 90 % diameter interval (mm)", &ItemFigures::meanDiameterIntervalMm, 2},
      {"radius_in_90", "radius inside its 90 % interval", &ItemFigures::radiusIn90, 3},
      {"mean_part_entropy", "mean part entropy (bits)", &ItemFigures::meanPartEntropy, 3},
      {"entropy_auroc", "entropy AUROC (wrong parts)", &ItemFigures::entropyAuroc, 3},
      {"ece", "ECE (part association)", &ItemFigures::ece, 3},
      {"label_accuracy", "point label accuracy", &ItemFigures::labelAccuracy, 3},
  };
  return columns;
}

std::string csvCell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) {
    return text;
  }
  std::string quoted = "\"";
  for (const char c : text) {
    quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  }
  return quoted + "\"";
}

std::string numberCell(double v) {
  if (!std::isfinite(v)) {
    return {};
  }
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

eval::Interval summarise(const std::vector<ItemFigures>& rows, double ItemFigures::*field, bool doneOnly = true) {
  std::vector<double> values;
  for (const ItemFigures& row : rows) {
    if (!doneOnly || row.status == "done") {
      values.push_back(row.*field);
    }
  }
  return eval::meanInterval(values);
}

std::string intervalText(const eval::Interval& i, int digits) {
  if (i.n == 0) {
    return "n/a";
  }
  return eval::formatFixed(i.mean, digits) + " [" + eval::formatFixed(i.low, digits) + ", " +
         eval::formatFixed(i.high, digits) + "] (" + eval::formatFixed(i.min, digits) + "–" +
         eval::formatFixed(i.max, digits) + ", n = " + std::to_string(i.n) + ")";
}

}  // namespace

std::vector<ItemFigures> collectFigures(const fs::path& out, const std::vector<ItemState>& states) {
  std::vector<ItemFigures> rows;
  for (const ItemState& state : states) {
    ItemFigures row;
    row.id = state.id;
    row.status = statusName(state.status);
    row.error = state.status == ItemStatus::Done ? std::string() : state.message;
    for (const Column& column : numericColumns()) {
      row.*column.field = kNaN;
    }
    if (state.provenance) {
      const Provenance& p = *state.provenance;
      row.kind = p.kind;
      row.configSha256 = p.configSha256;
      row.host = p.host;
      row.seconds = p.seconds;
      row.overheadSeconds = std::max(0.0, p.seconds - p.stepSeconds);
      const auto scan = p.stepTimes.find("scan");
      row.scanSeconds = scan != p.stepTimes.end() ? scan->second : kNaN;
    }
    if (state.status == ItemStatus::Done || state.status == ItemStatus::Stale) {
      const fs::path folder = itemFolder(out, state.id);
      readRun(folder / item_files::kRun, row);
      readEvaluation(folder / item_files::kEvaluation, row);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

void writeFiguresCsv(const fs::path& file, const std::vector<ItemFigures>& rows) {
  std::ostringstream out;
  out << "id,status,kind,config_sha256,host";
  for (const Column& column : numericColumns()) {
    out << ',' << column.name;
  }
  out << ",error\n";
  for (const ItemFigures& row : rows) {
    out << csvCell(row.id) << ',' << row.status << ',' << row.kind << ',' << row.configSha256 << ','
        << csvCell(row.host);
    for (const Column& column : numericColumns()) {
      out << ',' << numberCell(row.*column.field);
    }
    out << ',' << csvCell(row.error) << '\n';
  }
  io::writeTextFile(file, out.str());
}

void writeCollectReport(const fs::path& folder, const std::vector<CollectedBatch>& batches) {
  fs::create_directories(folder);
  std::ostringstream md;
  md << "# Batch report\n\n";
  md << "Figures are the mean over a batch's done items with its 95 % confidence interval (Student's t), then the "
        "min–max and the number of items that have the figure. Detection figures count apples at least as visible "
        "as each item's evaluate step asked (default 25 %).\n\n";

  if (batches.size() > 1) {
    md << "## Comparison\n\n| figure |";
    for (const CollectedBatch& batch : batches) {
      md << ' ' << batch.name << " |";
    }
    md << "\n|---|";
    for (std::size_t b = 0; b < batches.size(); ++b) {
      md << "---|";
    }
    md << '\n';
    for (const Column& column : numericColumns()) {
      md << "| " << column.title << " |";
      for (const CollectedBatch& batch : batches) {
        md << ' ' << intervalText(summarise(batch.rows, column.field), column.digits) << " |";
      }
      md << '\n';
    }
    md << '\n';
    for (const char* figure : {"f1", "diameter_mae_mm", "seconds"}) {
      for (const Column& column : numericColumns()) {
        if (std::string(column.name) != figure) {
          continue;
        }
        std::vector<eval::PlotSeries> series;
        for (const CollectedBatch& batch : batches) {
          eval::PlotSeries s{batch.name, {}, {}};
          for (std::size_t i = 0; i < batch.rows.size(); ++i) {
            if (std::isfinite(batch.rows[i].*column.field)) {
              s.x.push_back(static_cast<double>(i));
              s.y.push_back(batch.rows[i].*column.field);
            }
          }
          series.push_back(std::move(s));
        }
        const std::string png = std::string("compare_") + column.name + ".png";
        eval::writeLineChart(folder / png, series, std::string(column.title) + " per item", "item (manifest order)",
                             column.title);
        md << "![" << column.title << "](" << png << ")\n\n";
      }
    }
  }

  for (std::size_t b = 0; b < batches.size(); ++b) {
    const CollectedBatch& batch = batches[b];
    std::map<std::string, std::size_t> byStatus;
    std::map<std::string, std::size_t> byConfig;
    for (const ItemFigures& row : batch.rows) {
      ++byStatus[row.status];
      if (!row.configSha256.empty()) {
        ++byConfig[row.configSha256];
      }
    }
    md << "## " << batch.name << "\n\n" << batch.rows.size() << " items:";
    for (const auto& [status, n] : byStatus) {
      md << ' ' << n << ' ' << status << ';';
    }
    md << "\n\nConfigurations (SHA-256 of the effective configuration → items):";
    for (const auto& [hash, n] : byConfig) {
      md << " `" << hash.substr(0, 12) << "` → " << n << ';';
    }
    md << "\n\n| figure | mean [95 % CI] (min–max, n) |\n|---|---|\n";
    for (const Column& column : numericColumns()) {
      md << "| " << column.title << " | " << intervalText(summarise(batch.rows, column.field), column.digits) << " |\n";
    }
    const std::string prefix = "batch" + std::to_string(b + 1) + "_";
    std::vector<std::string> labels;
    std::vector<double> f1;
    std::vector<double> recall;
    for (const ItemFigures& row : batch.rows) {
      labels.push_back(row.id);
      f1.push_back(row.f1);
      recall.push_back(row.recall);
    }
    if (!batch.rows.empty()) {
      eval::writeBarChart(folder / (prefix + "f1.png"), labels, f1, batch.name + ": F1 per item", "F1");
      eval::writeBarChart(folder / (prefix + "recall.png"), labels, recall, batch.name + ": recall per item", "recall");
      md << "\n![F1 per item](" << prefix << "f1.png)\n![recall per item](" << prefix << "recall.png)\n";
    }
    md << "\n| item | status | s | apples | P | R | F1 | diameter MAE mm | entropy | error |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const ItemFigures& row : batch.rows) {
      md << "| " << row.id << " | " << row.status << " | " << eval::formatFixed(row.seconds, 1) << " | "
         << eval::formatFixed(row.apples, 0) << " | " << eval::formatFixed(row.precision, 2) << " | "
         << eval::formatFixed(row.recall, 2) << " | " << eval::formatFixed(row.f1, 2) << " | "
         << eval::formatFixed(row.diameterMaeMm, 1) << " | " << eval::formatFixed(row.meanPartEntropy, 3) << " | "
         << row.error << " |\n";
    }
    md << '\n';
  }
  io::writeTextFile(folder / "report.md", md.str());
}

}  // namespace pomeseg::batch
