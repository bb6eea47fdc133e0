#include "engine/eval/label_report.h"

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace pomeseg::eval {
namespace {

std::string fixed(double v, int digits = 3) {
  if (!std::isfinite(v)) {
    return "n/a";
  }
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

/// A bar chart of `values` in [0, 1] with `labels` under the bars.
cv::Mat barChart(const std::vector<std::string>& labels, const std::vector<double>& values, const std::string& title,
                 const std::string& yLabel) {
  const int width = 120 + 90 * static_cast<int>(std::max<std::size_t>(values.size(), 1));
  const int height = 420;
  const int left = 70;
  const int bottom = height - 70;
  const int top = 50;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar ink(40, 40, 40);
  cv::putText(image, title, {left, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, ink, 1, cv::LINE_AA);
  cv::line(image, {left, top}, {left, bottom}, ink, 1);
  cv::line(image, {left, bottom}, {width - 20, bottom}, ink, 1);
  for (int t = 0; t <= 4; ++t) {
    const int y = bottom - (bottom - top) * t / 4;
    cv::line(image, {left - 4, y}, {width - 20, y}, cv::Scalar(225, 225, 225), 1);
    cv::putText(image, fixed(t / 4.0, 2), {left - 48, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::putText(image, yLabel, {8, top - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const int x0 = left + 20 + 90 * static_cast<int>(i);
    const double v = std::isfinite(values[i]) ? std::clamp(values[i], 0.0, 1.0) : 0.0;
    const int y = bottom - static_cast<int>(std::lround(v * (bottom - top)));
    cv::rectangle(image, {x0, y}, {x0 + 60, bottom}, cv::Scalar(180, 120, 40), cv::FILLED);  // BGR: blue bars
    cv::putText(image, std::isfinite(values[i]) ? fixed(values[i], 2) : "n/a", {x0 + 8, y - 6},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
    cv::putText(image, labels[i].substr(0, 11), {x0, bottom + 22}, cv::FONT_HERSHEY_SIMPLEX, 0.42, ink, 1, cv::LINE_AA);
  }
  return image;
}

void writePng(const std::filesystem::path& path, const cv::Mat& image) {
  io::replaceFileAtomically(path, [&](const std::filesystem::path& tmp) {
    std::vector<unsigned char> bytes;
    if (!cv::imencode(".png", image, bytes)) {
      throw core::InputError(path.string(), "cannot encode the plot");
    }
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      throw core::InputError(path.string(), "cannot write the file");
    }
  });
}

}  // namespace

void writeLabelReport(const std::filesystem::path& directory, const LabelMetrics& m, const std::string& title,
                      const std::vector<std::string>& sources) {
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
  writePng(directory / "class_iou.png", barChart(names, ious, "IoU per class", "IoU"));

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
    writePng(directory / "reliability.png", barChart(binNames, rates, "Error rate per entropy bin", "error rate"));
    md << "\n![Reliability](reliability.png)\n";
  }
  const std::string text = md.str();
  io::replaceFileAtomically(directory / "report.md", [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      throw core::InputError((directory / "report.md").string(), "cannot write the file");
    }
  });
}

}  // namespace pomeseg::eval
