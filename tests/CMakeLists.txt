# @brief The test suite (GoogleTest). Mirrors the source tree; GUI tests need an X display
# (xvfb-run -a) and carry the label "gui".
include(GoogleTest)
include(PomesegTestData)
pomeseg_check_test_data("${CMAKE_CURRENT_SOURCE_DIR}/data")

set(POMESEG_TEST_HOME "${PROJECT_BINARY_DIR}/test-home")
file(MAKE_DIRECTORY "${POMESEG_TEST_HOME}/config" "${POMESEG_TEST_HOME}/runtime")
set(POMESEG_TEST_ENVIRONMENT
  "XDG_CONFIG_HOME=${POMESEG_TEST_HOME}/config"
  "XDG_RUNTIME_DIR=${POMESEG_TEST_HOME}/runtime"
  "QT_QPA_PLATFORM=xcb")

add_library(pomeseg_test_support STATIC support/test_paths.cpp support/run_process.cpp support/background_process.cpp
  support/local_slurm.cpp)
target_include_directories(pomeseg_test_support PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(pomeseg_test_support PUBLIC GTest::gtest)
target_compile_definitions(pomeseg_test_support PUBLIC
  POMESEG_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  POMESEG_BINARY_DIR="${PROJECT_BINARY_DIR}"
  POMESEG_TESTS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
pomeseg_target_defaults(pomeseg_test_support)

if(POMESEG_BUILD_GUI)
  add_library(pomeseg_gui_test_support STATIC support/image_compare.cpp support/gui_test_main.cpp support/modal_dialog_watchdog.cpp)
  target_link_libraries(pomeseg_gui_test_support PUBLIC pomeseg_test_support pomeseg::widgets Qt6::Gui Qt6::Test)
  pomeseg_target_defaults(pomeseg_gui_test_support)
endif()

# pomeseg_add_test(<name> SOURCES ... LIBS ... [GUI] [LABELS ...] [TIMEOUT <s>])
# One executable per test file group; each TEST becomes its own CTest test (discovered at test
# time, so GUI executables are only started under the display). TIMEOUT: each test's limit (default 300 s).
function(pomeseg_add_test name)
  cmake_parse_arguments(ARG "GUI" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  if(ARG_GUI)
    set_target_properties(${name} PROPERTIES AUTOMOC ON)
    target_link_libraries(${name} PRIVATE pomeseg_gui_test_support ${ARG_LIBS})
    set(labels gui ${ARG_LABELS})
  else()
    target_link_libraries(${name} PRIVATE pomeseg_test_support GTest::gtest_main ${ARG_LIBS})
    set(labels ${ARG_LABELS})
  endif()
  pomeseg_target_defaults(${name})
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS "${labels}" ENVIRONMENT "${POMESEG_TEST_ENVIRONMENT}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

add_subdirectory(engine)
add_subdirectory(app)
if(POMESEG_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(build)
add_subdirectory(fuzz)
add_subdirectory(packaging)
if(POMESEG_ROS_ENABLED)
  add_subdirectory(rosbridge)
endif()
