# @brief The programs: pomeseg (GUI), pomeseg-cli (headless).
add_subdirectory(cli)
if(POMESEG_BUILD_GUI)
  add_subdirectory(gui)
endif()
