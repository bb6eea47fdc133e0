# @brief ROS 1 tests (label "ros"): real roscore on a free loopback port per test.
pomeseg_add_test(rosbridge_tests SOURCES ros_arm_test.cpp
  LIBS pomeseg::rosbridge pomeseg::ros_client pomeseg::robot pomeseg::devices nlohmann_json::nlohmann_json LABELS ros)
target_compile_definitions(rosbridge_tests PRIVATE
  POMESEG_ROS_GENERATED_DIR="${PROJECT_BINARY_DIR}/engine/rosbridge/generated/include")
add_dependencies(rosbridge_tests pomeseg-armd pomeseg-sim-sawyer-ros pomeseg-cli)
pomeseg_add_test(rosbridge_bag_tests SOURCES realsense_bag_test.cpp
  LIBS pomeseg::rosbridge pomeseg::sim pomeseg::simrig pomeseg::session pomeseg::io nlohmann_json::nlohmann_json
    opencv_core opencv_imgproc LABELS ros)
add_dependencies(rosbridge_bag_tests pomeseg-cli)
pomeseg_add_test(rosbridge_camera_tests SOURCES ros_camera_test.cpp
  LIBS pomeseg::rosbridge pomeseg::robot nlohmann_json::nlohmann_json LABELS ros)
add_dependencies(rosbridge_camera_tests pomeseg-armd pomeseg-sim-sawyer-ros pomeseg-sim-sr300-ros pomeseg-cli)
