/// @brief How the Cloud panel and the status bar write a cloud's figures: counts with the locale's grouping, vectors
/// in metres to 0.1 mm.
#pragma once

#include <QString>

#include <Eigen/Core>

#include <cstdint>

namespace pomeseg::widgets {

/// 1234567 as the locale groups it ("1,234,567").
[[nodiscard]] QString formatCount(std::uint64_t n);
/// "x, y, z" to four decimals.
[[nodiscard]] QString formatVector(const Eigen::Vector3f& v);

}  // namespace pomeseg::widgets
