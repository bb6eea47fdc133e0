# @brief The programs: pomeseg (GUI), pomeseg-cli (headless), pomeseg-armd (arm controller server).
add_subdirectory(cli)
add_subdirectory(armd)
if(POMESEG_BUILD_GUI)
  add_subdirectory(gui)
endif()
if(POMESEG_ROS_ENABLED)
  add_subdirectory(ros)
endif()
