/// @brief solveHingeQp: ADMM for a convex quadratic plus weighted hinge penalties inside a box (TrajOpt's convex
/// subproblem).
#pragma once

#include <Eigen/Core>

namespace pomeseg::planning {

/// minimise ½xᵀPx + qᵀx + Σᵢ wᵢ·max(0, bᵢ − gᵢᵀx)  subject to lo ≤ x ≤ hi,
/// with P positive semi-definite, rows gᵢ of G, weights w ≥ 0.
struct HingeQp {
  Eigen::MatrixXd p;
  Eigen::VectorXd q;
  Eigen::MatrixXd g;  ///< m × n
  Eigen::VectorXd b;
  Eigen::VectorXd w;
  Eigen::VectorXd lo;
  Eigen::VectorXd hi;
};

struct HingeQpOptions {
  double rho = 1.0;
  int maxIterations = 400;
  double tolerance = 1e-6;  ///< primal and dual residuals (∞-norm)
};

struct HingeQpSolution {
  Eigen::VectorXd x;
  int iterations = 0;
  bool converged = false;
  [[nodiscard]] static double objective(const HingeQp& problem, const Eigen::VectorXd& x);
};

/// ADMM with the splitting z₁ = Gx (hinge prox in closed form) and z₂ = x (box projection);
/// the x-update's matrix P + ρ(GᵀG + I) is factorised once. Starts from `x0`.
/// Threading: pure function.
[[nodiscard]] HingeQpSolution solveHingeQp(const HingeQp& problem, const Eigen::VectorXd& x0,
                                           const HingeQpOptions& options = {});

}  // namespace pomeseg::planning
