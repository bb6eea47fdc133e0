/// @brief IncrementalCholesky: a Cholesky factor that grows by blocks and shrinks by rank-one updates.
#pragma once

#include <Eigen/Core>

#include <cstddef>

namespace pomeseg::segmentation {

/// The lower factor L of C = L Lᵀ for a covariance that gains and loses blocks of rows/columns
/// (the observations of one part). Appending m rows costs O(n² m); removing a block costs
/// O(t² m) (t = rows after it) by stable rank-one *updates* of the trailing factor; a trial append
/// scores a block without changing the factor. Storage grows geometrically.
///
/// Threading: not thread-safe; one per GP component, used by one sampler chain.
class IncrementalCholesky {
 public:
  IncrementalCholesky() = default;

  [[nodiscard]] Eigen::Index size() const { return n_; }
  /// The factor's current n×n block (lower triangular).
  [[nodiscard]] auto factor() const { return l_.topLeftCorner(n_, n_); }

  /// Appends rows/columns B: `cross` = C(A, B) (n×m), `own` = C(B, B) (m×m, symmetric positive
  /// definite with the noise on its diagonal). Returns false (and changes nothing) if the
  /// Schur complement is not positive definite.
  bool append(const Eigen::MatrixXd& cross, const Eigen::MatrixXd& own);
  /// Appends the block a successful trialAppend against this factor (unchanged since) computed: L21 (m×n), L22.
  void commit(const Eigen::MatrixXd& l21, const Eigen::MatrixXd& l22);

  /// Removes `count` rows/columns starting at `start`.
  void remove(Eigen::Index start, Eigen::Index count);

  /// Solves L x = b in place (b has size() rows).
  void solveLower(Eigen::Ref<Eigen::MatrixXd> b) const;
  void solveLowerVector(Eigen::Ref<Eigen::VectorXd> b) const;

  /// Σ log Lᵢᵢ (half the log-determinant of C).
  [[nodiscard]] double halfLogDet() const;

  void clear() { n_ = 0; }

 private:
  void reserve(Eigen::Index capacity);
  Eigen::MatrixXd l_;
  Eigen::Index n_ = 0;
};

/// A trial block against an existing factor, without committing: L21 = (L⁻¹ C(A,B))ᵀ and
/// L22 = chol(C(B,B) − L21 L21ᵀ). Returns false when the Schur complement is not positive definite.
bool trialAppend(const IncrementalCholesky& chol, const Eigen::MatrixXd& cross, const Eigen::MatrixXd& own,
                 Eigen::MatrixXd& l21, Eigen::MatrixXd& l22);

}  // namespace pomeseg::segmentation
