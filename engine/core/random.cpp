#include "engine/core/random.h"

namespace pomeseg::core::detail {
namespace {

/// Φ⁻¹(p) by Newton's method on the normal CDF (erfc), from a good start: used only to fill a table.
double inverseNormalCdf(double p) {
  double x = std::sqrt(-2.0 * std::log(std::min(p, 1.0 - p)));
  x = x - (2.515517 + 0.802853 * x + 0.010328 * x * x) / (1.0 + 1.432788 * x + 0.189269 * x * x + 0.001308 * x * x * x);
  x = p < 0.5 ? -x : x;
  for (int i = 0; i < 60; ++i) {
    const double cdf = 0.5 * std::erfc(-x / std::numbers::sqrt2);
    const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi);
    const double step = (cdf - p) / pdf;
    x -= step;
    if (std::abs(step) < 1e-14) {
      break;
    }
  }
  return x;
}

}  // namespace

const std::array<double, 4097>& normalQuantiles() {
  static const std::array<double, 4097> table = [] {
    std::array<double, 4097> t{};
    for (std::size_t i = 1; i < t.size() - 1; ++i) {
      t[i] = inverseNormalCdf(static_cast<double>(i) / 4096.0);
    }
    t[0] = -INFINITY;
    t[4096] = INFINITY;
    return t;
  }();
  return table;
}

}  // namespace pomeseg::core::detail
