pomeseg_engine_module(robot
  SOURCES sawyer.cpp kinematics.cpp inverse_kinematics.cpp joint_trajectory.cpp trajectory_execution.cpp mount_file.cpp
  PUBLIC_DEPS pomeseg::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS pomeseg::io)
