#include "engine/planning/hinge_qp.h"

#include <Eigen/Cholesky>

#include <algorithm>

namespace pomeseg::planning {

double HingeQpSolution::objective(const HingeQp& problem, const Eigen::VectorXd& x) {
  double value = 0.5 * x.dot(problem.p * x) + problem.q.dot(x);
  if (problem.g.rows() > 0) {
    const Eigen::VectorXd slack = problem.b - problem.g * x;
    value += problem.w.dot(slack.cwiseMax(0.0));
  }
  return value;
}

HingeQpSolution solveHingeQp(const HingeQp& problem, const Eigen::VectorXd& x0, const HingeQpOptions& options) {
  const Eigen::Index n = problem.q.size();
  const Eigen::Index m = problem.g.rows();
  const double rho = options.rho;
  Eigen::MatrixXd system = problem.p + rho * Eigen::MatrixXd::Identity(n, n);
  if (m > 0) {
    system.noalias() += rho * problem.g.transpose() * problem.g;
  }
  const Eigen::LLT<Eigen::MatrixXd> factor(system);

  HingeQpSolution out;
  out.x = x0.cwiseMax(problem.lo).cwiseMin(problem.hi);
  Eigen::VectorXd z1 = m > 0 ? Eigen::VectorXd(problem.g * out.x) : Eigen::VectorXd();
  Eigen::VectorXd z2 = out.x;
  Eigen::VectorXd u1 = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd u2 = Eigen::VectorXd::Zero(n);
  for (int it = 0; it < options.maxIterations; ++it) {
    out.iterations = it + 1;
    Eigen::VectorXd rhs = -problem.q + rho * (z2 - u2);
    if (m > 0) {
      rhs.noalias() += rho * problem.g.transpose() * (z1 - u1);
    }
    out.x = factor.solve(rhs);
    double primal = 0.0;
    double dual = 0.0;
    if (m > 0) {
      const Eigen::VectorXd gx = problem.g * out.x;
      const Eigen::VectorXd v = gx + u1;
      Eigen::VectorXd z1New(m);
      for (Eigen::Index i = 0; i < m; ++i) {
        const double shift = problem.w[i] / rho;
        z1New[i] = v[i] >= problem.b[i] ? v[i] : (v[i] < problem.b[i] - shift ? v[i] + shift : problem.b[i]);
      }
      dual = std::max(dual, (rho * (z1New - z1)).cwiseAbs().maxCoeff());
      z1 = z1New;
      u1 += gx - z1;
      primal = std::max(primal, (gx - z1).cwiseAbs().maxCoeff());
    }
    const Eigen::VectorXd z2New = (out.x + u2).cwiseMax(problem.lo).cwiseMin(problem.hi);
    dual = std::max(dual, (rho * (z2New - z2)).cwiseAbs().maxCoeff());
    z2 = z2New;
    u2 += out.x - z2;
    primal = std::max(primal, (out.x - z2).cwiseAbs().maxCoeff());
    if (primal < options.tolerance && dual < options.tolerance) {
      out.converged = true;
      break;
    }
  }
  out.x = z2;  // feasible for the box
  return out;
}

}  // namespace pomeseg::planning
