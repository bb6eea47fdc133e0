// IncrementalCholesky against Eigen's dense LLT of the same matrix: appends, trials, removals.
#include "engine/segmentation/incremental_cholesky.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <random>

namespace pomeseg::segmentation {
namespace {

Eigen::MatrixXd randomSpd(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    a.data()[i] = g(rng);
  }
  return a * a.transpose() / static_cast<double>(n) + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

Eigen::MatrixXd denseFactor(const Eigen::MatrixXd& c) {
  return Eigen::LLT<Eigen::MatrixXd>(c).matrixL();
}

/// Appends c in blocks of `block` rows, the way components grow part by part.
IncrementalCholesky grown(const Eigen::MatrixXd& c, Eigen::Index block) {
  IncrementalCholesky chol;
  for (Eigen::Index start = 0; start < c.rows(); start += block) {
    const Eigen::Index m = std::min(block, c.rows() - start);
    EXPECT_TRUE(chol.append(c.block(0, start, start, m), c.block(start, start, m, m)));
  }
  return chol;
}

Eigen::MatrixXd withoutBlock(const Eigen::MatrixXd& c, Eigen::Index start, Eigen::Index count) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    if (i < start || i >= start + count) {
      keep.push_back(i);
    }
  }
  Eigen::MatrixXd out(static_cast<Eigen::Index>(keep.size()), static_cast<Eigen::Index>(keep.size()));
  for (std::size_t i = 0; i < keep.size(); ++i) {
    for (std::size_t j = 0; j < keep.size(); ++j) {
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = c(keep[i], keep[j]);
    }
  }
  return out;
}

TEST(IncrementalCholesky, BlockAppendsMatchTheDenseFactor) {
  const Eigen::MatrixXd c = randomSpd(40, 1);
  const IncrementalCholesky chol = grown(c, 4);
  ASSERT_EQ(chol.size(), 40);
  EXPECT_LT((Eigen::MatrixXd(chol.factor()) - denseFactor(c)).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(chol.halfLogDet(), 0.5 * std::log(c.determinant()), 1e-9);
}

TEST(IncrementalCholesky, TrialAppendScoresWithoutChangingTheFactor) {
  const Eigen::MatrixXd c = randomSpd(24, 2);
  const IncrementalCholesky chol = grown(c.topLeftCorner(20, 20), 4);
  const Eigen::MatrixXd before = chol.factor();
  Eigen::MatrixXd l21;
  Eigen::MatrixXd l22;
  ASSERT_TRUE(trialAppend(chol, c.topRightCorner(20, 4), c.bottomRightCorner(4, 4), l21, l22));
  EXPECT_EQ(chol.size(), 20);
  EXPECT_EQ(Eigen::MatrixXd(chol.factor()), before);
  const Eigen::MatrixXd full = denseFactor(c);
  EXPECT_LT((l21 - full.bottomLeftCorner(4, 20)).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((l22 - full.bottomRightCorner(4, 4)).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(IncrementalCholesky, RemovingAnyBlockMatchesTheDenseFactorOfWhatIsLeft) {
  const Eigen::MatrixXd c = randomSpd(32, 3);
  for (const Eigen::Index start : {0, 4, 12, 28}) {
    IncrementalCholesky chol = grown(c, 4);
    chol.remove(start, 4);
    const Eigen::MatrixXd rest = withoutBlock(c, start, 4);
    ASSERT_EQ(chol.size(), 28);
    EXPECT_LT((Eigen::MatrixXd(chol.factor()) - denseFactor(rest)).cwiseAbs().maxCoeff(), 1e-10)
        << "block at " << start;
  }
}

TEST(IncrementalCholesky, ManyRemovalsAndAppendsStayAccurate) {
  // A sampler moves parts in and out thousands of times; the updates must not drift.
  const Eigen::MatrixXd c = randomSpd(48, 4);
  std::vector<Eigen::Index> order;  // which original block sits at each position
  IncrementalCholesky chol;
  for (Eigen::Index b = 0; b < 12; ++b) {
    order.push_back(b);
  }
  chol = grown(c, 4);
  std::mt19937 rng(5);
  for (int round = 0; round < 500; ++round) {
    const auto position = static_cast<Eigen::Index>(rng() % order.size());
    const Eigen::Index block = order[static_cast<std::size_t>(position)];
    chol.remove(position * 4, 4);
    order.erase(order.begin() + position);
    // Re-append the same block at the end.
    Eigen::MatrixXd cross(static_cast<Eigen::Index>(order.size()) * 4, 4);
    for (std::size_t k = 0; k < order.size(); ++k) {
      cross.middleRows(static_cast<Eigen::Index>(k) * 4, 4) = c.block(order[k] * 4, block * 4, 4, 4);
    }
    ASSERT_TRUE(chol.append(cross, c.block(block * 4, block * 4, 4, 4)));
    order.push_back(block);
  }
  Eigen::MatrixXd permuted(48, 48);
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (std::size_t j = 0; j < order.size(); ++j) {
      permuted.block(static_cast<Eigen::Index>(i) * 4, static_cast<Eigen::Index>(j) * 4, 4, 4) =
          c.block(order[i] * 4, order[j] * 4, 4, 4);
    }
  }
  EXPECT_LT((Eigen::MatrixXd(chol.factor()) - denseFactor(permuted)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(IncrementalCholesky, RejectsABlockThatIsNotPositiveDefinite) {
  const Eigen::MatrixXd c = randomSpd(8, 6);
  IncrementalCholesky chol = grown(c, 4);
  const Eigen::MatrixXd before = chol.factor();
  // A block identical to the first one (zero noise): the Schur complement is singular.
  EXPECT_FALSE(chol.append(c.topLeftCorner(8, 4),
                           c.topLeftCorner(4, 4) - c.topLeftCorner(4, 4) - Eigen::MatrixXd::Identity(4, 4)));
  EXPECT_EQ(chol.size(), 8);
  EXPECT_EQ(Eigen::MatrixXd(chol.factor()), before);
}

TEST(IncrementalCholesky, RemovingEverythingLeavesAnEmptyFactor) {
  IncrementalCholesky chol = grown(randomSpd(8, 7), 4);
  chol.remove(0, 8);
  EXPECT_EQ(chol.size(), 0);
  EXPECT_EQ(chol.halfLogDet(), 0.0);
  chol.remove(0, 0);  // a no-op, not an error
  EXPECT_EQ(chol.size(), 0);
}

}  // namespace
}  // namespace pomeseg::segmentation
