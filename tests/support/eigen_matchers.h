/// @brief EXPECT_APPROX and friends: Eigen comparisons that print both values when they fail, not just "false".
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace pomeseg::test {

/// The value as text: matrices and vectors row by row (vectors as a row), transforms as their 4×4 matrix.
template <typename T>
std::string eigenText(const T& value) {
  std::ostringstream out;
  const Eigen::IOFormat format(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", "; ", "", "", "[", "]");
  if constexpr (requires {
                  value.matrix();
                  typename T::LinearMatrixType;
                }) {
    out << value.matrix().format(format);
  } else if constexpr (requires {
                         value.coeffs();
                         typename T::Vector3;
                       }) {
    out << "quaternion (x y z w) " << value.coeffs().transpose().format(format);
  } else if constexpr (T::ColsAtCompileTime == 1) {
    out << value.transpose().format(format);
  } else {
    out << value.format(format);
  }
  return out.str();
}

/// gtest predicate-formatters for a.isApprox(b[, precision]).
template <typename A, typename B>
testing::AssertionResult approx(const char* aText, const char* bText, const A& a, const B& b) {
  if (a.isApprox(b)) {
    return testing::AssertionSuccess();
  }
  return testing::AssertionFailure() << aText << " is not approximately " << bText << "\n  " << aText << " = "
                                     << eigenText(a) << "\n  " << bText << " = " << eigenText(b);
}
template <typename A, typename B, typename P>
testing::AssertionResult approxWithin(const char* aText, const char* bText, const char* pText, const A& a, const B& b,
                                      const P& precision) {
  if (a.isApprox(b, precision)) {
    return testing::AssertionSuccess();
  }
  return testing::AssertionFailure() << aText << " is not approximately " << bText << " (relative precision " << pText
                                     << ")\n  " << aText << " = " << eigenText(a) << "\n  " << bText << " = "
                                     << eigenText(b);
}
template <typename A, typename B>
testing::AssertionResult notApprox(const char* aText, const char* bText, const A& a, const B& b) {
  if (!a.isApprox(b)) {
    return testing::AssertionSuccess();
  }
  return testing::AssertionFailure() << aText << " is approximately " << bText << ", expected it to differ\n  " << aText
                                     << " = " << eigenText(a) << "\n  " << bText << " = " << eigenText(b);
}
template <typename A, typename B, typename P>
testing::AssertionResult notApproxWithin(const char* aText, const char* bText, const char* pText, const A& a,
                                         const B& b, const P& precision) {
  if (!a.isApprox(b, precision)) {
    return testing::AssertionSuccess();
  }
  return testing::AssertionFailure() << aText << " is approximately " << bText << " (relative precision " << pText
                                     << "), expected it to differ\n  " << aText << " = " << eigenText(a) << "\n  "
                                     << bText << " = " << eigenText(b);
}

}  // namespace pomeseg::test

/// EXPECT_APPROX(a, b): a.isApprox(b); EXPECT_APPROX_WITHIN(a, b, p): a.isApprox(b, p). Both values print on failure.
#define EXPECT_APPROX(a, b) EXPECT_PRED_FORMAT2(::pomeseg::test::approx, a, b)
#define ASSERT_APPROX(a, b) ASSERT_PRED_FORMAT2(::pomeseg::test::approx, a, b)
#define EXPECT_APPROX_WITHIN(a, b, precision) EXPECT_PRED_FORMAT3(::pomeseg::test::approxWithin, a, b, precision)
#define ASSERT_APPROX_WITHIN(a, b, precision) ASSERT_PRED_FORMAT3(::pomeseg::test::approxWithin, a, b, precision)
#define EXPECT_NOT_APPROX(a, b) EXPECT_PRED_FORMAT2(::pomeseg::test::notApprox, a, b)
#define EXPECT_NOT_APPROX_WITHIN(a, b, precision) EXPECT_PRED_FORMAT3(::pomeseg::test::notApproxWithin, a, b, precision)
