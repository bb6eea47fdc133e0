/// @brief MotionService: the in-process arm controller — IK, the chosen planner, time parameterisation, validation,
/// execution on a backend.
#pragma once

#include "engine/devices/arm_backend.h"
#include "engine/devices/arm_controller.h"
#include "engine/planning/planning_scene.h"
#include "engine/planning/time_parameterization.h"
#include "engine/robot/kinematics.h"

#include <memory>
#include <mutex>
#include <stop_token>

namespace pomeseg::devices {

struct MotionOptions {
  robot::CameraMount mount;
  double padding = 0.01;  ///< m, of the collision model
  planning::TimeParameterizationOptions timing;
  double maxTimeout = 60.0;  ///< s: longer planning requests are refused
};

/// Never executes a trajectory that fails validation: every sampled point within the joint
/// limits, velocities and accelerations within the (scaled) limits, densely collision-free, and
/// accepted by the backend's own start-state check.
///
/// Threading: as ArmController. The planning scene is replaced atomically by setCanopy(); a move
/// already planning keeps the scene it started with.
class MotionService final : public ArmController {
 public:
  MotionService(std::shared_ptr<ArmBackend> backend, planning::PlanningScene fixedScene, MotionOptions options = {});

  [[nodiscard]] ArmState state() override;
  [[nodiscard]] MoveResult move(const MoveRequest& request, const std::stop_token& stop = {}) override;
  void stop() override;
  void setCanopy(const std::vector<Eigen::Vector3f>& centres, double voxel) override;
  [[nodiscard]] std::string describe() const override { return backend_->describe(); }

  [[nodiscard]] std::shared_ptr<const planning::PlanningContext> context() const;
  [[nodiscard]] const MotionOptions& options() const { return options_; }

 private:
  /// Times result.path, validates it, and executes it unless request.execute is false.
  MoveResult timeValidateAndExecute(const MoveRequest& request, const planning::PlanningContext& context,
                                    MoveResult result, const std::stop_token& stop);

  std::shared_ptr<ArmBackend> backend_;
  planning::PlanningScene fixedScene_;
  MotionOptions options_;
  std::shared_ptr<const planning::RobotBody> body_;
  mutable std::mutex contextMutex_;
  std::shared_ptr<const planning::PlanningContext> context_;
  std::mutex moveMutex_;
  std::mutex stopMutex_;
  std::stop_source currentStop_;
  bool moving_ = false;
};

}  // namespace pomeseg::devices
