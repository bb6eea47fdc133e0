# @brief The Qt6 side: one sub-folder, static library and rule per part (view, scan, annotation, window), like the
# engine's modules. The arrows point one way (tests/build/check_module_layering.py): view uses no other widget module;
# scan and annotation use view only, never each other; the window (pomeseg::widgets) puts them together.
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)

# pomeseg_widget_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...]): the static library
# pomeseg_widgets_<name> (alias pomeseg::widgets_<name>) for widgets/<name>/.
function(pomeseg_widget_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target pomeseg_widgets_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(pomeseg::widgets_${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  pomeseg_target_defaults(${target})
  pomeseg_register_module(${target} widgets)
endfunction()

add_subdirectory(view)
add_subdirectory(scan)
add_subdirectory(annotation)
add_subdirectory(window)
