#include "engine/eval/plot.h"

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

namespace pomeseg::eval {
namespace {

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
    cv::putText(image, formatFixed(t / 4.0, 2), {left - 48, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::putText(image, yLabel, {8, top - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const int x0 = left + 20 + 90 * static_cast<int>(i);
    const double v = std::isfinite(values[i]) ? std::clamp(values[i], 0.0, 1.0) : 0.0;
    const int y = bottom - static_cast<int>(std::lround(v * (bottom - top)));
    cv::rectangle(image, {x0, y}, {x0 + 60, bottom}, cv::Scalar(180, 120, 40), cv::FILLED);  // BGR: blue bars
    cv::putText(image, std::isfinite(values[i]) ? formatFixed(values[i], 2) : "n/a", {x0 + 8, y - 6},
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

/// Colours of the series (BGR), colour-blind safe (Okabe-Ito).
constexpr std::array<std::array<int, 3>, 6> kSeriesColours{
    {{178, 114, 0}, {0, 94, 213}, {115, 158, 0}, {167, 121, 204}, {0, 159, 230}, {66, 228, 240}}};

}  // namespace

std::string formatFixed(double v, int digits) {
  if (!std::isfinite(v)) {
    return "n/a";
  }
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

void writeBarChart(const std::filesystem::path& png, const std::vector<std::string>& labels,
                   const std::vector<double>& values, const std::string& title, const std::string& yLabel) {
  writePng(png, barChart(labels, values, title, yLabel));
}

void writeLineChart(const std::filesystem::path& png, const std::vector<PlotSeries>& series, const std::string& title,
                    const std::string& xLabel, const std::string& yLabel) {
  double xMin = std::numeric_limits<double>::infinity();
  double xMax = -xMin;
  double yMax = 0.0;
  for (const auto& s : series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xMin = std::min(xMin, s.x[i]);
        xMax = std::max(xMax, s.x[i]);
        yMax = std::max(yMax, s.y[i]);
      }
    }
  }
  if (!(xMax >= xMin)) {
    xMin = 0.0;
    xMax = 1.0;
  }
  if (xMax == xMin) {
    xMax = xMin + 1.0;
  }
  yMax = yMax > 0.0 ? yMax * 1.1 : 1.0;
  const int width = 720;
  const int height = 460;
  const int left = 80;
  const int right = width - 170;
  const int top = 50;
  const int bottom = height - 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar ink(40, 40, 40);
  const auto px = [&](double x) {
    return left + static_cast<int>(std::lround((x - xMin) / (xMax - xMin) * (right - left)));
  };
  const auto py = [&](double y) { return bottom - static_cast<int>(std::lround(y / yMax * (bottom - top))); };
  cv::putText(image, title, {left, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, ink, 1, cv::LINE_AA);
  for (int t = 0; t <= 5; ++t) {
    const double y = yMax * t / 5.0;
    cv::line(image, {left, py(y)}, {right, py(y)}, cv::Scalar(225, 225, 225), 1);
    cv::putText(image, formatFixed(y, yMax < 10 ? 2 : 0), {8, py(y) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1,
                cv::LINE_AA);
    const double x = xMin + (xMax - xMin) * t / 5.0;
    cv::putText(image, formatFixed(x, std::abs(xMax) < 1.0 ? 3 : 1), {px(x) - 14, bottom + 20},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::line(image, {left, top}, {left, bottom}, ink, 1);
  cv::line(image, {left, bottom}, {right, bottom}, ink, 1);
  cv::putText(image, xLabel, {(left + right) / 2 - 40, height - 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1,
              cv::LINE_AA);
  cv::putText(image, yLabel, {8, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& c = kSeriesColours[k % kSeriesColours.size()];
    const cv::Scalar colour(c[0], c[1], c[2]);
    const auto& s = series[k];
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        continue;
      }
      const cv::Point p(px(s.x[i]), py(s.y[i]));
      cv::circle(image, p, 4, colour, cv::FILLED, cv::LINE_AA);
      if (i > 0 && std::isfinite(s.x[i - 1]) && std::isfinite(s.y[i - 1])) {
        cv::line(image, {px(s.x[i - 1]), py(s.y[i - 1])}, p, colour, 2, cv::LINE_AA);
      }
    }
    const int ly = top + 10 + 22 * static_cast<int>(k);
    cv::line(image, {right + 12, ly}, {right + 36, ly}, colour, 2, cv::LINE_AA);
    cv::putText(image, s.name.substr(0, 18), {right + 42, ly + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.42, ink, 1, cv::LINE_AA);
  }
  writePng(png, image);
}

}  // namespace pomeseg::eval
