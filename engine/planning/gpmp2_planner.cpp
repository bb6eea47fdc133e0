#include "engine/planning/gpmp2_planner.h"

#include "engine/planning/obstacle_cost.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace pomeseg::planning {
namespace {

constexpr int kJ = robot::kJoints;
constexpr int kS = 2 * kJ;  // state: [q; q̇]
using State = Eigen::Matrix<double, kS, 1>;
using StateMatrix = Eigen::Matrix<double, kS, kS>;

StateMatrix phi(double tau) {
  StateMatrix m = StateMatrix::Identity();
  m.block<kJ, kJ>(0, kJ) = tau * Eigen::Matrix<double, kJ, kJ>::Identity();
  return m;
}

StateMatrix gpQ(double tau, double qc) {
  StateMatrix m;
  const Eigen::Matrix<double, kJ, kJ> i = qc * Eigen::Matrix<double, kJ, kJ>::Identity();
  m << tau * tau * tau / 3.0 * i, tau * tau / 2.0 * i, tau * tau / 2.0 * i, tau * i;
  return m;
}

/// The factor graph's residuals and Jacobian at the free states x (stacked θ₁..θ_{N−1}).
struct Linearisation {
  Eigen::VectorXd r;
  Eigen::MatrixXd j;
  double minClearance = 1e9;
};

}  // namespace

Gpmp2Planner::Gpmp2Planner(PlanningContext context, Gpmp2Options options)
    : context_(std::move(context)), checker_(*context_.checker), options_(options) {}

