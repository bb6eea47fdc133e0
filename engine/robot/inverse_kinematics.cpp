#include "engine/robot/inverse_kinematics.h"

#include "engine/core/random.h"

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace pomeseg::robot {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

/// Pose error (position; orientation as a rotation vector), target relative to current, in base.
Vector6 poseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current) {
  Vector6 e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

struct Attempt {
  JointVector q;
  double positionError;
  double orientationError;
  bool converged;
};

Attempt descend(const SawyerModel& model, const Eigen::Isometry3d& target, const Eigen::Isometry3d& handToTool,
                JointVector q, const IkOptions& options, const JointVector& preferred) {
  const JointVector lo = model.lowerLimits().array() + options.limitMargin;
  const JointVector hi = model.upperLimits().array() - options.limitMargin;
  q = q.cwiseMax(lo).cwiseMin(hi);
  double lambda = options.damping;
  Vector6 e = poseError(target, handPose(model, q) * handToTool);
  double cost = e.squaredNorm();
  for (int it = 0; it < options.maxIterations; ++it) {
    if (e.head<3>().norm() < options.positionTolerance && e.tail<3>().norm() < options.orientationTolerance) {
      return {q, e.head<3>().norm(), e.tail<3>().norm(), true};
    }
    const Eigen::Matrix<double, 6, kJoints> j = jacobian(model, q, handToTool);
    const Eigen::Matrix<double, 6, 6> jjt = j * j.transpose();
    const Eigen::Matrix<double, 6, 6> damped = jjt + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(damped);
    JointVector step = j.transpose() * solver.solve(e);
    // Redundancy: pull toward the preferred posture inside the Jacobian's null space.
    const Eigen::Matrix<double, kJoints, kJoints> pinvJ = j.transpose() * solver.solve(j);
    const JointVector pull = options.nullSpaceGain * (preferred - q);
    step += (Eigen::Matrix<double, kJoints, kJoints>::Identity() - pinvJ) * pull;
    const double maxStep = step.cwiseAbs().maxCoeff();
    if (maxStep > 0.3) {
      step *= 0.3 / maxStep;
    }
    const JointVector candidate = (q + step).cwiseMax(lo).cwiseMin(hi);
    const Vector6 eCandidate = poseError(target, handPose(model, candidate) * handToTool);
    const double costCandidate = eCandidate.squaredNorm();
    if (costCandidate < cost || costCandidate < 1e-10) {
      q = candidate;
      e = eCandidate;
      cost = costCandidate;
      lambda = std::max(lambda * 0.5, 1e-4);
    } else {
      lambda *= 4.0;
      if (lambda > 10.0) {
        break;  // stuck (limits or a singularity): let another seed try
      }
    }
  }
  return {q, e.head<3>().norm(), e.tail<3>().norm(),
          e.head<3>().norm() < options.positionTolerance && e.tail<3>().norm() < options.orientationTolerance};
}

}  // namespace

IkResult solveIk(const SawyerModel& model, const Eigen::Isometry3d& target, const Eigen::Isometry3d& handToTool,
                 const std::vector<JointVector>& seeds, const IkOptions& options, const std::stop_token& stop) {
  IkResult result;
  if (!target.matrix().allFinite()) {
    result.reason = "the target pose is not finite";
    return result;
  }
  std::vector<JointVector> starts = seeds;
  starts.push_back(*SawyerModel::namedPose("neutral"));
  core::Rng rng(options.rngSeed);
  const JointVector lo = model.lowerLimits();
  const JointVector hi = model.upperLimits();
  for (int i = 0; i < options.randomSeeds; ++i) {
    JointVector q;
    for (int k = 0; k < kJoints; ++k) {
      q[k] = rng.uniform(lo[k] + options.limitMargin, hi[k] - options.limitMargin);
    }
    starts.push_back(q);
  }
  const JointVector reference = seeds.empty() ? *SawyerModel::namedPose("neutral") : seeds.front();
  // The redundancy keeps the arm near the caller's posture (small moves between views); with no
  // seed, near neutral.
  const JointVector preferred = reference.cwiseMax(lo).cwiseMin(hi);

  double bestDistance = std::numeric_limits<double>::infinity();
  double bestError = std::numeric_limits<double>::infinity();
  for (const JointVector& start : starts) {
    if (stop.stop_requested()) {
      result.reason = "cancelled";
      return result;
    }
    ++result.seedsTried;
    const Attempt attempt = descend(model, target, handToTool, start, options, preferred);
    if (attempt.converged) {
      const double distance = (attempt.q - reference).norm();
      if (!result.success || distance < bestDistance) {
        result.success = true;
        result.q = attempt.q;
        result.positionError = attempt.positionError;
        result.orientationError = attempt.orientationError;
        bestDistance = distance;
      }
      // The first seeds are the caller's: a solution near them is what a scan wants; stop early.
      if (result.seedsTried <= static_cast<int>(seeds.size()) && distance < 1.0) {
        break;
      }
    } else if (!result.success && attempt.positionError + 0.1 * attempt.orientationError < bestError) {
      bestError = attempt.positionError + 0.1 * attempt.orientationError;
      result.q = attempt.q;
      result.positionError = attempt.positionError;
      result.orientationError = attempt.orientationError;
    }
  }
  if (!result.success) {
    result.reason =
        "no joint solution within limits reaches the pose (best: " + std::to_string(result.positionError * 1000.0) +
        " mm, " + std::to_string(result.orientationError * 180.0 / M_PI) + " deg off after " +
        std::to_string(result.seedsTried) + " seeds)";
  }
  return result;
}

}  // namespace pomeseg::robot
