# @brief The Qt-free engine: one sub-folder, one static library and one namespace per module.
add_subdirectory(core)
add_subdirectory(io)
