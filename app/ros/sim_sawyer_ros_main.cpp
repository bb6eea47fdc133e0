// pomeseg-sim-sawyer-ros: the simulated Sawyer behind ROS 1, as the Intera SDK presents the real
// one — joint states on /robot/joint_states and the FollowJointTrajectory action at
// /robot/limb/right/follow_joint_trajectory, with the joint trajectory action server's rules and
// tolerances (engine/sim/simulated_arm). For tests and for trying pomeseg-armd --backend ros.
#include "engine/rosbridge/ros_client.h"
#include "engine/rosbridge/trajectory_data.h"
#include "engine/sim/simulated_arm.h"

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

namespace {

std::atomic<bool> running{true};
void onSignal(int /*signal*/) {
  running = false;
}

using namespace pomeseg;

std::vector<double> values(const robot::JointVector& q) {
  return {q.data(), q.data() + q.size()};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pomeseg-sim-sawyer-ros: the simulated Sawyer behind ROS 1 (joint states + FollowJointTrajectory)",
               "pomeseg-sim-sawyer-ros"};
  std::string jointStates = "/robot/joint_states";
  std::string action = "/robot/limb/right/follow_joint_trajectory";
  double rate = 100.0;
  double realTime = 1.0;
  double timeout = 10.0;
  app.add_option("--joint-states", jointStates, "Joint state topic")->capture_default_str();
  app.add_option("--action", action, "FollowJointTrajectory action name")->capture_default_str();
  app.add_option("--rate", rate, "Joint state rate (Hz)")->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  app.add_option("--real-time", realTime, "Motion pace as a factor of real time (0: as fast as possible)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--timeout", timeout, "Seconds to wait for the ROS master")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    rosbridge::connectToRos("pomeseg_sim_sawyer", timeout);
    auto arm = std::make_shared<sim::SimulatedArm>();
    const auto& names = robot::SawyerModel::jointNames();
    rosbridge::TrajectoryServer server(
        jointStates, action, std::vector<std::string>(names.begin(), names.end()),
        [arm, realTime](const rosbridge::TrajectoryData& goal, const std::function<bool()>& preempted,
                        const std::function<void(const std::vector<double>&)>& feedback) {
          rosbridge::GoalOutcome outcome;
          const robot::JointTrajectory trajectory = rosbridge::jointTrajectory(goal);
          if (const auto problem = arm->validate(trajectory)) {
            outcome.state = rosbridge::GoalOutcome::State::Aborted;
            outcome.errorCode = rosbridge::errorCodeOf(problem->first);
            outcome.text = problem->second;
            return outcome;
          }
          std::stop_source stop;
          int step = 0;
          const robot::ExecutionResult r = arm->execute(
              trajectory, stop.get_token(),
              [&](double /*time*/, const robot::JointVector& q) {
                if (preempted()) {
                  stop.request_stop();
                }
                if (++step % 10 == 0) {
                  feedback(values(q));
                }
              },
              realTime);
          outcome.errorCode = rosbridge::errorCodeOf(r.code);
          outcome.text = r.reason;
          outcome.state = r.ok()                                      ? rosbridge::GoalOutcome::State::Succeeded
                          : r.code == robot::ExecutionCode::Preempted ? rosbridge::GoalOutcome::State::Preempted
                                                                      : rosbridge::GoalOutcome::State::Aborted;
          return outcome;
        });
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::cout << "pomeseg-sim-sawyer-ros: serving " << action << ", joint states on " << jointStates << " ("
              << rosbridge::masterUri() << ")" << std::endl;
    const auto period = std::chrono::duration<double>(1.0 / rate);
    while (running && rosbridge::masterReachable()) {
      server.publishJointStates(values(arm->joints()), values(arm->velocities()));
      std::this_thread::sleep_for(period);
    }
    std::cerr << "pomeseg-sim-sawyer-ros: " << (running ? "the ROS master went away" : "stopped") << '\n';
    return running ? 1 : 0;
  } catch (const rosbridge::RosError& e) {
    std::cerr << "pomeseg-sim-sawyer-ros: " << e.what() << '\n';
    return 1;
  }
}