PlanResult Gpmp2Planner::plan(const PlanRequest& request, const std::stop_token& stop) {
  const auto started = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  PlanResult result;
  result.planner = name();
  const int intervals = std::max(2, options_.supportIntervals);
  const int free = intervals - 1;
  const Eigen::Index n = static_cast<Eigen::Index>(free) * kS;
  const double dt = options_.totalTime / intervals;
  const StateMatrix transition = phi(dt);
  const StateMatrix qInverse = gpQ(dt, options_.qc).inverse();
  // Whitening: ‖e‖²_{Q⁻¹} = ‖Lᵀe‖² with Q⁻¹ = LLᵀ.
  const StateMatrix whiten = Eigen::LLT<StateMatrix>(qInverse).matrixL().transpose();
  // Interpolation matrices (top rows: positions) at τ = k·dt/(inter+1).
  std::vector<Eigen::Matrix<double, kJ, kS>> lambdas;
  std::vector<Eigen::Matrix<double, kJ, kS>> psis;
  for (int k = 1; k <= options_.interpolation; ++k) {
    const double tau = dt * k / (options_.interpolation + 1.0);
    const StateMatrix qTau = gpQ(tau, options_.qc);
    const StateMatrix psi = qTau * phi(dt - tau).transpose() * qInverse;
    const StateMatrix lambda = phi(tau) - psi * transition;
    lambdas.emplace_back(lambda.topRows<kJ>());
    psis.emplace_back(psi.topRows<kJ>());
  }
  const robot::JointVector lower = context_.body->model().lowerLimits();
  const robot::JointVector upper = context_.body->model().upperLimits();

  State startState;
  startState << request.start, robot::JointVector::Zero();
  State goalState;
  goalState << request.goal, robot::JointVector::Zero();
  const robot::JointVector averageVelocity = (request.goal - request.start) / options_.totalTime;
  Eigen::VectorXd x(n);
  for (int i = 1; i <= free; ++i) {
    x.segment<kS>(static_cast<Eigen::Index>(i - 1) * kS)
        << request.start + (request.goal - request.start) * i / intervals,
        averageVelocity;
  }
  const auto state = [&](const Eigen::VectorXd& v, int i) -> State {
    if (i == 0) {
      return startState;
    }
    if (i == intervals) {
      return goalState;
    }
    return v.segment<kS>(static_cast<Eigen::Index>(i - 1) * kS);
  };
  ObstacleCost cost(*context_.body, *context_.field, options_.epsilon - 0.03);

  const auto linearise = [&](const Eigen::VectorXd& v, bool withJacobian) {
    Linearisation lin;
    std::vector<double> residuals;
    std::vector<Eigen::RowVectorXd> jacRows;
    const auto addRow = [&](double value, const Eigen::RowVectorXd& row) {
      residuals.push_back(value);
      if (withJacobian) {
        jacRows.push_back(row);
      }
    };
    // GP prior factors.
    for (int i = 0; i < intervals; ++i) {
      const State e = whiten * (transition * state(v, i) - state(v, i + 1));
      for (int r = 0; r < kS; ++r) {
        Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(withJacobian ? n : 0);
        if (withJacobian) {
          if (i >= 1) {
            row.segment<kS>(static_cast<Eigen::Index>(i - 1) * kS) = (whiten * transition).row(r);
          }
          if (i + 1 <= free) {
            row.segment<kS>(static_cast<Eigen::Index>(i) * kS) = -whiten.row(r);
          }
        }
        addRow(e[r], row);
      }
    }
    // Obstacle hinge factors at support and interpolated states; joint-limit hinges at support states.
    const auto obstacleAt = [&](const robot::JointVector& qAt, const Eigen::Matrix<double, kJ, kS>* a, int ia,
                                const Eigen::Matrix<double, kJ, kS>* b, int ib) {
      for (const auto& c : cost.evaluate(qAt, withJacobian)) {
        lin.minClearance = std::min(lin.minClearance, c.distance);
        if (c.distance >= options_.epsilon) {
          continue;
        }
        Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(withJacobian ? n : 0);
        if (withJacobian) {
          const Eigen::Matrix<double, 1, kJ> g = -c.gradient / options_.obstacleSigma;
          if (ia >= 1 && ia <= free) {
            row.segment<kS>(static_cast<Eigen::Index>(ia - 1) * kS) += g * *a;
          }
          if (b != nullptr && ib >= 1 && ib <= free) {
            row.segment<kS>(static_cast<Eigen::Index>(ib - 1) * kS) += g * *b;
          }
        }
        addRow((options_.epsilon - c.distance) / options_.obstacleSigma, row);
      }
    };
    const Eigen::Matrix<double, kJ, kS> select =
        (Eigen::Matrix<double, kJ, kS>() << Eigen::Matrix<double, kJ, kJ>::Identity(),
         Eigen::Matrix<double, kJ, kJ>::Zero())
            .finished();
    for (int i = 0; i < intervals; ++i) {
      if (i >= 1) {
        const State s = state(v, i);
        obstacleAt(s.head<kJ>(), &select, i, nullptr, -1);
        for (int j = 0; j < kJ; ++j) {
          const double below = lower[j] + 1e-3 - s[j];
          const double above = s[j] - (upper[j] - 1e-3);
          if (below > 0.0 || above > 0.0) {
            Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(withJacobian ? n : 0);
            if (withJacobian) {
              row[static_cast<Eigen::Index>(i - 1) * kS + j] = (below > 0.0 ? -1.0 : 1.0) / options_.limitSigma;
            }
            addRow(std::max(below, above) / options_.limitSigma, row);
          }
        }
      }
      const State a = state(v, i);
      const State b = state(v, i + 1);
      for (std::size_t k = 0; k < lambdas.size(); ++k) {
        const robot::JointVector qAt = lambdas[k] * a + psis[k] * b;
        obstacleAt(qAt, &lambdas[k], i, &psis[k], i + 1);
      }
    }
    lin.r = Eigen::Map<const Eigen::VectorXd>(residuals.data(), static_cast<Eigen::Index>(residuals.size()));
    if (withJacobian) {
      lin.j.resize(static_cast<Eigen::Index>(jacRows.size()), n);
      for (std::size_t r = 0; r < jacRows.size(); ++r) {
        lin.j.row(static_cast<Eigen::Index>(r)) = jacRows[r];
      }
    }
    return lin;
  };
  const auto densePath = [&](const Eigen::VectorXd& v) {
    std::vector<robot::JointVector> path;
    for (int i = 0; i < intervals; ++i) {
      const State a = state(v, i);
      const State b = state(v, i + 1);
      path.emplace_back(a.head<kJ>());
      for (std::size_t k = 0; k < lambdas.size(); ++k) {
        path.emplace_back(lambdas[k] * a + psis[k] * b);
      }
    }
    path.emplace_back(request.goal);
    return path;
  };

  double lambda = 1e-2;
  Linearisation lin = linearise(x, true);
  double error = lin.r.squaredNorm();
  for (int it = 0; it < options_.maxIterations; ++it) {
    result.iterations = it + 1;
    if (stop.stop_requested()) {
      result.cancelled = true;
      result.reason = "cancelled";
      break;
    }
    if (elapsed() > request.timeout) {
      result.reason = "timed out after " + std::to_string(it) + " iterations";
      break;
    }
    const Eigen::MatrixXd h = lin.j.transpose() * lin.j;
    const Eigen::VectorXd g = lin.j.transpose() * lin.r;
    bool improved = false;
    for (int attempt = 0; attempt < 8; ++attempt) {
      Eigen::MatrixXd damped = h;
      damped.diagonal() += lambda * (h.diagonal().array() + 1e-6).matrix();
      const Eigen::VectorXd step = damped.ldlt().solve(-g);
      const Eigen::VectorXd candidate = x + step;
      const Linearisation next = linearise(candidate, false);
      const double nextError = next.r.squaredNorm();
      if (nextError < error) {
        const double relative = (error - nextError) / std::max(error, 1e-12);
        x = candidate;
        error = nextError;
        lambda = std::max(lambda * 0.1, 1e-7);
        improved = true;
        lin = linearise(x, true);
        if (relative < options_.relativeThreshold && lin.minClearance > 0.0) {
          it = options_.maxIterations;  // converged
        }
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) {
      break;
    }
  }
  std::vector<robot::JointVector> path = densePath(x);
  if (!result.cancelled) {
    acceptIfValid(result, std::move(path), checker_, request, context_.validationResolution);
  }
  result.seconds = elapsed();
  return result;
}

}  // namespace pomeseg::planning
