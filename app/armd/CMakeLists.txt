add_executable(pomeseg-armd main.cpp)
target_link_libraries(pomeseg-armd PRIVATE pomeseg::devices pomeseg::planning pomeseg::sim pomeseg::simrig pomeseg::io CLI11::CLI11)
target_compile_definitions(pomeseg-armd PRIVATE POMESEG_VERSION="${PROJECT_VERSION}"
  POMESEG_SOURCE_DATASETS_DIR="${PROJECT_SOURCE_DIR}/datasets")
pomeseg_target_defaults(pomeseg-armd)
if(POMESEG_ROS_ENABLED)
  target_link_libraries(pomeseg-armd PRIVATE pomeseg::rosbridge)
  target_compile_definitions(pomeseg-armd PRIVATE POMESEG_HAVE_ROS=1)
endif()
install(TARGETS pomeseg-armd RUNTIME DESTINATION bin COMPONENT applications)

# libFuzzer target for the request parser and handler (clang only).
