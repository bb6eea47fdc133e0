/// @brief SimulatedArm: a Sawyer that executes joint trajectories with the Intera JTAS's semantics.
#pragma once

#include "engine/core/pose.h"
#include "engine/robot/joint_trajectory.h"
#include "engine/robot/kinematics.h"
#include "engine/robot/sawyer.h"
#include "engine/robot/trajectory_execution.h"

#include <functional>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>

namespace pomeseg::sim {

/// Tolerances of the Intera joint trajectory action server (dynamic_reconfigure defaults) and
/// the simulated joint servo.
struct JtasOptions {
  double controlRate = 100.0;              ///< Hz: interpolation and servo rate
  double startTolerance = 0.2;             ///< rad: the first point must be this close to the state
  double pathTolerance = 0.2;              ///< rad: largest allowed tracking error on any joint
  double goalTime = 0.1;                   ///< s after the last point to come to rest
  double stoppedVelocityTolerance = 0.25;  ///< rad/s: "at rest"
  double goalTolerance = -1.0;             ///< rad; negative disables the final position check (default)
  double servoBandwidth = 30.0;            ///< rad/s: critically damped tracking of the interpolated command
};

/// Called at every control step with the simulated time and joints.
using ArmStateCallback = std::function<void(double time, const robot::JointVector& joints)>;

/// Threading: execute() runs on the calling thread (one trajectory at a time); joints(),
/// velocities() and time() may be called from any thread while it runs.
class SimulatedArm {
 public:
  explicit SimulatedArm(robot::SawyerModel model = {}, JtasOptions options = {},
                        robot::JointVector initial = *robot::SawyerModel::namedPose("neutral"));

  [[nodiscard]] robot::JointVector joints() const;
  [[nodiscard]] robot::JointVector velocities() const;
  [[nodiscard]] double time() const;
  [[nodiscard]] const robot::SawyerModel& model() const { return model_; }
  [[nodiscard]] const JtasOptions& options() const { return options_; }

  /// Puts the arm at rest at q (set-up and tests). Throws core::InputError outside the limits.
  void setJoints(const robot::JointVector& q);

  /// Why the server would reject `trajectory` before moving (names, times, values, limits, start
  /// state), or nullopt when it is acceptable.
  [[nodiscard]] std::optional<std::pair<robot::ExecutionCode, std::string>> validate(
      const robot::JointTrajectory& trajectory) const;

  /// Executes like the JTAS: quintic interpolation through the points at the control rate, a
  /// servo that tracks the command within the velocity and acceleration limits, abort when the
  /// tracking error exceeds the path tolerance, success once at rest within goal_time after the
  /// last point. A stop request decelerates to rest and ends with Preempted.
  /// `realTimeFactor` > 0 paces the simulation against the wall clock (1 = real time).
  robot::ExecutionResult execute(const robot::JointTrajectory& trajectory, const std::stop_token& stop = {},
                                 const ArmStateCallback& onStep = {}, double realTimeFactor = 0.0);

 private:
  robot::SawyerModel model_;
  JtasOptions options_;
  mutable std::mutex mutex_;
  robot::JointVector q_;
  robot::JointVector v_ = robot::JointVector::Zero();
  double time_ = 0.0;
};

/// Forward-kinematics error the arm's reported camera pose carries (calibration, flex): each view
/// is perturbed by `translation` metres in a random direction and `rotation` radians about a
/// random axis, drawn from (seed, view). Zero by default.
struct FkError {
  double translation = 0.0;
  double rotation = 0.0;
  std::uint64_t seed = 1;
};
[[nodiscard]] core::Pose reportedPose(const core::Pose& truePose, const FkError& error, std::uint64_t view);

/// What a real cell's calibration gets wrong and keeps getting wrong: unlike FkError it is the same at every view, so
/// averaging views does not remove it, and it depends on the pose. Encoder zero offsets (σ per joint) make the
/// arm's true joints q + offset while it reports q; the camera sits on the hand a little off the calibrated mount
/// (hand-eye error). Drawn once from `seed`. docs/simulator.md, "Calibration".
struct Miscalibration {
  double jointOffsetSigma = 0.1 * 3.14159265358979 / 180.0;  ///< rad, per joint
  double handEyeTranslation = 0.002;                         ///< m
  double handEyeRotation = 0.3 * 3.14159265358979 / 180.0;   ///< rad
  std::uint64_t seed = 1;
  /// A perfectly calibrated cell (ideal-data tests).
  [[nodiscard]] static Miscalibration none() { return {0.0, 0.0, 0.0, 1}; }
  /// The same magnitudes drawn from `drawSeed` (a session's seed: its cell).
  [[nodiscard]] Miscalibration seeded(std::uint64_t drawSeed) const {
    Miscalibration copy = *this;
    copy.seed = drawSeed;
    return copy;
  }
};

/// What a cell's Miscalibration draws: the encoders' zero offsets and where the camera truly sits on the hand (the
/// nominal mount, robot::CameraMount{}, moved by the hand-eye error). The true mount belongs to the cell, not to the
/// mount the software believes: a calibrated mount file changes what is reported, never where the camera is.
struct CellErrors {
  robot::JointVector jointOffsets = robot::JointVector::Zero();
  robot::CameraMount mount;
};
[[nodiscard]] CellErrors cellErrors(const Miscalibration& calibration);

/// The camera's true pose at joints `q` (the cell's true joints and mount, cellErrors) and the pose the arm reports
/// for view `view` (the believed `mount` on the arm's model at `q`, plus the per-view FK error).
struct CameraPoses {
  core::Pose truth = core::Pose::Identity();
  core::Pose reported = core::Pose::Identity();
};
[[nodiscard]] CameraPoses cameraPoses(const robot::SawyerModel& model, const robot::JointVector& q,
                                      const robot::CameraMount& mount, const FkError& error,
                                      const Miscalibration& calibration, std::uint64_t view);

}  // namespace pomeseg::sim
