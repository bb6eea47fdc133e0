// Means with their 95 % confidence intervals, as bench quality reports every figure.
#include "engine/eval/summary_statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pomeseg::eval {
namespace {

TEST(MeanInterval, KnownValues) {
  const Interval i = meanInterval({1.0, 2.0, 3.0, 4.0, 5.0});
  EXPECT_EQ(i.n, 5U);
  EXPECT_DOUBLE_EQ(i.mean, 3.0);
  EXPECT_NEAR(i.sd, std::sqrt(2.5), 1e-12);
  const double half = 2.776 * std::sqrt(2.5) / std::sqrt(5.0);  // t(0.975, 4)
  EXPECT_NEAR(i.low, 3.0 - half, 1e-9);
  EXPECT_NEAR(i.high, 3.0 + half, 1e-9);
  EXPECT_DOUBLE_EQ(i.min, 1.0);
  EXPECT_DOUBLE_EQ(i.max, 5.0);
}

TEST(MeanInterval, UndefinedValuesAreLeftOutAndEdgeCasesAreSafe) {
  const Interval i = meanInterval({0.5, std::nan(""), 0.7});
  EXPECT_EQ(i.n, 2U);
  EXPECT_DOUBLE_EQ(i.mean, 0.6);
  const Interval one = meanInterval({0.8});
  EXPECT_DOUBLE_EQ(one.low, 0.8);
  EXPECT_DOUBLE_EQ(one.high, 0.8);
  const Interval none = meanInterval({});
  EXPECT_EQ(none.n, 0U);
  EXPECT_DOUBLE_EQ(none.mean, 0.0);
}

TEST(StudentT, TableAndLargeSamples) {
  EXPECT_NEAR(studentT975(1), 12.706, 1e-3);
  EXPECT_NEAR(studentT975(19), 2.093, 1e-3);
  EXPECT_NEAR(studentT975(60), 2.000, 2e-3);
  EXPECT_NEAR(studentT975(100000), 1.960, 1e-3);
  EXPECT_GT(studentT975(30), studentT975(31));
}

}  // namespace
}  // namespace pomeseg::eval
