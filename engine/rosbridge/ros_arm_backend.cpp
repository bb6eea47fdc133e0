#include "engine/rosbridge/ros_arm_backend.h"

#include "engine/core/error.h"
#include "engine/rosbridge/ros_client.h"
#include "engine/rosbridge/trajectory_data.h"

namespace pomeseg::rosbridge {
struct RosArmBackend::Impl {
  RosArmOptions options;
  robot::SawyerModel model;
  std::unique_ptr<TrajectoryClient> client;
};

RosArmBackend::RosArmBackend(RosArmOptions options, robot::SawyerModel model) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->model = std::move(model);
  const auto& names = robot::SawyerModel::jointNames();
  try {
    connectToRos("pomeseg_armd", impl_->options.connectTimeout);
    impl_->client = std::make_unique<TrajectoryClient>(impl_->options.jointStatesTopic, impl_->options.actionName,
                                                       std::vector<std::string>(names.begin(), names.end()),
                                                       impl_->options.connectTimeout);
  } catch (const RosError& e) {
    throw core::InputError("ros backend", e.what());
  }
}

RosArmBackend::~RosArmBackend() = default;

const robot::SawyerModel& RosArmBackend::model() const {
  return impl_->model;
}

robot::JointVector RosArmBackend::joints() const {
  std::vector<double> q;
  double age = 0.0;
  if (!impl_->client->latestJoints(q, age) || age > impl_->options.stateMaxAge) {
    throw core::InputError(impl_->options.jointStatesTopic,
                           "no joint state for " + formatNumber(age) + " s (the robot stopped publishing)");
  }
  robot::JointVector out;
  for (int j = 0; j < robot::kJoints; ++j) {
    out[j] = q[static_cast<std::size_t>(j)];
  }
  return out;
}

std::optional<std::string> RosArmBackend::validate(const robot::JointTrajectory& trajectory) const {
  const auto& names = robot::SawyerModel::jointNames();
  if (trajectory.jointNames != std::vector<std::string>(names.begin(), names.end())) {
    return "INVALID_JOINTS: the joint names must be right_j0..right_j6 in order";
  }
  if (trajectory.points.empty()) {
    return "INVALID_GOAL: no points";
  }
  double previous = -1.0;
  for (std::size_t k = 0; k < trajectory.points.size(); ++k) {
    const auto& p = trajectory.points[k];
    if (!p.positions.allFinite() || !(p.time > previous) || (k == 0 && p.time != 0.0)) {
      return "INVALID_GOAL: point " + std::to_string(k) +
             " is not finite or not after the previous one (point 0 at t = 0)";
    }
    previous = p.time;
    for (int j = 0; j < robot::kJoints; ++j) {
      const auto& spec = impl_->model.joints()[static_cast<std::size_t>(j)];
      if (p.positions[j] < spec.lower - 1e-6 || p.positions[j] > spec.upper + 1e-6) {
        return "INVALID_GOAL: point " + std::to_string(k) + " puts " + names[static_cast<std::size_t>(j)] +
               " outside its limits";
      }
    }
  }
  const double start = (trajectory.points.front().positions - joints()).cwiseAbs().maxCoeff();
  if (start > impl_->options.startTolerance) {
    return "INVALID_GOAL: point 0 is " + formatNumber(start) + " rad from the arm's joints (the server aborts beyond " +
           formatNumber(impl_->options.startTolerance) + " rad)";
  }
  return std::nullopt;
}

robot::ExecutionResult RosArmBackend::execute(const robot::JointTrajectory& trajectory, const std::stop_token& stop) {
  robot::ExecutionResult r;
  if (const auto problem = validate(trajectory)) {
    r.code = problem->rfind("INVALID_JOINTS", 0) == 0 ? robot::ExecutionCode::InvalidJoints
                                                      : robot::ExecutionCode::InvalidGoal;
    r.reason = *problem;
    r.finalJoints = joints();
    return r;
  }
  if (!masterReachable()) {
    throw core::InputError("ROS master " + masterUri(),
                           "does not answer (roscore stopped?); moves resume when it is back");
  }
  if (!impl_->client->serverConnected()) {
    throw core::InputError(impl_->options.actionName, "the action server went away (master " + masterUri() + ")");
  }
  const GoalOutcome outcome =
      impl_->client->follow(trajectoryData(trajectory), trajectory.duration() + impl_->options.resultMargin,
                            [&stop] { return stop.stop_requested(); });
  const std::string coded = outcome.errorName + " (" + std::to_string(outcome.errorCode) + ")" +
                            (outcome.text.empty() ? std::string() : ": " + outcome.text);
  switch (outcome.state) {
    case GoalOutcome::State::Succeeded:
      if (outcome.errorCode == 0) {
        r.code = robot::ExecutionCode::Succeeded;
      } else {
        r.code = executionCodeOf(outcome.errorCode);
        r.reason = "the controller reported success with " + coded;
      }
      break;
    case GoalOutcome::State::Preempted:
      r.code = robot::ExecutionCode::Preempted;
      r.reason = "stopped: the goal was cancelled";
      break;
    case GoalOutcome::State::Rejected:
      r.code = executionCodeOf(outcome.errorCode);
      r.reason = "rejected by the controller: " + coded;
      break;
    case GoalOutcome::State::Aborted:
      r.code = executionCodeOf(outcome.errorCode);
      r.reason = "aborted by the controller: " + coded;
      break;
    case GoalOutcome::State::Lost:
      r.code = robot::ExecutionCode::InvalidGoal;
      r.reason = "the action server lost the goal (did it restart?)";
      break;
    case GoalOutcome::State::TimedOut:
      r.code = robot::ExecutionCode::InvalidGoal;
      r.reason = impl_->options.actionName + ": " + outcome.text;
      break;
    case GoalOutcome::State::ServerLost:
    case GoalOutcome::State::MasterLost:
      r.code = robot::ExecutionCode::ConnectionLost;
      r.reason = impl_->options.actionName + ": " + outcome.text;
      break;
  }
  r.duration = trajectory.duration();
  try {
    r.finalJoints = joints();
  } catch (const core::InputError&) {
    r.finalJoints = trajectory.points.back().positions;
  }
  return r;
}

std::string RosArmBackend::describe() const {
  return "Sawyer through ROS (" + masterUri() + ", " + impl_->options.actionName + ")";
}

}  // namespace pomeseg::rosbridge
