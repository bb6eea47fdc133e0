/// @brief PNG plots for reports and experiments: bar charts and line charts (drawn with OpenCV).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace pomeseg::eval {

/// `v` with `digits` decimals, "n/a" when not finite (tables and plot labels).
[[nodiscard]] std::string formatFixed(double v, int digits = 3);

/// Bars of `values` (in [0, 1]; NaN is drawn as "n/a") with `labels` under them.
void writeBarChart(const std::filesystem::path& png, const std::vector<std::string>& labels,
                   const std::vector<double>& values, const std::string& title, const std::string& yLabel);

struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
};

/// Lines with markers, one colour per series, a legend, axes fitted to the data (y from 0).
void writeLineChart(const std::filesystem::path& png, const std::vector<PlotSeries>& series, const std::string& title,
                    const std::string& xLabel, const std::string& yLabel);

}  // namespace pomeseg::eval
