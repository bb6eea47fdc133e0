# The program's start-up (options, window, demo or file, batch screenshots) as a library: main()
# and the tests that drive the program's own window share it.
add_library(pomeseg_gui_app STATIC gui_launch.cpp gui_options.cpp)
add_library(pomeseg::gui_app ALIAS pomeseg_gui_app)
target_link_libraries(pomeseg_gui_app PUBLIC pomeseg::widgets PRIVATE pomeseg::sim)
pomeseg_target_defaults(pomeseg_gui_app)

add_executable(pomeseg main.cpp)
target_link_libraries(pomeseg PRIVATE pomeseg::gui_app)
target_compile_definitions(pomeseg PRIVATE POMESEG_VERSION="${PROJECT_VERSION}")
pomeseg_target_defaults(pomeseg)
install(TARGETS pomeseg RUNTIME DESTINATION bin COMPONENT applications)
