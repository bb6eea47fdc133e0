# @brief ROS 1 programs: the simulated Sawyer behind the Intera SDK's interface (tests, trying armd --backend ros).
add_executable(pomeseg-sim-sawyer-ros sim_sawyer_ros_main.cpp)
target_link_libraries(pomeseg-sim-sawyer-ros PRIVATE pomeseg::rosbridge pomeseg::ros_client pomeseg::sim CLI11::CLI11)
pomeseg_target_defaults(pomeseg-sim-sawyer-ros)
add_executable(pomeseg-sim-sr300-ros sim_sr300_ros_main.cpp)
target_link_libraries(pomeseg-sim-sr300-ros PRIVATE pomeseg::ros_client pomeseg::sim pomeseg::io CLI11::CLI11)
target_compile_definitions(pomeseg-sim-sr300-ros PRIVATE POMESEG_SOURCE_DATASETS_DIR="${PROJECT_SOURCE_DIR}/datasets")
pomeseg_target_defaults(pomeseg-sim-sr300-ros)
