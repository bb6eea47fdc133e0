# @brief pomeseg: multi-view probabilistic segmentation of pome fruit (Qt6 GUI over a Qt-free engine).
cmake_minimum_required(VERSION 3.25)

project(pomeseg
  VERSION 0.1.0
  DESCRIPTION "Multi-view probabilistic segmentation of pome fruit with a low-cost RGB-D camera"
  HOMEPAGE_URL "https://example.invalid/pomeseg"
  LANGUAGES C CXX)  # C is needed: Debian's VTK asks for MPI::MPI_C (debian12-build.md, trap 2)

option(POMESEG_BUILD_GUI "Build the Qt6 GUI and widgets" ON)
option(POMESEG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(POMESEG_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(POMESEG_WITH_ROS "Build the ROS 1 parts (Sawyer through the Intera SDK, RealSense topics and .bag files)" ON)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(PomesegCompilerSettings)
include(PomesegDependencies)
include(PomesegHelpers)

add_subdirectory(engine)
if(POMESEG_BUILD_GUI)
  add_subdirectory(resources)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)
add_subdirectory(datasets)

if(POMESEG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(POMESEG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

add_subdirectory(packaging)

# The modules and what each links, for the layering test (tests/build/check_module_layering.py).
pomeseg_write_module_graph("${PROJECT_BINARY_DIR}/module_graph.txt")
