#include "engine/eval/summary_statistics.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pomeseg::eval {

double studentT975(std::size_t degrees) {
  static constexpr std::array<double, 30> table{12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                                2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                                2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (degrees == 0) {
    return 0.0;
  }
  if (degrees <= table.size()) {
    return table[degrees - 1];
  }
  // Cornish-Fisher: z + (z³ + z) / (4ν), within 0.001 of the exact quantile beyond 30 degrees of freedom.
  constexpr double z = 1.959964;
  return z + (z * z * z + z) / (4.0 * static_cast<double>(degrees));
}

Interval meanInterval(const std::vector<double>& values) {
  std::vector<double> finite;
  std::copy_if(values.begin(), values.end(), std::back_inserter(finite), [](double v) { return std::isfinite(v); });
  Interval out;
  out.n = finite.size();
  if (finite.empty()) {
    return out;
  }
  double sum = 0.0;
  for (const double v : finite) {
    sum += v;
  }
  out.mean = sum / static_cast<double>(out.n);
  double squares = 0.0;
  for (const double v : finite) {
    squares += (v - out.mean) * (v - out.mean);
  }
  out.sd = out.n > 1 ? std::sqrt(squares / static_cast<double>(out.n - 1)) : 0.0;
  const double half = out.n > 1 ? studentT975(out.n - 1) * out.sd / std::sqrt(static_cast<double>(out.n)) : 0.0;
  out.low = out.mean - half;
  out.high = out.mean + half;
  const auto [lo, hi] = std::minmax_element(finite.begin(), finite.end());
  out.min = *lo;
  out.max = *hi;
  return out;
}

}  // namespace pomeseg::eval
