# @brief ROS 1 programs: the simulated Sawyer behind the Intera SDK's interface (tests, trying armd --backend ros).
add_executable(pomeseg-sim-sawyer-ros sim_sawyer_ros_main.cpp)
target_link_libraries(pomeseg-sim-sawyer-ros PRIVATE pomeseg::ros_client pomeseg::sim CLI11::CLI11)
pomeseg_target_defaults(pomeseg-sim-sawyer-ros)
