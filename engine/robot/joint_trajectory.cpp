#include "engine/robot/joint_trajectory.h"

#include <algorithm>
#include <cmath>

namespace pomeseg::robot {

JointTrajectory straightLineTrajectory(const SawyerModel& model, const JointVector& from, const JointVector& to,
                                       double speedScale, double sampleDt) {
  // s(τ) = 10τ³ − 15τ⁴ + 6τ⁵: peak ṡ = 1.875/T, peak s̈ = 5.7735/T² (for unit distance).
  const double scale = std::clamp(speedScale, 1e-3, 1.0);
  const JointVector delta = to - from;
  double duration = 0.0;
  for (int i = 0; i < kJoints; ++i) {
    const double d = std::abs(delta[i]);
    duration = std::max({duration, 1.875 * d / (scale * model.velocityLimits()[i]),
                         std::sqrt(5.7735 * d / (scale * model.accelerationLimits()[i]))});
  }
  duration = std::max(duration, 2.0 * sampleDt);
  const int steps = std::max(2, static_cast<int>(std::ceil(duration / sampleDt)));
  JointTrajectory trajectory;
  for (int k = 0; k <= steps; ++k) {
    const double t = duration * k / steps;
    const double tau = t / duration;
    const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    const double ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / duration;
    const double dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (duration * duration);
    TrajectoryPoint p;
    p.positions = from + s * delta;
    p.velocities = JointVector(ds * delta);
    p.accelerations = JointVector(dds * delta);
    p.time = t;
    trajectory.points.push_back(p);
  }
  return trajectory;
}

}  // namespace pomeseg::robot
