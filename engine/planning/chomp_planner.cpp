#include "engine/planning/chomp_planner.h"

#include "engine/planning/obstacle_cost.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace pomeseg::planning {
namespace {

/// CHOMP's obstacle potential of a clearance d with margin eps, and its derivative.
double potential(double d, double eps, double& derivative) {
  if (d >= eps) {
    derivative = 0.0;
    return 0.0;
  }
  if (d >= 0.0) {
    derivative = (d - eps) / eps;
    return (d - eps) * (d - eps) / (2.0 * eps);
  }
  derivative = -1.0;
  return -d + 0.5 * eps;
}

}  // namespace

ChompPlanner::ChompPlanner(PlanningContext context, ChompOptions options)
    : context_(std::move(context)), checker_(*context_.checker), options_(options) {}

PlanResult ChompPlanner::plan(const PlanRequest& request, const std::stop_token& stop) {
  const auto started = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  PlanResult result;
  result.planner = name();
  const int n = options_.waypoints;
  const int total = n + 2;

  // Smoothness: acceleration finite differences; A = K_freeᵀ K_free, b from the fixed ends.
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(total - 2, total);
  for (int r = 0; r < total - 2; ++r) {
    k(r, r) = 1.0;
    k(r, r + 1) = -2.0;
    k(r, r + 2) = 1.0;
  }
  const Eigen::MatrixXd kFree = k.middleCols(1, n);
  const Eigen::MatrixXd a = kFree.transpose() * kFree;
  const Eigen::MatrixXd aInverse = a.llt().solve(Eigen::MatrixXd::Identity(n, n));
  // The smoothest trajectory with these ends: ξ* = −A⁻¹ K_freeᵀ (K_start q0 + K_goal qN).
  Eigen::MatrixXd fixedPart(total - 2, robot::kJoints);
  for (int r = 0; r < total - 2; ++r) {
    fixedPart.row(r) = (k(r, 0) * request.start + k(r, total - 1) * request.goal).transpose();
  }
  const Eigen::MatrixXd smoothest = -aInverse * kFree.transpose() * fixedPart;  // n × 7

  Eigen::MatrixXd xi = smoothest;  // the straight line, evenly spaced
  const robot::JointVector lower = context_.body->model().lowerLimits();
  const robot::JointVector upper = context_.body->model().upperLimits();
  ObstacleCost cost(*context_.body, *context_.field, options_.clearance - 0.03);
  const std::size_t spheres = cost.spheres();
  std::vector<std::vector<SphereClearance>> clearances(static_cast<std::size_t>(total));
  const auto row = [&](int i) -> robot::JointVector {
    if (i == 0) {
      return request.start;
    }
    if (i == total - 1) {
      return request.goal;
    }
    return xi.row(i - 1).transpose();
  };

  int collisionFreeIterations = -1;
  for (int iteration = 0; iteration < options_.maxIterations; ++iteration) {
    result.iterations = iteration + 1;
    if (stop.stop_requested()) {
      result.cancelled = true;
      result.reason = "cancelled";
      break;
    }
    if (elapsed() > request.timeout) {
      result.reason = "timed out after " + std::to_string(iteration) + " iterations";
      break;
    }
    for (int i = 0; i < total; ++i) {
      clearances[static_cast<std::size_t>(i)] = cost.evaluate(row(i), i > 0 && i < total - 1);
    }
    double minClearance = 1e9;
    Eigen::MatrixXd gradient = Eigen::MatrixXd::Zero(n, robot::kJoints);
    for (int i = 1; i < total - 1; ++i) {
      for (std::size_t s = 0; s < spheres; ++s) {
        const SphereClearance& c = clearances[static_cast<std::size_t>(i)][s];
        minClearance = std::min(minClearance, c.distance);
        double dc = 0.0;
        const double value = potential(c.distance, options_.clearance, dc);
        if (value <= 0.0) {
          continue;
        }
        const Eigen::Vector3d velocity = 0.5 * (clearances[static_cast<std::size_t>(i) + 1][s].centre -
                                                clearances[static_cast<std::size_t>(i) - 1][s].centre);
        const Eigen::Vector3d acceleration = clearances[static_cast<std::size_t>(i) + 1][s].centre - 2.0 * c.centre +
                                             clearances[static_cast<std::size_t>(i) - 1][s].centre;
        const double speed = std::max(velocity.norm(), 1e-3);
        const Eigen::Vector3d direction = velocity / speed;
        const Eigen::Matrix3d projector = Eigen::Matrix3d::Identity() - direction * direction.transpose();
        const Eigen::Vector3d curvature = projector * acceleration / (speed * speed);
        const Eigen::Vector3d workspace = speed * (projector * (dc * c.fieldGradient) - value * curvature);
        gradient.row(i - 1) += (c.jacobian.transpose() * workspace).transpose();
      }
    }
    const bool collisionFree = minClearance > 0.0;
    if (collisionFree) {
      if (collisionFreeIterations < 0) {
        collisionFreeIterations = 0;
      }
      if (++collisionFreeIterations > options_.iterationsAfterCollisionFree || gradient.isZero()) {
        std::vector<robot::JointVector> path;
        for (int i = 0; i < total; ++i) {
          path.push_back(row(i));
        }
        const std::string problem = pathProblem(checker_, path, request, context_.validationResolution);
        if (problem.empty()) {
          result.success = true;
          result.path = std::move(path);
          result.reason.clear();
          break;
        }
        result.reason = problem;  // keep optimising: the sphere model and the field are approximations
      }
    }
    Eigen::MatrixXd obstacleStep = aInverse * gradient;
    const double obstacleMax = obstacleStep.cwiseAbs().maxCoeff();
    double rate = options_.obstacleWeight * options_.learningRate;
    if (obstacleMax * rate > options_.jointUpdateLimit) {
      rate = options_.jointUpdateLimit / obstacleMax;
    }
    Eigen::MatrixXd step = -(options_.smoothnessWeight * (xi - smoothest) + rate * obstacleStep);
    for (int j = 0; j < robot::kJoints; ++j) {
      const double m = step.col(j).cwiseAbs().maxCoeff();
      if (m > options_.jointUpdateLimit) {
        step.col(j) *= options_.jointUpdateLimit / m;
      }
    }
    xi += step;
    // Joint limits: pull violating waypoints back with a smooth (A⁻¹ column) correction.
    for (int j = 0; j < robot::kJoints; ++j) {
      for (int pass = 0; pass < 5; ++pass) {
        int worst = -1;
        double violation = 0.0;
        for (int i = 0; i < n; ++i) {
          const double v = xi(i, j) < lower[j] + 1e-3
                               ? xi(i, j) - (lower[j] + 1e-3)
                               : (xi(i, j) > upper[j] - 1e-3 ? xi(i, j) - (upper[j] - 1e-3) : 0.0);
          if (std::abs(v) > std::abs(violation)) {
            violation = v;
            worst = i;
          }
        }
        if (worst < 0) {
          break;
        }
        xi.col(j) -= (violation / aInverse(worst, worst)) * aInverse.col(worst);
      }
      xi.col(j) = xi.col(j).cwiseMax(lower[j]).cwiseMin(upper[j]);
    }
  }
  if (!result.success && result.reason.empty()) {
    result.reason = "no collision-free trajectory after " + std::to_string(result.iterations) + " iterations";
  }
  result.seconds = elapsed();
  return result;
}

}  // namespace pomeseg::planning
