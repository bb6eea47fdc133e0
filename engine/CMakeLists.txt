# @brief The Qt-free engine: one sub-folder, one static library and one namespace per module.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(robot)
add_subdirectory(session)
add_subdirectory(perception)
add_subdirectory(sim)
add_subdirectory(devices)
