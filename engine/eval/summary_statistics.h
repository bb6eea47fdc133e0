/// @brief meanInterval: a figure over many scenes as mean, 95 % confidence interval, min and max.
#pragma once

#include <cstddef>
#include <vector>

namespace pomeseg::eval {

struct Interval {
  std::size_t n = 0;  ///< finite values summarised
  double mean = 0.0;
  double low = 0.0;  ///< the mean's 95 % confidence interval (Student's t, n − 1 degrees of freedom)
  double high = 0.0;
  double min = 0.0;
  double max = 0.0;
  double sd = 0.0;  ///< sample standard deviation
};

/// The mean of the finite values with its 95 % confidence interval; NaN values (a metric undefined on a scene, e.g. an
/// AUROC without wrong parts) are left out and not counted. One value: the interval is that value. None: all zero.
[[nodiscard]] Interval meanInterval(const std::vector<double>& values);

/// Student's t quantile at 0.975 for `degrees` of freedom (12.71 for 1, 2.09 for 19, → 1.96).
[[nodiscard]] double studentT975(std::size_t degrees);

}  // namespace pomeseg::eval
