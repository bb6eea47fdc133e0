pomeseg_engine_module(robot
  SOURCES sawyer.cpp kinematics.cpp inverse_kinematics.cpp joint_trajectory.cpp trajectory_execution.cpp
  PUBLIC_DEPS pomeseg::core)
