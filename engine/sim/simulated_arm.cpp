#include "engine/sim/simulated_arm.h"

#include "engine/core/error.h"
#include "engine/core/random.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <thread>

namespace pomeseg::sim {
namespace {

using robot::ExecutionCode;
using robot::ExecutionResult;
using robot::JointVector;
using robot::kJoints;

/// Quintic segment with given boundary position, velocity and acceleration.
struct Quintic {
  std::array<double, 6> c{};
  double duration = 0.0;
  Quintic(double p0, double v0, double a0, double p1, double v1, double a1, double t) : duration(t) {
    const double t2 = t * t;
    const double t3 = t2 * t;
    const double t4 = t3 * t;
    const double t5 = t4 * t;
    c[0] = p0;
    c[1] = v0;
    c[2] = a0 / 2;
    c[3] = (20 * p1 - 20 * p0 - (8 * v1 + 12 * v0) * t - (3 * a0 - a1) * t2) / (2 * t3);
    c[4] = (30 * p0 - 30 * p1 + (14 * v1 + 16 * v0) * t + (3 * a0 - 2 * a1) * t2) / (2 * t4);
    c[5] = (12 * p1 - 12 * p0 - (6 * v1 + 6 * v0) * t - (a0 - a1) * t2) / (2 * t5);
  }
  void eval(double t, double& p, double& v, double& a) const {
    p = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
    v = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])));
    a = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]));
  }
};

}  // namespace

SimulatedArm::SimulatedArm(robot::SawyerModel model, JtasOptions options, robot::JointVector initial)
    : model_(std::move(model)), options_(options), q_(initial) {}

JointVector SimulatedArm::joints() const {
  const std::lock_guard lock(mutex_);
  return q_;
}

JointVector SimulatedArm::velocities() const {
  const std::lock_guard lock(mutex_);
  return v_;
}

double SimulatedArm::time() const {
  const std::lock_guard lock(mutex_);
  return time_;
}

void SimulatedArm::setJoints(const JointVector& q) {
  if (const auto problem = model_.limitViolation(q)) {
    throw core::InputError("joints", *problem);
  }
  const std::lock_guard lock(mutex_);
  q_ = q;
  v_.setZero();
}

std::optional<std::pair<ExecutionCode, std::string>> SimulatedArm::validate(const robot::JointTrajectory& t) const {
  const auto& names = robot::SawyerModel::jointNames();
  if (t.jointNames.size() != kJoints) {
    return std::pair{ExecutionCode::InvalidJoints,
                     "the goal names " + std::to_string(t.jointNames.size()) + " joints; the right arm has 7"};
  }
  for (const auto& n : names) {
    if (std::count(t.jointNames.begin(), t.jointNames.end(), n) != 1) {
      return std::pair{ExecutionCode::InvalidJoints, "joint " + n + " is missing or named twice in the goal"};
    }
  }
  if (t.points.empty()) {
    return std::pair{ExecutionCode::InvalidGoal, "the trajectory has no points"};
  }
  // Positions in the goal follow its joint_names; limits are in right_j0..right_j6 order.
  const auto canonical = [&](const JointVector& v) {
    JointVector out;
    for (int i = 0; i < kJoints; ++i) {
      out[i] = v[std::find(t.jointNames.begin(), t.jointNames.end(), names[static_cast<std::size_t>(i)]) -
                 t.jointNames.begin()];
    }
    return out;
  };
  double previous = -1.0;
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const auto& p = t.points[k];
    const std::string where = "point " + std::to_string(k);
    if (!std::isfinite(p.time) || p.time < 0.0) {
      return std::pair{ExecutionCode::InvalidGoal, where + ": time_from_start must be a finite, non-negative number"};
    }
    if (p.time <= previous) {
      return std::pair{ExecutionCode::InvalidGoal, where + ": time_from_start " + std::to_string(p.time) +
                                                       " s does not increase (previous " + std::to_string(previous) +
                                                       " s)"};
    }
    previous = p.time;
    if (!p.positions.allFinite() || (p.velocities && !p.velocities->allFinite()) ||
        (p.accelerations && !p.accelerations->allFinite())) {
      return std::pair{ExecutionCode::InvalidGoal, where + ": positions, velocities and accelerations must be finite"};
    }
    if (const auto violation = model_.limitViolation(canonical(p.positions))) {
      return std::pair{ExecutionCode::InvalidGoal, where + ": " + *violation};
    }
  }
  const JointVector current = joints();
  const JointVector first = canonical(t.points.front().positions);
  for (int i = 0; i < kJoints; ++i) {
    const double gap = std::abs(first[i] - current[i]);
    if (gap > options_.startTolerance) {
      return std::pair{ExecutionCode::InvalidGoal,
                       "the first point is " + std::to_string(gap) + " rad from the current state of " +
                           names[static_cast<std::size_t>(i)] + " (more than the " +
                           std::to_string(options_.startTolerance) + " rad tolerance): start at the current joints"};
    }
  }
  return std::nullopt;
}

