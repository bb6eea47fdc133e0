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
  const Eigen::Index m = own.rows();
  reserve(n_ + m);
  l_.block(n_, 0, m, n_) = l21;
  l_.block(n_, n_, m, m) = l22;
  l_.block(0, n_, n_, m).setZero();
  n_ += m;
  return true;
}

void IncrementalCholesky::remove(Eigen::Index start, Eigen::Index count) {
  if (count <= 0) {
    return;
  }
  const Eigen::Index end = start + count;
  const Eigen::Index trailing = n_ - end;
  if (trailing > 0) {
    // L33' L33'ᵀ = L33 L33ᵀ + L32 L32ᵀ: one rank-one update per removed column.
    Eigen::MatrixXd l33 = l_.block(end, end, trailing, trailing);
    const Eigen::MatrixXd l32 = l_.block(end, start, trailing, count);
    for (Eigen::Index c = 0; c < count; ++c) {
      Eigen::VectorXd x = l32.col(c);
      for (Eigen::Index k = 0; k < trailing; ++k) {  // the classic stable update (no downdate)
        const double lkk = l33(k, k);
        const double r = std::hypot(lkk, x[k]);
        const double cosine = r / lkk;
        const double sine = x[k] / lkk;
        l33(k, k) = r;
        if (k + 1 < trailing) {
          l33.col(k).tail(trailing - k - 1) =
              (l33.col(k).tail(trailing - k - 1) + sine * x.tail(trailing - k - 1)) / cosine;
          x.tail(trailing - k - 1) = cosine * x.tail(trailing - k - 1) - sine * l33.col(k).tail(trailing - k - 1);
        }
      }
    }
    // Shift the rows and columns after the block up and left.
    l_.block(start, 0, trailing, start) = l_.block(end, 0, trailing, start).eval();  // overlapping: copy first
    l_.block(start, start, trailing, trailing) = l33.triangularView<Eigen::Lower>();
    l_.block(0, start, start, trailing).setZero();
  }
  n_ -= count;
  // Keep the strict upper part of the active block zero (it is never read, but tidy for factor()).
  l_.topLeftCorner(n_, n_).triangularView<Eigen::StrictlyUpper>().setZero();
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
