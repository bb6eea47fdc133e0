add_executable(pomeseg main.cpp gui_options.cpp)
target_link_libraries(pomeseg PRIVATE pomeseg::widgets)
target_compile_definitions(pomeseg PRIVATE
  POMESEG_VERSION="${PROJECT_VERSION}"
  POMESEG_SOURCE_DATASETS_DIR="${PROJECT_SOURCE_DIR}/datasets")
pomeseg_target_defaults(pomeseg)
install(TARGETS pomeseg RUNTIME DESTINATION bin COMPONENT applications)