ExecutionResult SimulatedArm::execute(const robot::JointTrajectory& input, const std::stop_token& stop,
                                      const ArmStateCallback& onStep, double realTimeFactor) {
  ExecutionResult result;
  if (const auto rejected = validate(input)) {
    result.code = rejected->first;
    result.reason = rejected->second;
    result.finalJoints = joints();
    return result;
  }
  // Reorder to right_j0..right_j6.
  const auto& names = robot::SawyerModel::jointNames();
  std::array<Eigen::Index, kJoints> column{};
  for (int i = 0; i < kJoints; ++i) {
    column[static_cast<std::size_t>(i)] =
        std::find(input.jointNames.begin(), input.jointNames.end(), names[static_cast<std::size_t>(i)]) -
        input.jointNames.begin();
  }
  const auto reorder = [&](const JointVector& v) {
    JointVector out;
    for (int i = 0; i < kJoints; ++i) {
      out[i] = v[column[static_cast<std::size_t>(i)]];
    }
    return out;
  };
  std::vector<robot::TrajectoryPoint> points;
  JointVector q;
  JointVector v;
  {
    const std::lock_guard lock(mutex_);
    q = q_;
    v = v_;
  }
  // Start from the present state at t = 0 when the goal's first point is later.
  if (input.points.front().time > 0.0) {
    points.push_back({q, v, JointVector::Zero(), 0.0});
  }
  for (const auto& p : input.points) {
    robot::TrajectoryPoint r;
    r.positions = reorder(p.positions);
    if (p.velocities) {
      r.velocities = reorder(*p.velocities);
    }
    if (p.accelerations) {
      r.accelerations = reorder(*p.accelerations);
    }
    r.time = p.time;
    points.push_back(r);
  }
  // Missing velocities: the mean of the neighbouring slopes where they agree in sign, else 0;
  // the last point is forced to rest, as the Intera server does.
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (k + 1 == points.size()) {
      points[k].velocities = JointVector::Zero();
      points[k].accelerations = JointVector::Zero();
      continue;
    }
    if (!points[k].velocities) {
      JointVector vel = JointVector::Zero();
      if (k > 0) {
        const JointVector before =
            (points[k].positions - points[k - 1].positions) / (points[k].time - points[k - 1].time);
        const JointVector after =
            (points[k + 1].positions - points[k].positions) / (points[k + 1].time - points[k].time);
        for (int i = 0; i < kJoints; ++i) {
          vel[i] = before[i] * after[i] > 0.0 ? 0.5 * (before[i] + after[i]) : 0.0;
        }
      }
      points[k].velocities = vel;
    }
    if (!points[k].accelerations) {
      points[k].accelerations = JointVector::Zero();
    }
  }

  const double dt = 1.0 / options_.controlRate;
  const double w = options_.servoBandwidth;
  const JointVector vmax = model_.velocityLimits();
  const JointVector amax = model_.accelerationLimits() * 1.5;  // the servo may use some margin
  const double end = points.back().time;
  const auto wallStart = std::chrono::steady_clock::now();
  double t = 0.0;
  std::size_t segment = 0;
  bool stopping = false;
  bool aborted = false;  // path tolerance: the server aborts and the arm brakes to rest
  const JointVector goal = points.back().positions;

  const auto commit = [&] {
    const std::lock_guard lock(mutex_);
    q_ = q;
    v_ = v;
    time_ += dt;
  };
  while (true) {
    JointVector qd = goal;
    JointVector vd = JointVector::Zero();
    JointVector ad = JointVector::Zero();
    if (!stopping && t < end) {
      while (segment + 1 < points.size() - 1 && t >= points[segment + 1].time) {
        ++segment;
      }
      const auto& p0 = points[segment];
      const auto& p1 = points[segment + 1];
      const double local = t - p0.time;
      for (int i = 0; i < kJoints; ++i) {
        const Quintic quintic(p0.positions[i], (*p0.velocities)[i], (*p0.accelerations)[i], p1.positions[i],
                              (*p1.velocities)[i], (*p1.accelerations)[i], p1.time - p0.time);
        quintic.eval(local, qd[i], vd[i], ad[i]);
      }
    }
    if (stop.stop_requested() && !stopping) {
      stopping = true;
    }
    JointVector acc;
    if (stopping) {
      for (int i = 0; i < kJoints; ++i) {  // brake at the acceleration limit
        acc[i] = std::clamp(-v[i] / dt, -amax[i], amax[i]);
      }
    } else {
      acc = ad + w * w * (qd - q) + 2.0 * w * (vd - v);
      acc = acc.cwiseMax(-amax).cwiseMin(amax);
    }
    v = (v + acc * dt).cwiseMax(-vmax).cwiseMin(vmax);
    q += v * dt;
    q = q.cwiseMax(model_.lowerLimits()).cwiseMin(model_.upperLimits());
    t += dt;
    commit();
    if (onStep) {
      onStep(t, q);
    }
    if (realTimeFactor > 0.0) {
      std::this_thread::sleep_until(wallStart + std::chrono::duration<double>(t / realTimeFactor));
    }
    if (stopping) {
      if (v.cwiseAbs().maxCoeff() < 1e-3) {
        v.setZero();
        commit();
        if (!aborted) {
          result.code = ExecutionCode::Preempted;
          result.reason = "stopped on request after " + std::to_string(t) + " s";
        }
        break;
      }
      continue;
    }
    const JointVector error = (qd - q).cwiseAbs();
    Eigen::Index worst = 0;
    result.maxPathError = std::max(result.maxPathError, error.maxCoeff(&worst));
    if (t <= end && error[worst] > options_.pathTolerance) {
      result.code = ExecutionCode::PathToleranceViolated;
      result.reason = names[static_cast<std::size_t>(worst)] + " is " + std::to_string(error[worst]) +
                      " rad off the trajectory at t = " + std::to_string(t) + " s (path tolerance " +
                      std::to_string(options_.pathTolerance) +
                      " rad): the trajectory is faster than the arm can follow";
      stopping = true;
      aborted = true;
      continue;
    }
    if (t >= end) {
      const bool atRest = v.cwiseAbs().maxCoeff() < options_.stoppedVelocityTolerance;
      const bool atGoal = options_.goalTolerance < 0.0 || (goal - q).cwiseAbs().maxCoeff() <= options_.goalTolerance;
      if (atRest && atGoal && t >= end + 5 * dt) {
        result.code = ExecutionCode::Succeeded;
        break;
      }
      if (t > end + options_.goalTime) {
        result.code = ExecutionCode::GoalToleranceViolated;
        result.reason = atRest ? "not within the goal tolerance " + std::to_string(options_.goalTolerance) + " rad"
                               : "still moving " + std::to_string(options_.goalTime) + " s after the last point";
        break;
      }
    }
  }
  result.duration = t;
  result.finalJoints = q;
  return result;
}

