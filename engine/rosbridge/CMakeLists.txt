# @brief pomeseg_rosbridge: ROS 1 devices (the Sawyer through the Intera SDK's FollowJointTrajectory action). Built only
# with POMESEG_WITH_ROS and the ROS packages present; the rest of pomeseg never needs ROS.
find_package(PkgConfig REQUIRED)
pkg_check_modules(POMESEG_ROS IMPORTED_TARGET roscpp actionlib)
find_program(POMESEG_ROS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)  # the system Python has genmsg / gencpp
if(NOT POMESEG_ROS_FOUND OR NOT POMESEG_ROS_PYTHON OR NOT EXISTS /usr/lib/gencpp/gen_cpp.py
   OR NOT EXISTS /usr/lib/actionlib_msgs/genaction.py)
  message(WARNING "POMESEG_WITH_ROS: roscpp, actionlib or the message generators are missing "
                  "(scripts/setup-debian12.sh installs them); building without the ROS parts")
  set(POMESEG_ROS_ENABLED OFF CACHE INTERNAL "")
  return()
endif()
set(POMESEG_ROS_ENABLED ON CACHE INTERNAL "")

# control_msgs is not packaged in Debian 12: its FollowJointTrajectory action is generated here from a definition
# with the upstream fields (the MD5 sums match a real robot's; tests/rosbridge checks them).
set(gen_msg_dir "${CMAKE_CURRENT_BINARY_DIR}/generated/msg")
set(gen_include_dir "${CMAKE_CURRENT_BINARY_DIR}/generated/include")
set(action_file "${CMAKE_CURRENT_SOURCE_DIR}/msg/control_msgs/action/FollowJointTrajectory.action")
set(tolerance_file "${CMAKE_CURRENT_SOURCE_DIR}/msg/control_msgs/msg/JointTolerance.msg")
set(action_msgs Action ActionGoal ActionResult ActionFeedback Goal Result Feedback)
set(include_paths -Icontrol_msgs:${gen_msg_dir} -Icontrol_msgs:${CMAKE_CURRENT_SOURCE_DIR}/msg/control_msgs/msg
    -Itrajectory_msgs:/usr/share/trajectory_msgs/msg -Istd_msgs:/usr/share/std_msgs/msg
    -Iactionlib_msgs:/usr/share/actionlib_msgs/msg -Igeometry_msgs:/usr/share/geometry_msgs/msg)
set(gen_headers "${gen_include_dir}/control_msgs/JointTolerance.h")
set(gen_commands COMMAND ${POMESEG_ROS_PYTHON} /usr/lib/actionlib_msgs/genaction.py -o ${gen_msg_dir} ${action_file}
    COMMAND ${POMESEG_ROS_PYTHON} /usr/lib/gencpp/gen_cpp.py ${tolerance_file} -p control_msgs
            -o ${gen_include_dir}/control_msgs -e /usr/share/gencpp ${include_paths})
foreach(m IN LISTS action_msgs)
  list(APPEND gen_headers "${gen_include_dir}/control_msgs/FollowJointTrajectory${m}.h")
  list(APPEND gen_commands COMMAND ${POMESEG_ROS_PYTHON} /usr/lib/gencpp/gen_cpp.py
       ${gen_msg_dir}/FollowJointTrajectory${m}.msg -p control_msgs -o ${gen_include_dir}/control_msgs
       -e /usr/share/gencpp ${include_paths})
endforeach()
add_custom_command(OUTPUT ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_msg_dir} ${gen_include_dir}/control_msgs
  ${gen_commands}
  DEPENDS ${action_file} ${tolerance_file}
  COMMENT "Generating control_msgs/FollowJointTrajectory (gencpp)" VERBATIM)
add_custom_target(pomeseg_control_msgs DEPENDS ${gen_headers})
add_library(pomeseg_ros_msgs INTERFACE)
add_library(pomeseg::ros_msgs ALIAS pomeseg_ros_msgs)
add_dependencies(pomeseg_ros_msgs pomeseg_control_msgs)
target_include_directories(pomeseg_ros_msgs SYSTEM INTERFACE "${gen_include_dir}")
target_link_libraries(pomeseg_ros_msgs INTERFACE PkgConfig::POMESEG_ROS)

# The ROS side, compiled as C++17 (ROS 1's generated messages use std::allocator<void>::rebind, gone in C++20);
# its header has plain standard types only.
find_library(POMESEG_ROSLZ4 roslz4 REQUIRED)  # bag chunks (the bag reader is our own: see ros_bag.h)
find_library(POMESEG_BZ2 bz2 REQUIRED)
add_library(pomeseg_ros_client STATIC ros_client.cpp ros_plain_values.cpp ros_bag.cpp ros_messages.cpp)
add_library(pomeseg::ros_client ALIAS pomeseg_ros_client)
set_target_properties(pomeseg_ros_client PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(pomeseg_ros_client PUBLIC "${PROJECT_SOURCE_DIR}")
# core for the memory ceiling, link only: its C++20 requirement must not reach these C++17 sources
target_link_libraries(pomeseg_ros_client PRIVATE pomeseg::ros_msgs $<LINK_ONLY:pomeseg::core> ${POMESEG_ROSLZ4} ${POMESEG_BZ2})
target_compile_options(pomeseg_ros_client PRIVATE ${POMESEG_WARNING_FLAGS} -Wno-deprecated-declarations)
pomeseg_register_module(pomeseg_ros_client engine)

pomeseg_engine_module(rosbridge
  SOURCES ros_arm_backend.cpp realsense_bag.cpp image_messages.cpp ros_camera.cpp trajectory_data.cpp
  PUBLIC_DEPS pomeseg::devices pomeseg::robot
  PRIVATE_DEPS pomeseg::ros_client pomeseg::core pomeseg::session)
