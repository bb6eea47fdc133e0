/// @brief Log-space helpers the sampler's moves share: log Γ without a global, and log Σ exp.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <math.h>
#include <vector>

namespace pomeseg::segmentation {

/// log Γ(x). std::lgamma writes the global `signgam`, a data race between the chains' threads (ThreadSanitizer
/// found it); lgamma_r returns the sign instead.
[[nodiscard]] inline double logGamma(double x) {
  int sign = 0;
  return ::lgamma_r(x, &sign);
}

/// log Σ exp(vᵢ), without overflow; −∞ for an empty or all −∞ input.
[[nodiscard]] inline double logSumExp(const std::vector<double>& v) {
  const double m = v.empty() ? -std::numeric_limits<double>::infinity() : *std::max_element(v.begin(), v.end());
  if (!std::isfinite(m)) {
    return m;
  }
  double s = 0.0;
  for (const double x : v) {
    s += std::exp(x - m);
  }
  return m + std::log(s);
}

}  // namespace pomeseg::segmentation