CellErrors cellErrors(const Miscalibration& calibration) {
  core::Rng rng = core::Rng::stream(calibration.seed, 0xCA11B8A7EULL);
  CellErrors cell;
  for (int j = 0; j < cell.jointOffsets.size(); ++j) {
    cell.jointOffsets[j] = rng.normal(0.0, calibration.jointOffsetSigma);
  }
  const Eigen::Vector3d shift = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
  const Eigen::Vector3d axis = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
  core::Pose handEye = core::Pose::Identity();
  handEye.linear() = Eigen::AngleAxisd(calibration.handEyeRotation, axis).toRotationMatrix();
  handEye.translation() = calibration.handEyeTranslation * shift;
  cell.mount.handToCamera = robot::CameraMount{}.handToCamera * handEye;
  return cell;
}

CameraPoses cameraPoses(const robot::SawyerModel& model, const robot::JointVector& q, const robot::CameraMount& mount,
                        const FkError& error, const Miscalibration& calibration, std::uint64_t view) {
  const CellErrors cell = cellErrors(calibration);
  const robot::JointVector trueJoints =
      (q + cell.jointOffsets).cwiseMax(model.lowerLimits()).cwiseMin(model.upperLimits());
  return {robot::cameraPose(model, trueJoints, cell.mount),
          reportedPose(robot::cameraPose(model, q, mount), error, view)};
}

core::Pose reportedPose(const core::Pose& truePose, const FkError& error, std::uint64_t view) {
  if (error.translation <= 0.0 && error.rotation <= 0.0) {
    return truePose;
  }
  core::Rng rng = core::Rng::stream(error.seed, view);
  Eigen::Vector3d direction(rng.normal(), rng.normal(), rng.normal());
  Eigen::Vector3d axis(rng.normal(), rng.normal(), rng.normal());
  direction.normalize();
  axis.normalize();
  core::Pose delta = core::Pose::Identity();
  delta.linear() = Eigen::AngleAxisd(error.rotation, axis).toRotationMatrix();
  delta.translation() = error.translation * direction;
  // The error acts in base: the reported camera is moved and turned about its own centre.
  core::Pose reported = truePose;
  reported.linear() = delta.linear() * truePose.linear();
  reported.translation() = truePose.translation() + delta.translation();
  return reported;
}

}  // namespace pomeseg::sim
