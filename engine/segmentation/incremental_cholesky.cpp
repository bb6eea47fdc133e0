#include "engine/segmentation/incremental_cholesky.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace pomeseg::segmentation {

void IncrementalCholesky::reserve(Eigen::Index capacity) {
  if (capacity <= l_.rows()) {
    return;
  }
  const Eigen::Index grown = std::max<Eigen::Index>(capacity, std::max<Eigen::Index>(16, 2 * l_.rows()));
  Eigen::MatrixXd bigger = Eigen::MatrixXd::Zero(grown, grown);
  bigger.topLeftCorner(n_, n_) = l_.topLeftCorner(n_, n_);
  l_.swap(bigger);
}

bool trialAppend(const IncrementalCholesky& chol, const Eigen::MatrixXd& cross, const Eigen::MatrixXd& own,
                 Eigen::MatrixXd& l21, Eigen::MatrixXd& l22) {
  const Eigen::Index n = chol.size();
  Eigen::MatrixXd schur = own;
  if (n > 0) {
    Eigen::MatrixXd solved = cross;  // n×m
    chol.solveLower(solved);
    l21 = solved.transpose();  // m×n
    schur.noalias() -= l21 * solved;
  } else {
    l21.resize(own.rows(), 0);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(schur);
  if (llt.info() != Eigen::Success) {
    return false;
  }
  l22 = llt.matrixL();
  return true;
}

bool IncrementalCholesky::append(const Eigen::MatrixXd& cross, const Eigen::MatrixXd& own) {
  Eigen::MatrixXd l21;
  Eigen::MatrixXd l22;
  if (!trialAppend(*this, cross, own, l21, l22)) {
    return false;
  }
  commit(l21, l22);
  return true;
}

void IncrementalCholesky::commit(const Eigen::MatrixXd& l21, const Eigen::MatrixXd& l22) {
  const Eigen::Index m = l22.rows();
  reserve(n_ + m);
  l_.block(n_, 0, m, n_) = l21;
  l_.block(n_, n_, m, m) = l22.triangularView<Eigen::Lower>();
  l_.block(0, n_, n_, m).setZero();
  n_ += m;
}

void IncrementalCholesky::remove(Eigen::Index start, Eigen::Index count) {
  if (count <= 0) {
    return;
  }
  const Eigen::Index end = start + count;
  const Eigen::Index trailing = n_ - end;
  if (trailing > 0) {
    // L33' L33'ᵀ = L33 L33ᵀ + L32 L32ᵀ: one stable rank-one update (no downdate) per removed column, in place and
    // interleaved by column of L33 — update c at column k needs only column k after the updates before it and its own
    // vector after the columns before k — so each column is read once for all of them.
    Eigen::MatrixXd x = l_.block(end, start, trailing, count);
    auto l33 = l_.block(end, end, trailing, trailing);
    for (Eigen::Index k = 0; k < trailing; ++k) {
      const Eigen::Index tail = trailing - k - 1;
      for (Eigen::Index c = 0; c < count; ++c) {
        const double lkk = l33(k, k);
        const double xk = x(k, c);
        const double r = std::sqrt(lkk * lkk + xk * xk);  // factor entries are O(σ): no overflow, no need for hypot
        const double cosine = r / lkk;
        const double sine = xk / lkk;
        l33(k, k) = r;
        if (tail > 0) {
          auto column = l33.col(k).tail(tail);
          auto vector = x.col(c).tail(tail);
          column = (column + sine * vector) / cosine;
          vector = cosine * vector - sine * column;
        }
      }
    }
    // Shift the rows and columns after the block up and left. Only entries on and below the diagonal move, so the
    // strict upper part stays zero. Column-major: the rows of a column are contiguous, and a column moves to an
    // earlier one that the loop has already emptied.
    double* const data = l_.data();
    const Eigen::Index stride = l_.rows();
    for (Eigen::Index col = 0; col < start; ++col) {
      double* const column = data + col * stride;
      std::copy(column + end, column + n_, column + start);  // upwards within the column: overlap-safe
    }
    for (Eigen::Index j = 0; j < trailing; ++j) {
      const double* const from = data + (end + j) * stride + end + j;
      std::copy(from, from + (trailing - j), data + (start + j) * stride + start + j);
    }
  }
  n_ -= count;
}

void IncrementalCholesky::solveLower(Eigen::Ref<Eigen::MatrixXd> b) const {
  if (n_ > 0) {
    l_.topLeftCorner(n_, n_).triangularView<Eigen::Lower>().solveInPlace(b);
  }
}

void IncrementalCholesky::solveLowerVector(Eigen::Ref<Eigen::VectorXd> b) const {
  if (n_ > 0) {
    l_.topLeftCorner(n_, n_).triangularView<Eigen::Lower>().solveInPlace(b);
  }
}

double IncrementalCholesky::halfLogDet() const {
  double s = 0.0;
  for (Eigen::Index i = 0; i < n_; ++i) {
    s += std::log(l_(i, i));
  }
  return s;
}

}  // namespace pomeseg::segmentation
