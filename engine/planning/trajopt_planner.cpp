#include "engine/planning/trajopt_planner.h"

#include "engine/planning/hinge_qp.h"
#include "engine/planning/obstacle_cost.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace pomeseg::planning {
namespace {

constexpr int kJ = robot::kJoints;

/// One linearised collision term: a point on the trajectory (a waypoint, or the midpoint of two).
struct CollisionTerm {
  int first = 0;    ///< free waypoint index (−1: fixed end)
  int second = -1;  ///< for midpoints: the other waypoint (−1: none)
  double distance = 0.0;
  Eigen::Matrix<double, 1, kJ> gradient;
};

}  // namespace

TrajOptPlanner::TrajOptPlanner(PlanningContext context, TrajOptOptions options)
    : context_(std::move(context)), checker_(*context_.checker), options_(options) {}

PlanResult TrajOptPlanner::plan(const PlanRequest& request, const std::stop_token& stop) {
  const auto started = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  PlanResult result;
  result.planner = name();
  const int steps = std::max(3, options_.steps);
  const int free = steps - 2;
  const Eigen::Index n = static_cast<Eigen::Index>(free) * kJ;
  const robot::JointVector lower = context_.body->model().lowerLimits();
  const robot::JointVector upper = context_.body->model().upperLimits();

  // Variables: free waypoints stacked. Smoothness Σ‖q_{t+1} − q_t‖² = ½xᵀPx + qᵀx + const.
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  for (int t = 0; t < free; ++t) {
    p.block(t * kJ, t * kJ, kJ, kJ) += 4.0 * Eigen::MatrixXd::Identity(kJ, kJ);
    if (t + 1 < free) {
      p.block(t * kJ, (t + 1) * kJ, kJ, kJ) -= 2.0 * Eigen::MatrixXd::Identity(kJ, kJ);
      p.block((t + 1) * kJ, t * kJ, kJ, kJ) -= 2.0 * Eigen::MatrixXd::Identity(kJ, kJ);
    }
  }
  q.head(kJ) -= 2.0 * request.start;
  q.tail(kJ) -= 2.0 * request.goal;
  const double constant = request.start.squaredNorm() + request.goal.squaredNorm();

  Eigen::VectorXd x(n);
  for (int t = 0; t < free; ++t) {
    x.segment(t * kJ, kJ) = request.start + (request.goal - request.start) * (t + 1.0) / (steps - 1.0);
  }
  Eigen::VectorXd lowerAll(n);
  Eigen::VectorXd upperAll(n);
  for (int t = 0; t < free; ++t) {
    lowerAll.segment(t * kJ, kJ) = lower;
    upperAll.segment(t * kJ, kJ) = upper;
  }

  ObstacleCost cost(*context_.body, *context_.field, options_.safeDistance - 0.03);
  const auto waypoint = [&](const Eigen::VectorXd& v, int i) -> robot::JointVector {
    if (i == 0) {
      return request.start;
    }
    if (i == steps - 1) {
      return request.goal;
    }
    return v.segment((i - 1) * kJ, kJ);
  };
  // Collision terms at every waypoint and segment midpoint ("continuous"), near ones only.
  const auto collisionTerms = [&](const Eigen::VectorXd& v, bool withGradient, double margin) {
    std::vector<CollisionTerm> terms;
    for (int i = 1; i < 2 * (steps - 1); ++i) {
      const bool midpoint = (i % 2) == 1;
      const int a = i / 2;
      const int b = midpoint ? a + 1 : -1;
      const robot::JointVector qa = waypoint(v, a);
      const robot::JointVector at = midpoint ? robot::JointVector(0.5 * (qa + waypoint(v, b))) : qa;
      if (!midpoint && (a == 0 || a == steps - 1)) {
        continue;
      }
      for (const auto& c : cost.evaluate(at, withGradient)) {
        if (c.distance < options_.safeDistance + margin) {
          CollisionTerm term;
          term.first = (a >= 1 && a <= free) ? a - 1 : -1;
          term.second = (midpoint && b >= 1 && b <= free) ? b - 1 : -1;
          if (midpoint && term.first < 0 && term.second < 0) {
            continue;
          }
          term.distance = c.distance;
          term.gradient = midpoint ? Eigen::Matrix<double, 1, kJ>(0.5 * c.gradient) : c.gradient;
          terms.push_back(term);
        }
      }
    }
    return terms;
  };
  const auto violation = [&](const Eigen::VectorXd& v) {
    double total = 0.0;
    for (const auto& t : collisionTerms(v, false, 0.0)) {
      total += std::max(0.0, options_.safeDistance - t.distance);
    }
    return total;
  };
  const auto merit = [&](const Eigen::VectorXd& v, double mu) {
    return 0.5 * v.dot(p * v) + q.dot(v) + constant + mu * options_.collisionCoefficient * violation(v);
  };

  double mu = options_.initialPenalty;
  double trust = options_.initialTrustRegion;
  bool stopped = false;
  for (int round = 0; round <= options_.penaltyIncreases && !stopped; ++round) {
    for (int it = 0; it < options_.maxIterations; ++it) {
      ++result.iterations;
      if (stop.stop_requested()) {
        result.cancelled = true;
        result.reason = "cancelled";
        stopped = true;
        break;
      }
      if (elapsed() > request.timeout) {
        result.reason = "timed out after " + std::to_string(result.iterations) + " iterations";
        stopped = true;
        break;
      }
      const std::vector<CollisionTerm> terms = collisionTerms(x, true, options_.linearisationMargin);
      HingeQp qp;
      qp.p = p;
      qp.q = q;
      const auto m = static_cast<Eigen::Index>(terms.size());
      qp.g = Eigen::MatrixXd::Zero(m, n);
      qp.b.resize(m);
      qp.w = Eigen::VectorXd::Constant(m, mu * options_.collisionCoefficient);
      // Hinge |d_safe − (d0 + ∇d·(x − x0))|⁺ = max(0, b − g·x) with g = ∇d, b = d_safe − d0 + ∇d·x0.
      for (Eigen::Index r = 0; r < m; ++r) {
        const CollisionTerm& t = terms[static_cast<std::size_t>(r)];
        double offset = options_.safeDistance - t.distance;
        for (const int idx : {t.first, t.second}) {
          if (idx >= 0) {
            qp.g.block(r, static_cast<Eigen::Index>(idx) * kJ, 1, kJ) = t.gradient;
            offset += t.gradient.dot(x.segment(static_cast<Eigen::Index>(idx) * kJ, kJ));
          }
        }
        qp.b[r] = offset;
      }
      const double current = merit(x, mu);
      bool accepted = false;
      bool converged = false;
      while (trust >= options_.minTrustRegion) {
        qp.lo = (x.array() - trust).matrix().cwiseMax(lowerAll);
        qp.hi = (x.array() + trust).matrix().cwiseMin(upperAll);
        const HingeQpSolution solution = solveHingeQp(qp, x);
        const double model = HingeQpSolution::objective(qp, solution.x) + constant;
        const double modelAtX = HingeQpSolution::objective(qp, x) + constant;
        const double approxImprovement = modelAtX - model;
        if (approxImprovement < options_.minApproxImprovement) {
          converged = true;
          break;
        }
        const double trueImprovement = current - merit(solution.x, mu);
        if (trueImprovement / approxImprovement < options_.improveRatioThreshold || trueImprovement < 0.0) {
          trust *= 0.1;
          continue;
        }
        x = solution.x;
        trust = std::min(trust * 1.5, 1.0);
        accepted = true;
        break;
      }
      if (converged || !accepted) {
        break;
      }
    }
    if (stopped) {
      break;
    }
    if (violation(x) <= 1e-4) {
      break;
    }
    mu *= 10.0;
    trust = std::max(trust, options_.initialTrustRegion);
  }
  std::vector<robot::JointVector> path;
  for (int i = 0; i < steps; ++i) {
    path.push_back(waypoint(x, i));
  }
  if (!result.cancelled) {
    acceptIfValid(result, std::move(path), checker_, request, context_.validationResolution);
  }
  result.seconds = elapsed();
  return result;
}

}  // namespace pomeseg::planning
