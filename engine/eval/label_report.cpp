#include "engine/eval/label_report.h"

#include "engine/core/error.h"
#include "engine/eval/plot.h"
#include "engine/io/atomic_file.h"

#include <cmath>
#include <sstream>

namespace pomeseg::eval {
namespace {

std::string fixed(double v, int digits = 3) {
  return formatFixed(v, digits);
}

}  // namespace

void writeLabelReport(const std::filesystem::path& directory, const LabelMetrics& m, const std::string& title,
                      const std::vector<std::string>& sources, const DetectionMetrics* detection,
                      const PartAssociationMetrics* parts) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec || !std::filesystem::is_directory(directory)) {
    throw core::InputError(directory.string(), "cannot create the report folder" + (ec ? ": " + ec.message() : ""));
  }
  std::vector<std::string> names;
  std::vector<double> ious;
  for (const auto& c : m.classes) {
    names.push_back(c.name);
    ious.push_back(c.iou);
  }
  writeBarChart(directory / "class_iou.png", names, ious, "IoU per class", "IoU");

  std::ostringstream md;
  md << "# " << title << "\n\n";
  for (const auto& s : sources) {
    md << "- " << s << "\n";
  }
  md << "\n" << m.points << " points compared (" << m.ignored << " unlabelled in the ground truth, ignored).\n\n";
  md << "## Classes\n\n| class | IoU | true positive | false positive | false negative |\n|---|---|---|---|---|\n";
  for (const auto& c : m.classes) {
    md << "| " << c.name << " | " << fixed(c.iou) << " | " << c.truePositive << " | " << c.falsePositive << " | "
       << c.falseNegative << " |\n";
  }
  md << "\nMean IoU " << fixed(m.meanIoU) << " (over the classes present), accuracy " << fixed(m.accuracy) << ".\n\n";
  md << "![IoU per class](class_iou.png)\n\n";
  md << "## Instances\n\n| metric | value |\n|---|---|\n";
  md << "| true instances | " << m.instancesTrue << " |\n| predicted instances | " << m.instancesPredicted << " |\n";
  md << "| matched (IoU > 0.5) | " << m.instancesMatched << " |\n";
  md << "| panoptic quality PQ | " << fixed(m.panopticQuality) << " |\n";
  md << "| segmentation quality SQ (matched-instance IoU) | " << fixed(m.segmentationQuality) << " |\n";
  md << "| recognition quality RQ | " << fixed(m.recognitionQuality) << " |\n";
  md << "| adjusted Rand index | " << fixed(m.adjustedRandIndex) << " |\n\n";
  if (m.hasEntropy) {
    md << "## Entropy calibration\n\nA point is wrong when its class is wrong, or when it is an instance point "
          "outside the predicted instance matched to its true one: "
       << m.wrongPoints << " of " << m.points << ". Entropy AUROC (wrong vs right): " << fixed(m.entropyAuroc)
       << ".\n\n| entropy (bits) | points | error rate | mean entropy |\n|---|---|---|---|\n";
    std::vector<std::string> binNames;
    std::vector<double> rates;
    for (const auto& b : m.reliability) {
      md << "| " << fixed(b.low, 2) << "–" << fixed(b.high, 2) << " | " << b.points << " | " << fixed(b.errorRate)
         << " | " << fixed(b.meanEntropy) << " |\n";
      binNames.push_back(fixed(b.low, 2) + "-" + fixed(b.high, 2));
      rates.push_back(b.points > 0 ? b.errorRate : std::numeric_limits<double>::quiet_NaN());
    }
    writeBarChart(directory / "reliability.png", binNames, rates, "Error rate per entropy bin", "error rate");
    md << "\n![Reliability](reliability.png)\n";
  }
  if (detection != nullptr) {
    md << "\n## Apple sizes\n\n"
       << detection->matches.size() << " matched apples: diameter MAE " << fixed(detection->diameterMae * 1000, 2)
       << " mm, bias " << fixed(detection->diameterBias * 1000, 2) << " mm.\n";
    if (detection->intervalMatches > 0) {
      md << "\nCredible intervals over " << detection->intervalMatches
         << " apples (a calibrated posterior holds the truth 90 % and 50 % of the time):\n\n"
         << "| interval | true radius inside | true centre coordinates inside |\n|---|---|---|\n"
         << "| 90 % | " << fixed(100 * detection->radiusCoverage90, 1) << " % | "
         << fixed(100 * detection->centreCoverage90, 1) << " % |\n"
         << "| 50 % | " << fixed(100 * detection->radiusCoverage50, 1) << " % | "
         << fixed(100 * detection->centreCoverage50, 1) << " % |\n";
    }
  }
  if (parts != nullptr && std::isfinite(parts->ece)) {
    md << "\n## Part associations\n\nThe posterior's probability of each part's association against how often "
          "it was right: expected calibration error "
       << fixed(parts->ece) << " over " << parts->parts << " parts.\n\n| stated | parts | mean stated | right |\n"
       << "|---|---|---|---|\n";
    PlotSeries stated{"parts", {}, {}};
    PlotSeries diagonal{"perfectly calibrated", {0.0, 1.0}, {0.0, 1.0}};
    for (const auto& b : parts->reliability) {
      md << "| " << fixed(b.low, 1) << "–" << fixed(b.high, 1) << " | " << b.parts << " | "
         << (b.parts > 0 ? fixed(b.meanConfidence) : std::string("–")) << " | "
         << (b.parts > 0 ? fixed(b.accuracy) : std::string("–")) << " |\n";
      if (b.parts > 0) {
        stated.x.push_back(b.meanConfidence);
        stated.y.push_back(b.accuracy);
      }
    }
    writeLineChart(directory / "association_reliability.png", {stated, diagonal}, "Association reliability",
                   "stated probability", "share right");
    md << "\n![Association reliability](association_reliability.png)\n";
  }
  io::writeTextFile(directory / "report.md", md.str());
}

}  // namespace pomeseg::eval
